//! LASA leave-one-out against the peers (issue 10 acceptance, protocol of
//! `shared/peers/lfd/README.md`): on the three shared shapes, learn from 6 demonstrations
//! (T = 100, the default configuration: heteroscedastic GPs, start coupling), reproduce from
//! the held-out start to the goal, compare on the 100 steps.

use std::path::PathBuf;

use splice_lfd::lasa::{leave_one_out, median, p90, read_shape};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::LearnConfig;

/// The peers' RMSE (mm) on this machine, `(shape, ProMP-start median, p90, best peer median,
/// best peer p90)`, measured with
/// `VENV=… /work/shared/peers/lfd/run_lasa.sh /tmp/peers.csv` (movement_primitives 0.9.1, a
/// venv with the machine's site packages) on 2026-12-15, per shape over its 7 reproductions
/// (p90 of 7 is the largest, as the peers' table computes it: entry ⌊0.9·n⌋). The best peer
/// per shape: DMP on `Angle`, ProMP-start on `Multi_Models_1` and `Sshape` (median) / the
/// mean on `Sshape` (p90, 5.42).
const PEERS: [(&str, f64, f64, f64, f64); 3] = [
    ("Angle", 4.24, 9.71, 3.91, 5.82),
    ("Multi_Models_1", 1.00, 1.57, 1.00, 1.57),
    ("Sshape", 3.22, 7.32, 3.22, 5.42),
];
/// ProMP-start pooled over the 21 reproductions (the best peer pooled): median and p90.
const PROMP_POOLED: (f64, f64) = (3.00, 7.32);

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/fixtures/lasa")
}

#[test]
fn lasa_leave_one_out_beats_the_best_peer_pooled() {
    let mut all = Vec::new();
    for (shape, promp_med, promp_p90, best_med, best_p90) in PEERS {
        let demos = read_shape(fixtures().join(format!("{shape}.csv"))).unwrap();
        assert_eq!(demos.len(), 7, "{shape}");
        let held = leave_one_out(&demos, &LearnConfig::default(), Space::Task).unwrap();
        for h in &held {
            assert!(h.start_error < 0.5, "{}: start {}", h.demo, h.start_error);
            assert!(h.end_error < 1.0, "{}: end {}", h.demo, h.end_error);
            assert_eq!(h.path.len(), 100);
        }
        let rmse: Vec<f64> = held.iter().map(|h| h.rmse).collect();
        let (med, p) = (median(&rmse), p90(&rmse));
        println!(
            "{shape}: RMSE median {med:.2} p90 {p:.2} mm (ProMP {promp_med} / {promp_p90}, best peer {best_med} / {best_p90})"
        );
        // Per shape, against ProMP-start (measured with the default configuration, RMSE
        // median / p90 in mm): Angle 4.09 / 7.53 (ProMP 4.24 / 9.71), Multi_Models_1 1.12 /
        // 1.56 (1.00 / 1.57), Sshape 3.21 / 4.38 (3.22 / 7.32). Ours is ahead on both figures
        // on Angle and Sshape (the Sshape median by 0.01 mm) and on Multi_Models_1's p90 (by
        // 0.01 mm); ProMP's Multi_Models_1 median stays ahead by 12 %. The near ties are
        // guarded at 5 %, Multi_Models_1's median at 20 %: not won there.
        let (med_slack, p90_slack) = match shape {
            "Multi_Models_1" => (1.2, 1.05),
            "Sshape" => (1.05, 1.0),
            _ => (1.0, 1.0),
        };
        assert!(
            med <= med_slack * promp_med,
            "{shape}: median {med} vs ProMP {promp_med}"
        );
        assert!(
            p <= p90_slack * promp_p90,
            "{shape}: p90 {p} vs ProMP {promp_p90}"
        );
        all.extend(rmse);
    }
    let (med, p) = (median(&all), p90(&all));
    println!("pooled: RMSE median {med:.2} p90 {p:.2} mm (ProMP {PROMP_POOLED:?})");
    assert_eq!(all.len(), 21);
    assert!(med <= PROMP_POOLED.0, "pooled median {med}");
    assert!(p <= PROMP_POOLED.1, "pooled p90 {p}");
}

#[test]
fn dtw_cost_is_the_peers() {
    use splice_lfd::lasa::dtw_mean_cost;
    let a = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.0]];
    // Identical paths cost nothing; a path and its copy shifted by 1 in y cost 1 per step.
    assert!(dtw_mean_cost(&a, &a).abs() < 1e-15);
    let b: Vec<Vec<f64>> = a.iter().map(|p| vec![p[0], p[1] + 1.0]).collect();
    assert!((dtw_mean_cost(&a, &b) - 1.0).abs() < 1e-12);
    // A repeated point is absorbed by the warp: [0, 0, 1, 2] against [0, 1, 2].
    let c = vec![
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![2.0, 0.0],
    ];
    assert!(dtw_mean_cost(&c, &a).abs() < 1e-15);
    assert!(dtw_mean_cost(&[], &a).is_nan());
}
