//! The generated narrow problems of `data/problems/narrow/`: each file is the generator's
//! output for the seed and parameters it names, and its reference path solves it.

use splice_rrt::{ProblemFile, generate::narrow_shell};

/// Every generated file, parsed.
pub(crate) fn narrow_files() -> Vec<ProblemFile> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/problems/narrow");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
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

#[test]
fn files_are_the_generators_output_in_every_dimension_3_to_7() {
    let files = narrow_files();
    let mut dims: Vec<usize> = files.iter().map(|f| f.dimension).collect();
    dims.dedup();
    assert_eq!(dims, vec![3, 4, 5, 6, 7]);
    for f in &files {
        let g = f.generator.as_ref().unwrap();
        let seed = g["seed"].as_u64().unwrap();
        let flips = g["params"]["flips"].as_u64().unwrap() as usize;
        let mut again = narrow_shell(f.dimension, flips, seed).unwrap();
        // The example adds the reference solution after solving.
        again.reference_solution = f.reference_solution.clone();
        assert_eq!(&again, f, "{}", f.name);
    }
}

#[test]
fn reference_paths_are_valid_at_ten_times_the_resolution() {
    for f in narrow_files() {
        let p = f.cspace_problem().unwrap();
        let r = f.reference_solution.as_ref().unwrap();
        let path = splice_rrt::Path::from_states(f.dimension, r.path.iter().map(Vec::as_slice));
        assert_eq!(path.state(0), p.start(), "{}", f.name);
        assert_eq!(path.state(path.len() - 1), p.goal(), "{}", f.name);
        let fine = f.motion_validator().unwrap().max_step() / 10.0;
        assert_eq!(path.check_at_resolution(&p, fine), Ok(()), "{}", f.name);
        assert_eq!(f.straight_line_valid, Some(false), "{}", f.name);
    }
}

/// Dynamic domain's purpose, on the narrow passages: fewer checks for the same answers. Its
/// figures over 100 seeds (`plan_stats --dir=data/problems/narrow`) are 2–8× fewer checks; this
/// asserts the direction on 20 fixed seeds of the files up to 5-D.
#[test]
fn dynamic_domain_solves_the_narrow_passages_with_fewer_checks() {
    use splice_rrt::{IterationLimit, Planner, RrtConnect, RrtConnectParams};
    for f in narrow_files().iter().filter(|f| f.dimension <= 5) {
        let p = f.cspace_problem().unwrap();
        let mut checks = [0u64; 2];
        for (on, total) in [false, true].into_iter().zip(&mut checks) {
            for seed in 0..20 {
                let mut rrt = RrtConnect::new(RrtConnectParams {
                    seed,
                    dynamic_domain: on,
                    ..Default::default()
                });
                let s = rrt.solve(&p, IterationLimit(1_000_000)).unwrap();
                assert!(s.is_exact(), "{} seed {seed} domain {on}", f.name);
                assert_eq!(s.path.check(&p), Ok(()), "{} seed {seed}", f.name);
                *total += s.stats.checks.state_checks;
            }
        }
        assert!(
            checks[1] < checks[0],
            "{}: {} checks with the dynamic domain, {} without",
            f.name,
            checks[1],
            checks[0]
        );
    }
}
