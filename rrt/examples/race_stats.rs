//! Does the race pay? One worker against the two race rules, each planner solving all seeds in a
//! block (block order rotating by round, so that load drift is shared), with an A/A pair (one
//! worker twice) to show the noise.
//!
//! `cargo run --release -p splice-rrt --example race_stats -- [SEEDS=20] [ROUNDS=3] [--dir=PATH] [--threads=2] [--solo-us=N] [--solo-iterations=N] [--planners=one_again,first_to_connect]`
//! (default folder: `data/problems/narrow/`, the generated narrow problems; exact segment test;
//! `PROBLEM=5d` runs only the problems whose name contains it).
//!
//! Per problem and planner: the median solve time over the seeds in each round, and across
//! rounds the median of those medians and their range. `ratio` is a planner's round median over
//! the first single worker's in the same round (median of the rounds, and their range);
//! `one_again` is the same single-threaded planner measured a second time, so its ratio is what
//! noise alone gives. `seed_min_median_ms`: each seed's fastest solve over the rounds, the
//! median of those over the seeds (`seed_min_ratio`: over one worker's), which leaves out the
//! minutes in which the machine ran slow for one planner's block but not another's. Planners: `one` (1 worker: `RrtConnect`), `first_to_connect` (the timed
//! race: skipped while the machine's cores are all taken), `first_forced` (the same race, run
//! whatever the load), `fewest_iterations` (the deterministic race, [`defaults::PARALLEL_SOLO_ITERATIONS`] solo
//! iterations).
//! Also printed: the CPU pressure (`/proc/pressure/cpu`, `some avg10`) before each problem.

use std::time::Duration;

use splice_rrt::{IterationLimit, ParallelParams, ParallelRrtConnect, ProblemFile, Race, defaults};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let nums: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let seeds: u64 = nums.first().map(|s| s.parse()).transpose()?.unwrap_or(20);
    let rounds: usize = nums.get(1).map(|s| s.parse()).transpose()?.unwrap_or(3);
    let flag = |name: &str| args.iter().find_map(|a| a.strip_prefix(name));
    let dir = flag("--dir=")
        .map(str::to_string)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../data/problems/narrow").into());
    let threads: usize = flag("--threads=").map(str::parse).transpose()?.unwrap_or(2);
    let solo = flag("--solo-us=")
        .map(|us| us.parse().map(Duration::from_micros))
        .transpose()?
        .unwrap_or(defaults::PARALLEL_SOLO_TIME);
    let solo_iterations = flag("--solo-iterations=")
        .map(str::parse)
        .transpose()?
        .unwrap_or(defaults::PARALLEL_SOLO_ITERATIONS);
    let only = std::env::var("PROBLEM").unwrap_or_default();
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let all: [(&str, usize, Race); 5] = [
        ("one", 1, Race::default()),
        ("one_again", 1, Race::default()),
        (
            "first_to_connect",
            threads,
            Race::FirstToConnect {
                solo,
                skip_when_busy: true,
            },
        ),
        (
            "first_forced",
            threads,
            Race::FirstToConnect {
                solo,
                skip_when_busy: false,
            },
        ),
        (
            "fewest_iterations",
            threads,
            Race::FewestIterations { solo_iterations },
        ),
    ];
    // `--planners=one,first_to_connect`: only these (`one` always comes first, as the baseline).
    // A race's CPU time is paid back by the whole process on a fair-share machine, so planners
    // measured in one process are not independent there: compare the default without racers.
    let chosen: Vec<&str> = flag("--planners=").map_or_else(
        || all.iter().map(|p| p.0).collect(),
        |list| list.split(',').collect(),
    );
    let planners: Vec<(&str, usize, Race)> = all
        .iter()
        .copied()
        .filter(|p| p.0 == "one" || chosen.contains(&p.0))
        .collect();
    println!(
        "problem,planner,seeds,rounds,solved,median_ms,round_min_ms,round_max_ms,ratio,ratio_min,ratio_max,seed_min_median_ms,seed_min_ratio"
    );
    for f in files {
        let file = ProblemFile::from_json_str(&std::fs::read_to_string(&f)?)?;
        if !file.name.contains(&only) {
            continue;
        }
        let problem = file.cspace_problem_exact()?;
        let pressure = std::fs::read_to_string("/proc/pressure/cpu").unwrap_or_default();
        eprintln!(
            "{}: cpu pressure {}",
            file.name,
            pressure.lines().next().unwrap_or("unknown")
        );
        let mut solvers: Vec<ParallelRrtConnect> = planners
            .iter()
            .map(|&(_, threads, race)| {
                ParallelRrtConnect::new(ParallelParams {
                    threads,
                    race,
                    ..Default::default()
                })
            })
            .collect();
        // times[round][planner] = per-seed times in ms; seed_min[planner][seed] = the fastest
        // of the seed's solves over the rounds.
        let mut times = vec![vec![Vec::new(); planners.len()]; rounds];
        let mut seed_min = vec![vec![f64::INFINITY; seeds as usize]; planners.len()];
        let mut solved = vec![0usize; planners.len()];
        for (round, this_round) in times.iter_mut().enumerate() {
            // Each planner solves every seed in one block, as a planner solves the splicer's
            // segments one after another: interleaving planners seed by seed measured each
            // solve with the code and data of another planner in the caches, and two identical
            // single-threaded planners then differed by 7-12 % on the 3-D problems (10 µs
            // solves). The blocks' order rotates from round to round, so load drift is shared.
            for k in 0..planners.len() {
                let i = (k + round) % planners.len();
                let s = &mut solvers[i];
                for seed in 1..=seeds {
                    s.set_seed(seed);
                    let sol = s.solve(&problem, IterationLimit(100_000_000))?;
                    if sol.is_exact() {
                        solved[i] += 1;
                        let ms = sol.stats.time.as_secs_f64() * 1e3;
                        this_round[i].push(ms);
                        let best = &mut seed_min[i][(seed - 1) as usize];
                        *best = best.min(ms);
                    }
                }
            }
        }
        // round_medians[planner][round].
        let round_medians: Vec<Vec<f64>> = (0..planners.len())
            .map(|i| times.iter_mut().map(|r| median(&mut r[i])).collect())
            .collect();
        let min_medians: Vec<f64> = seed_min
            .iter()
            .map(|v| {
                let mut solved: Vec<f64> = v.iter().copied().filter(|t| t.is_finite()).collect();
                median(&mut solved)
            })
            .collect();
        for (i, (name, _, _)) in planners.iter().enumerate() {
            let mut m = round_medians[i].clone();
            let mut ratios: Vec<f64> = (0..rounds)
                .map(|r| round_medians[i][r] / round_medians[0][r])
                .collect();
            let (lo, hi) = (
                m.iter().copied().fold(f64::INFINITY, f64::min),
                m.iter().copied().fold(0.0, f64::max),
            );
            let (rlo, rhi) = (
                ratios.iter().copied().fold(f64::INFINITY, f64::min),
                ratios.iter().copied().fold(0.0, f64::max),
            );
            println!(
                "{},{name},{seeds},{rounds},{},{:.4},{lo:.4},{hi:.4},{:.3},{rlo:.3},{rhi:.3},{:.4},{:.3}",
                file.name,
                solved[i],
                median(&mut m),
                median(&mut ratios),
                min_medians[i],
                min_medians[i] / min_medians[0],
            );
        }
    }
    Ok(())
}
