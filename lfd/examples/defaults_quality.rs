//! What a learn configuration does to the learned skill (issue 10: choosing the defaults of
//! [`LearnConfig`]): for each configuration named on the command line (default: all),
//!
//! - on 4 synthetic grasp-and-empty demonstrations (seed 7) on the Katana and the Panda: the sum
//!   of the channels' final log marginal likelihoods, the Fig. 2 variance ratios (cup frame at
//!   the grasp / in the transfer, trash frame at the pour / in the transfer) and the grasp and
//!   end errors over the 50 moved scenes of `generalise` (seeds 1000..1050);
//! - on the LASA shapes of a fixture directory (argument `--lasa DIR`), leave-one-out with the
//!   protocol of `../shared/peers/lfd/` (train on 6 demonstrations at T = 100, reproduce from the
//!   held-out start, compare on the 100 steps): start and end error, RMSE and the DTW metric
//!   (mean Euclidean cost along the optimal alignment), median and 90th percentile.
//!
//! ```sh
//! cargo run --profile bench -p splice-lfd --example defaults_quality -- \
//!     --lasa /work/shared/fixtures/lasa [se_restarts3 se matern52 ...]
//! ```
//! Timing is not measured here (criterion benches do that: `benches/benches/lfd.rs`).

use std::path::{Path, PathBuf};

use splice_kinematics::{Kinematics, Robot, Scene, SerialChain};
use splice_lfd::demo::{Alignment, Demonstration, DtwParams, SceneObject, prepare};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{KernelChoice, LearnConfig, Skill};
use splice_lfd::synth::{Generated, SynthParams, Task, ViaPoint, generate_detailed};

type Error = Box<dyn std::error::Error>;

/// One LASA demonstration as read: its index, t, x, y.
type LasaRows = (usize, Vec<f64>, Vec<f64>, Vec<f64>);

/// The configurations compared, by name.
fn configs() -> Vec<(&'static str, LearnConfig)> {
    let dtw = Alignment::Dtw(DtwParams::default());
    let se = LearnConfig {
        kernel: KernelChoice::SquaredExponential,
        ..LearnConfig::default()
    };
    let m52 = LearnConfig {
        kernel: KernelChoice::Matern52,
        ..LearnConfig::default()
    };
    vec![
        ("default", LearnConfig::default()),
        (
            "se_restarts3",
            LearnConfig {
                restarts: Some(3),
                ..se.clone()
            },
        ),
        (
            "se_restarts0",
            LearnConfig {
                restarts: Some(0),
                ..se.clone()
            },
        ),
        (
            "matern52_restarts3",
            LearnConfig {
                restarts: Some(3),
                ..m52.clone()
            },
        ),
        (
            "matern52_restarts0",
            LearnConfig {
                restarts: Some(0),
                ..m52.clone()
            },
        ),
        (
            "default_dtw",
            LearnConfig {
                alignment: dtw,
                ..LearnConfig::default()
            },
        ),
        (
            "se_restarts3_dtw",
            LearnConfig {
                restarts: Some(3),
                alignment: dtw,
                ..se
            },
        ),
        (
            "matern52_restarts0_dtw",
            LearnConfig {
                restarts: Some(0),
                alignment: dtw,
                ..m52
            },
        ),
    ]
}

fn main() -> Result<(), Error> {
    let mut lasa: Option<PathBuf> = None;
    let mut wanted: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--lasa" {
            lasa = Some(args.next().ok_or("--lasa needs a directory")?.into());
        } else {
            wanted.push(a);
        }
    }
    let robots = [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ];
    let shapes = match &lasa {
        Some(dir) => ["Angle", "Multi_Models_1", "Sshape"]
            .iter()
            .map(|s| Ok((*s, lasa_shape(&dir.join(format!("{s}.csv")))?)))
            .collect::<Result<Vec<_>, Error>>()?,
        None => Vec::new(),
    };
    for (name, config) in configs() {
        if !wanted.is_empty() && !wanted.iter().any(|w| w == name) {
            continue;
        }
        println!("== {name}");
        for (robot, params) in &robots {
            synthetic(robot, params, config.clone())?;
        }
        for (shape, demos) in &shapes {
            leave_one_out(shape, demos, &config)?;
        }
    }
    Ok(())
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn window(g: &Generated, v: ViaPoint) -> Option<(f64, f64)> {
    let p = g.plan.point(v)?;
    let d = g.plan.duration();
    Some((p.arrive / d, p.leave / d))
}

fn nearest(s: &[f64], x: f64) -> usize {
    (0..s.len())
        .min_by(|&a, &b| (s[a] - x).abs().total_cmp(&(s[b] - x).abs()))
        .unwrap_or(0)
}

/// (median, 90th percentile, max).
fn quantiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (v[n / 2], v[(9 * n) / 10], v[n - 1])
}

fn synthetic(robot: &Robot, params: &SynthParams, config: LearnConfig) -> Result<(), Error> {
    let demos = generate_detailed(robot, params, 4, 7)?;
    let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
    let (skill, report) = Skill::learn(&set, Some(robot), &config)?;
    let lml: f64 = report.fits.iter().map(|f| f.lml).sum();
    let s = skill.s();
    let ratio = |frame: &str, v: ViaPoint| -> Option<f64> {
        let var = &report.variance.iter().find(|f| f.frame == frame)?.total_var;
        let (a, b) = window(&demos[0], v)?;
        let carry = nearest(s, window(&demos[0], ViaPoint::Carry)?.0);
        Some(var[nearest(s, 0.5 * (a + b))] / var[carry])
    };
    let (mut grasp, mut end) = (Vec::new(), Vec::new());
    for seed in 1000..1050 {
        let g = &generate_detailed(robot, params, 1, seed)?[0];
        let scene = g.plan.scene(params.task);
        let policy = skill.reproducer().with_iterations(3).reproduce(
            &robot.chain,
            &scene,
            &g.plan.points[0].q,
            Space::Both,
        )?;
        let (a, b) = window(g, ViaPoint::Grasp).ok_or("no grasp")?;
        let k = nearest(s, 0.5 * (a + b));
        let target = g.plan.point(ViaPoint::Grasp).ok_or("no grasp")?.target;
        grasp.push(dist(&policy.steps[k].position, &target));
        let last = g.plan.points.last().ok_or("empty plan")?;
        let want = robot.chain.forward(&last.q)?.translation.vector;
        let got = &policy.steps.last().ok_or("empty policy")?.position;
        end.push(dist(got, want.as_slice()));
    }
    let (gm, g9, gx) = quantiles(grasp);
    let (em, e9, ex) = quantiles(end);
    let warp = report
        .warps
        .iter()
        .map(|w| w.mean_shift)
        .fold(0.0, f64::max);
    println!(
        "  {:7} LML {:9.1}  var ratio cup {:.2e} trash {:.2e}  grasp mm med {:.2} p90 {:.2} max {:.2}  end mm med {:.2} p90 {:.2} max {:.2}  max mean warp {:.4}",
        robot.name,
        lml,
        ratio("cup", ViaPoint::Grasp).unwrap_or(f64::NAN),
        ratio("trash", ViaPoint::Pour).unwrap_or(f64::NAN),
        1e3 * gm,
        1e3 * g9,
        1e3 * gx,
        1e3 * em,
        1e3 * e9,
        1e3 * ex,
        warp
    );
    Ok(())
}

/// The 7 demonstrations of a LASA fixture (`demo,t,x,y`, mm) with `start` and `goal` frames.
fn lasa_shape(path: &Path) -> Result<Vec<Demonstration>, Error> {
    let mut rows: Vec<LasaRows> = Vec::new();
    let mut rdr = csv::Reader::from_path(path)?;
    for rec in rdr.records() {
        let rec = rec?;
        let d: usize = rec[0].parse()?;
        if rows.last().is_none_or(|r| r.0 != d) {
            rows.push((d, Vec::new(), Vec::new(), Vec::new()));
        }
        let r = rows.last_mut().ok_or("no row")?;
        r.1.push(rec[1].parse()?);
        r.2.push(rec[2].parse()?);
        r.3.push(rec[3].parse()?);
    }
    rows.into_iter()
        .map(|(d, t, x, y)| {
            let start = [x[0], y[0]];
            Ok(Demonstration::new(
                format!("demo{d}"),
                t,
                vec!["x".into(), "y".into()],
                vec![x, y],
                vec![
                    SceneObject::at("start", &start),
                    SceneObject::at("goal", &[0.0, 0.0]),
                ],
            )?)
        })
        .collect()
}

/// DTW with Euclidean step cost: total cost over the number of steps of the optimal path (the
/// peers' `dtw_mean_cost`, same tie-breaking).
fn dtw_mean_cost(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![f64::INFINITY; m + 1]; n + 1];
    let mut l = vec![vec![0usize; m + 1]; n + 1];
    d[0][0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            let c = (a[i - 1][0] - b[j - 1][0]).hypot(a[i - 1][1] - b[j - 1][1]);
            let (p, q, r) = (d[i - 1][j - 1], d[i - 1][j], d[i][j - 1]);
            let (best, len) = if p <= q && p <= r {
                (p, l[i - 1][j - 1])
            } else if q <= r {
                (q, l[i - 1][j])
            } else {
                (r, l[i][j - 1])
            };
            d[i][j] = c + best;
            l[i][j] = len + 1;
        }
    }
    d[n][m] / l[n][m] as f64
}

fn leave_one_out(shape: &str, demos: &[Demonstration], config: &LearnConfig) -> Result<(), Error> {
    let (mut start, mut end, mut rmse, mut dtw) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..demos.len() {
        let train: Vec<Demonstration> = demos
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, d)| d.clone())
            .collect();
        let held = &prepare(&demos[k..=k], 100, &Alignment::None)?.demos[0];
        let reference: Vec<[f64; 2]> = (0..100)
            .map(|i| [held.channels[0][i], held.channels[1][i]])
            .collect();
        let (skill, _) = Skill::learn(&train, None, config)?;
        let scene = Scene {
            objects: vec![
                SceneObject::at("start", &reference[0]),
                SceneObject::at("goal", &[0.0, 0.0]),
            ],
            ..Scene::default()
        };
        let policy = skill.reproduce(None::<&SerialChain>, &scene, &[], Space::Both)?;
        let path: Vec<[f64; 2]> = policy
            .steps
            .iter()
            .map(|p| [p.position[0], p.position[1]])
            .collect();
        start.push(dist(&path[0], &reference[0]));
        end.push(path[99][0].hypot(path[99][1]));
        rmse.push(
            (path
                .iter()
                .zip(&reference)
                .map(|(p, r)| (p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2))
                .sum::<f64>()
                / 100.0)
                .sqrt(),
        );
        dtw.push(dtw_mean_cost(&path, &reference));
    }
    let (sm, _, sx) = quantiles(start);
    let (em, _, ex) = quantiles(end);
    let (rm, r9, _) = quantiles(rmse);
    let (dm, d9, _) = quantiles(dtw);
    println!(
        "  LASA {shape:15} start mm med {sm:.3} max {sx:.3}  end mm med {em:.3} max {ex:.3}  RMSE med {rm:.2} p90 {r9:.2}  DTW med {dm:.2} p90 {d9:.2}"
    );
    Ok(())
}
