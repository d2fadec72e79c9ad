//! Planning statistics on the shared robot problems: success within a time limit, median and p90
//! solve time, checks, path length, over many seeds (criterion only measures time).
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example robot_plan_stats -- [SEEDS=100] [LIMIT_S=1] [THREADS=1] [SOLO_ITERATIONS=1000]
//! ```
//!
//! THREADS > 1 runs the OR-parallel planner. Every path is also re-checked at 10× the file's
//! resolution (`valid_10x_finer`).

use splice_hybrid::arm::robot_problem;
use splice_rrt::{
    ParallelParams, ParallelRrtConnect, ProblemFile, RrtConnectParams, StateSpace, TimeLimit,
};

const CAGE: &str = include_str!("../tests/problems/robot_panda_sphere_cage.json");

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().map(|s| s.parse()).transpose()?.unwrap_or(100);
    let limit: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let threads: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let solo: u64 = args
        .get(3)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(splice_rrt::defaults::PARALLEL_SOLO_ITERATIONS);
    let file = ProblemFile::from_json_str(CAGE)?;
    let problem = robot_problem(&file)?;
    let fine_step = file.resolution * file.space()?.maximum_extent() / 10.0;
    let (mut times, mut checks, mut lengths, mut solved, mut fine) = (vec![], vec![], vec![], 0, 0);
    for seed in 0..seeds {
        let rrt = RrtConnectParams {
            seed,
            ..Default::default()
        };
        let stop = TimeLimit::seconds(limit);
        // one worker is exactly the single-threaded `RrtConnect`
        let s = ParallelRrtConnect::new(ParallelParams {
            rrt,
            threads,
            race: splice_rrt::Race::FewestIterations {
                solo_iterations: solo,
            },
        })
        .solve(&problem, stop)?;
        if s.is_exact() {
            solved += 1;
            fine += usize::from(s.path.check_at_resolution(&problem, fine_step).is_ok());
            times.push(s.stats.time.as_secs_f64() * 1e3);
            checks.push(s.stats.checks.state_checks as f64);
            lengths.push(s.path.length(problem.space()));
        }
    }
    println!(
        "problem,threads,seeds,solved,valid_10x_finer,median_ms,p90_ms,median_state_checks,median_length"
    );
    println!(
        "{},{threads},{seeds},{solved},{fine},{:.4},{:.4},{:.0},{:.3}",
        file.name,
        quantile(times.clone(), 0.5),
        quantile(times, 0.9),
        quantile(checks, 0.5),
        quantile(lengths, 0.5)
    );
    Ok(())
}
