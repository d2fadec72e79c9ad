//! The MotionBenchMaker problems (`tests/problems/mbm/`, a copy of the shared
//! `problems/mbm/`: 10 problems of each of the 7 Panda families, with box, cylinder and sphere
//! obstacles in their `scene`): they build with the 59-sphere body, and every checker agrees
//! with every `validity_samples` label of every file.

use std::path::PathBuf;

use splice_hybrid::arm::{ArmChecker, Checking, robot_problem_checked, robot_problem_in_dir};
use splice_rrt::{BATCH_LANES, ProblemFile, StateBatch, ValidityChecker};

/// The directory of the 70 files.
pub(crate) fn mbm_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/problems/mbm")
}

/// Every MBM problem file, sorted by name.
pub(crate) fn mbm_files() -> Vec<ProblemFile> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(mbm_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| ProblemFile::from_json_str(&std::fs::read_to_string(p).unwrap()).unwrap())
        .collect()
}

/// Labels a checker disagrees with, as readable lines.
fn disagreements(file: &ProblemFile, checker: &ArmChecker) -> Vec<String> {
    let s = file.validity_samples.as_ref().unwrap();
    s.configs
        .iter()
        .zip(&s.valid)
        .enumerate()
        .filter(|(_, (q, l))| checker.is_valid(q) != **l)
        .map(|(i, (q, l))| {
            format!(
                "{} #{i}: file says {l}, ours {:?}",
                file.name,
                checker.explain(q)
            )
        })
        .collect()
}

#[test]
fn seventy_problems_in_seven_families_read_their_scene() {
    let files = mbm_files();
    assert_eq!(files.len(), 70);
    let mut families = std::collections::BTreeMap::new();
    for f in &files {
        let family = f
            .name
            .trim_start_matches("mbm_")
            .rsplitn(3, '_')
            .nth(2)
            .unwrap();
        *families.entry(family.to_owned()).or_insert(0) += 1;
        let p = robot_problem_in_dir(f, Some(&mbm_dir())).unwrap();
        assert_eq!(
            p.range_fraction().to_bits(),
            splice_hybrid::defaults::ROBOT_RANGE_AS_EXTENT_FRACTION.to_bits(),
            "robot problems take the robots' range"
        );
        let cc = p.checker().collision();
        assert_eq!(cc.robot().name, "panda_spherized", "{}", f.name);
        assert_eq!(cc.robot().shapes.len(), 59);
        // The scene's obstacles (between 7 and 21 per family) are all there, none invented.
        let n = f.scene.as_ref().unwrap()["obstacles"]
            .as_array()
            .unwrap()
            .len();
        assert!(n >= 7, "{}: {n} obstacles", f.name);
        assert_eq!(
            cc.obstacle_name(n - 1),
            f.scene.as_ref().unwrap()["obstacles"][n - 1]["name"]
        );
        assert_eq!(
            cc.obstacle_name(n),
            "?",
            "{}: more obstacles than the scene",
            f.name
        );
    }
    assert_eq!(families.len(), 7, "{families:?}");
    assert!(families.values().all(|&n| n == 10), "{families:?}");
}

#[test]
fn both_checkers_agree_with_every_label_of_the_70_files() {
    for checking in [Checking::Scalar, Checking::Auto] {
        let (mut bad, mut valid, mut total) = (Vec::new(), 0, 0);
        for f in &mbm_files() {
            let p = robot_problem_checked(f, Some(&mbm_dir()), checking).unwrap();
            assert_eq!(
                p.checker().spheres().is_some(),
                checking == Checking::Auto,
                "{}: the 59-sphere body is checked vectorised unless asked otherwise",
                f.name
            );
            bad.extend(disagreements(f, p.checker()));
            let s = f.validity_samples.as_ref().unwrap();
            valid += s.valid.iter().filter(|&&v| v).count();
            total += s.valid.len();
        }
        assert!(
            bad.is_empty(),
            "{checking:?}: {} disagreements: {bad:#?}",
            bad.len()
        );
        // Both labels are common, so agreement is informative.
        assert_eq!(total, 70 * 120);
        assert!(
            valid > total / 5 && valid < 4 * total / 5,
            "{valid} of {total} valid"
        );
    }
}

#[test]
fn batches_of_labelled_samples_are_valid_iff_all_their_labels_are() {
    let (mut mixed, mut all_valid) = (0, 0);
    for f in &mbm_files() {
        let p = robot_problem_in_dir(f, Some(&mbm_dir())).unwrap();
        let s = f.validity_samples.as_ref().unwrap();
        for (k, chunk) in s.configs.chunks(BATCH_LANES).enumerate() {
            let labels = &s.valid[k * BATCH_LANES..k * BATCH_LANES + chunk.len()];
            // Every prefix: the batch is valid iff every label in it is.
            for n in 1..=chunk.len() {
                let mut batch = StateBatch::new(7).unwrap();
                for q in &chunk[..n] {
                    assert!(batch.push(q));
                }
                let want = labels[..n].iter().all(|&v| v);
                assert_eq!(p.checker().all_valid(&batch), want, "{} chunk {k}", f.name);
                all_valid += usize::from(want);
                mixed += usize::from(!want && labels[..n].iter().any(|&v| v));
            }
        }
    }
    assert!(
        mixed > 100 && all_valid > 100,
        "{mixed} mixed, {all_valid} valid batches"
    );
}

#[test]
fn a_scene_that_is_not_a_scene_is_refused_with_the_problem_name() {
    let mut f = mbm_files().swap_remove(0);
    f.scene = Some(
        serde_json::json!({"obstacles": [{"name": "x", "shape": {"cone": {}}, "position": [0, 0, 0]}]}),
    );
    let e = robot_problem_in_dir(&f, None).unwrap_err().to_string();
    assert!(e.contains(&f.name) && e.contains("scene"), "{e}");
    f.scene = Some(
        serde_json::json!({"obstacles": [{"name": "x", "shape": {"box": {"half_extents": [0.1, -1, 0.1]}}, "position": [0, 0, 0]}]}),
    );
    let e = robot_problem_in_dir(&f, None).unwrap_err().to_string();
    assert!(e.contains("`x`") && e.contains("half_extents"), "{e}");
}

/// The acceptance: every path returned on the 70 problems × 10 seeds is valid under
/// the file's body (the scalar `f64` checker) re-checked state by state at 10× the file's
/// resolution, with exact endpoints, and at least 99 % are solved within 1 s each.
#[test]
fn seventy_problems_times_ten_seeds_solved_and_valid_at_ten_times_finer_resolution() {
    use splice_hybrid::arm::solve_certified;
    use splice_rrt::{RrtConnect, RrtConnectParams, StateSpace};
    use std::time::Duration;
    let (mut solved, mut refined, mut runs) = (0, 0, 0);
    let mut invalid = Vec::new();
    for f in &mbm_files() {
        let fast = robot_problem_in_dir(f, Some(&mbm_dir())).unwrap();
        let reference = robot_problem_checked(f, Some(&mbm_dir()), Checking::Scalar).unwrap();
        let fine = f.resolution * f.space().unwrap().maximum_extent() / 10.0;
        for seed in 0..10 {
            let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            let c = solve_certified(&mut rrt, &fast, Duration::from_secs(1), 10).unwrap();
            runs += 1;
            refined += usize::from(c.refined);
            if c.solution.is_exact() {
                solved += 1;
                if let Err(e) = c.solution.path.check_at_resolution(&reference, fine) {
                    invalid.push(format!("{} seed {seed}: {e:?}", f.name));
                }
            }
        }
    }
    assert!(invalid.is_empty(), "{invalid:#?}");
    assert!(100 * solved >= 99 * runs, "{solved} of {runs} solved");
    eprintln!("{solved} of {runs} solved, {refined} re-solved at the finer resolution");
}
