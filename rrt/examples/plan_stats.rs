//! Planning-quality statistics over seeds, as OMPL's Benchmark reports them (criterion only
//! measures time): success rate within a time limit, median / p90 solve time, median validity
//! checks, tree sizes and path length, per shared C-space problem.
//!
//! `cargo run --release -p splice-rrt --example plan_stats -- [SEEDS] [TIME_LIMIT_S] [--simplify] [--exact]`
//! (`--exact`: plan with the exact segment-vs-sphere motion validator instead of the discrete rule;
//! `--threads=N`: the OR-parallel planner with N workers instead of the single-threaded one;
//! its rule, [`Race`]: by default `Race::default()` (the deterministic race by iteration
//! count, as `splice plan` runs it), `--race=first` the timed first-to-connect race,
//! `--race=fewest` the deterministic one with `--solo-iterations=N`; `--solo-us=N`: the first
//! rule's solo stretch in microseconds; `--force-race`: race even when the machine's cores are
//! all taken)
//! (`PROBLEM=6d_narrow` runs only the problems whose name contains it;
//! `--dir=PATH`: the problem files of another folder, e.g. `--dir=data/problems/narrow`, the
//! generated narrow problems).

use std::time::Duration;

use splice_rrt::{
    MotionValidator, ParallelParams, ParallelRrtConnect, Problem, ProblemFile, ProblemKind, Race,
    RealVectorSpace, Simplifier, SimplifyParams, SphereWorld, TimeLimit, Unconstrained, defaults,
};

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let pos = q * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let simplify = args.iter().any(|a| a == "--simplify");
    let exact = args.iter().any(|a| a == "--exact");
    let threads: usize = args
        .iter()
        .find_map(|a| a.strip_prefix("--threads="))
        .map(str::parse)
        .transpose()?
        .unwrap_or(1);
    let race = match args.iter().find_map(|a| a.strip_prefix("--race=")) {
        None => Race::default(),
        Some("first") => Race::FirstToConnect {
            solo: match args.iter().find_map(|a| a.strip_prefix("--solo-us=")) {
                Some(us) => Duration::from_micros(us.parse()?),
                None => defaults::PARALLEL_SOLO_TIME,
            },
            skip_when_busy: !args.iter().any(|a| a == "--force-race"),
        },
        Some("fewest") => Race::FewestIterations {
            solo_iterations: args
                .iter()
                .find_map(|a| a.strip_prefix("--solo-iterations="))
                .map(str::parse)
                .transpose()?
                .unwrap_or(defaults::PARALLEL_SOLO_ITERATIONS),
        },
        Some(other) => return Err(format!("--race={other}: first or fewest").into()),
    };
    let nums: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let seeds: u64 = nums.first().map(|s| s.parse()).transpose()?.unwrap_or(100);
    let limit: f64 = nums.get(1).map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let dir = args
        .iter()
        .find_map(|a| a.strip_prefix("--dir="))
        .unwrap_or(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/problems"));
    let mut files: Vec<_> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    println!(
        "problem,seeds,solved,mean_ms,median_ms,p90_ms,max_ms,median_state_checks,median_iterations,median_tree_nodes,median_length,median_simplified_length,median_simplify_ms"
    );
    for f in files {
        let file = ProblemFile::from_json_str(&std::fs::read_to_string(&f)?)?;
        let only = std::env::var("PROBLEM").unwrap_or_default();
        if file.kind != ProblemKind::Cspace || !file.name.contains(&only) {
            continue;
        }
        if exact {
            run(
                &file,
                &file.cspace_problem_exact()?,
                seeds,
                limit,
                simplify,
                (threads, race),
            );
        } else {
            run(
                &file,
                &file.cspace_problem()?,
                seeds,
                limit,
                simplify,
                (threads, race),
            );
        }
    }
    Ok(())
}

fn run<M: MotionValidator<RealVectorSpace> + Sync>(
    file: &ProblemFile,
    problem: &Problem<RealVectorSpace, SphereWorld, Unconstrained, M>,
    seeds: u64,
    limit: f64,
    simplify: bool,
    (threads, race): (usize, Race),
) {
    let (mut t, mut checks, mut iters, mut nodes, mut len, mut slen, mut st) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut solved = 0;
    // One planner for all seeds, as the splicer keeps one: its threads start once.
    let mut planner = ParallelRrtConnect::new(ParallelParams {
        threads,
        race,
        ..Default::default()
    });
    for seed in 1..=seeds {
        let stop = TimeLimit::new(Duration::from_secs_f64(limit));
        // one worker is exactly the single-threaded `RrtConnect`
        planner.set_seed(seed);
        let solved_by = planner.solve(problem, stop);
        let Ok(sol) = solved_by else {
            continue;
        };
        if !sol.is_exact() {
            continue;
        }
        solved += 1;
        t.push(sol.stats.time.as_secs_f64() * 1e3);
        checks.push(sol.stats.checks.state_checks as f64);
        iters.push(sol.stats.iterations as f64);
        nodes.push((sol.stats.start_tree_size + sol.stats.goal_tree_size) as f64);
        len.push(sol.path.length(problem.space()));
        if simplify {
            let mut path = sol.path.clone();
            let mut s = Simplifier::new(SimplifyParams {
                seed,
                ..Default::default()
            });
            let rep = s.simplify(problem, &mut path);
            st.push(rep.time.as_secs_f64() * 1e3);
            slen.push(path.length(problem.space()));
        }
    }
    println!(
        "{},{seeds},{solved},{:.4},{:.4},{:.4},{:.4},{:.0},{:.0},{:.0},{:.3},{:.3},{:.4}",
        file.name,
        t.iter().sum::<f64>() / t.len().max(1) as f64,
        quantile(&mut t, 0.5),
        quantile(&mut t, 0.9),
        quantile(&mut t, 1.0),
        quantile(&mut checks, 0.5),
        quantile(&mut iters, 0.5),
        quantile(&mut nodes, 0.5),
        quantile(&mut len, 0.5),
        quantile(&mut slen, 0.5),
        quantile(&mut st, 0.5),
    );
}
