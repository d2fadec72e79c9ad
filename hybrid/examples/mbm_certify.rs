//! The acceptance rule of `tests/it/mbm.rs` over any folder of robot problems: every path is
//! solved with [`solve_certified`] at 10× the file's resolution, then re-checked state by state
//! with the scalar `f64` checker at 10× the file's resolution, with exact endpoints.
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example mbm_certify -- DIR [SEEDS=3]
//! ```
//!
//! For the problems nothing here was tuned on: all 700 MotionBenchMaker problems of the Panda
//! or of the UR5, written by `scripts/mbm_from_vamp.py`. A problem whose start or goal is
//! invalid under its body is counted as refused. Prints the runs solved, those re-solved at
//! the finer resolution, and every path that fails the re-check (none should).

use std::path::PathBuf;
use std::time::Duration;

use splice_hybrid::arm::{Checking, robot_problem_checked, solve_certified};
use splice_rrt::{ProblemFile, RrtConnect, RrtConnectParams, StateSpace};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(args.first().ok_or("usage: mbm_certify DIR [SEEDS]")?);
    let seeds: u64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(3);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let (mut runs, mut solved, mut refined, mut refused) = (0, 0, 0, 0);
    let mut invalid = Vec::new();
    for p in &paths {
        let named = |e: &dyn std::fmt::Display| format!("{}: {e}", p.display());
        let file =
            ProblemFile::from_json_str(&std::fs::read_to_string(p)?).map_err(|e| named(&e))?;
        let fast = match robot_problem_checked(&file, Some(&dir), Checking::Auto) {
            Ok(problem) => problem,
            Err(e) if e.is_invalid_endpoint() => {
                eprintln!("refused {}", named(&e));
                refused += 1;
                continue;
            }
            Err(e) => return Err(named(&e).into()),
        };
        let reference = robot_problem_checked(&file, Some(&dir), Checking::Scalar)?;
        let fine = file.resolution * file.space()?.maximum_extent() / 10.0;
        for seed in 0..seeds {
            let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            let c = solve_certified(&mut rrt, &fast, Duration::from_secs(1), 10)?;
            runs += 1;
            refined += usize::from(c.refined);
            if !c.solution.is_exact() {
                continue;
            }
            solved += 1;
            let path = &c.solution.path;
            if let Err(e) = path.check_at_resolution(&reference, fine) {
                invalid.push(format!("{} seed {seed}: {e:?}", file.name));
            }
            let ends = (path.states().next(), path.states().last());
            if ends != (Some(file.start.as_slice()), Some(file.goal.as_slice())) {
                invalid.push(format!("{} seed {seed}: endpoints moved", file.name));
            }
        }
    }
    println!(
        "{solved} of {runs} runs solved ({} problems, {refused} refused), {refined} re-solved at the finer resolution, {} invalid at 10x finer",
        paths.len() - refused,
        invalid.len()
    );
    for line in &invalid {
        println!("invalid: {line}");
    }
    Ok(())
}
