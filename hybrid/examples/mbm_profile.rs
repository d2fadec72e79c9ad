//! Planning alone on MotionBenchMaker problem files, for profiling: no verification and no
//! simplification (which dominate `mbm_stats`' CPU time), only the solves.
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example mbm_profile -- DIR [SEEDS=10] [REPEAT=1]
//! perf record --call-graph dwarf target/release/examples/mbm_profile DIR 10 5
//! ```
//!
//! Each problem of DIR is built once with the vectorised checker (as `splice plan` does) and
//! solved with single-threaded RRT-Connect for seeds `0..SEEDS`, REPEAT times over. Prints
//! the total planning time, the median solve time and the median state checks per solve, and
//! the mean time to set a problem up (reading, parsing, building the checker with its static
//! culling and self-pair pruning).

use std::path::{Path as FsPath, PathBuf};
use std::time::Instant;

use splice_hybrid::arm::{Checking, robot_problem_checked};
use splice_rrt::{Planner, ProblemFile, RrtConnect, RrtConnectParams, TimeLimit};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(
        args.first()
            .ok_or("usage: mbm_profile DIR [SEEDS] [REPEAT]")?,
    );
    let seeds: u64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(10);
    let repeat: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let (mut problems, mut refused) = (Vec::new(), 0usize);
    let setup = Instant::now();
    for p in &paths {
        let file = ProblemFile::from_json_str(&std::fs::read_to_string(p)?)?;
        let parent = p.parent().or(Some(FsPath::new(".")));
        match robot_problem_checked(&file, parent, Checking::Auto) {
            Ok(problem) => problems.push(problem),
            // As `mbm_stats`: a problem whose start or goal is invalid under its body is refused.
            Err(e) => {
                eprintln!("{}: refused: {e}", p.display());
                refused += 1;
            }
        }
    }
    let setup = setup.elapsed().as_secs_f64() * 1e3 / paths.len().max(1) as f64;
    let (mut times, mut checks, mut unsolved) = (Vec::new(), Vec::new(), 0usize);
    let started = Instant::now();
    for _ in 0..repeat {
        for problem in &problems {
            for seed in 0..seeds {
                let mut rrt = RrtConnect::new(RrtConnectParams {
                    seed,
                    ..Default::default()
                });
                let s = rrt.solve(problem, TimeLimit::seconds(1.0))?;
                unsolved += usize::from(!s.is_exact());
                times.push(s.stats.time.as_secs_f64() * 1e3);
                checks.push(s.stats.checks.state_checks as f64);
            }
        }
    }
    let total = started.elapsed().as_secs_f64();
    times.sort_by(f64::total_cmp);
    checks.sort_by(f64::total_cmp);
    let mid = |v: &[f64]| v.get(v.len() / 2).copied().unwrap_or(f64::NAN);
    println!(
        "refused {refused}, solves {}, unsolved {unsolved}, total {total:.3} s, median {:.4} ms, median state checks {:.0}, problem setup {setup:.2} ms each",
        times.len(),
        mid(&times),
        mid(&checks)
    );
    Ok(())
}
