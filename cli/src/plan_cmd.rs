//! `splice plan FILE.json`: solve a planning problem with RRT-Connect.

use std::path::PathBuf;

use anyhow::{Context, bail};
use splice_rrt::{
    DiscreteMotionValidator, PlanStats, Planner, Problem, ProblemFile, ProblemKind,
    RealVectorSpace, RrtConnect, RrtConnectParams, Simplifier, SimplifyParams, SimplifyReport,
    TimeLimit, Unconstrained, ValidityChecker,
};

/// Arguments of `splice plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanArgs {
    /// A problem file in the `rrtc-bench-problem` JSON format.
    file: PathBuf,
    /// Seed of the planner (same seed, same path).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time limit of the solve, in seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Shorten the path (shortcutting and vertex reduction) after solving.
    #[arg(long)]
    simplify: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, serde::Serialize)]
struct Output<'a> {
    problem: &'a str,
    solved: bool,
    time_s: f64,
    path: Vec<Vec<f64>>,
    length: f64,
    stats: PlanStats,
    #[serde(skip_serializing_if = "Option::is_none")]
    simplify: Option<SimplifyReport>,
}

/// Runs `splice plan`.
pub(crate) fn run(args: &PlanArgs) -> anyhow::Result<()> {
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        bail!(
            "--time-limit must be a positive number of seconds, got {}",
            args.time_limit
        );
    }
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("cannot read {}", args.file.display()))?;
    let file =
        ProblemFile::from_json_str(&text).with_context(|| format!("{}", args.file.display()))?;
    match file.kind {
        ProblemKind::Cspace => {
            let problem = file
                .cspace_problem()
                .with_context(|| format!("{}", args.file.display()))?;
            solve_and_report(args, &file.name, &problem)
        }
        ProblemKind::Robot => {
            let problem = splice_hybrid::robot_problem(&file)
                .with_context(|| format!("{}", args.file.display()))?;
            solve_and_report(args, &file.name, &problem)
        }
    }
}

/// Solves, optionally simplifies, and prints; the same for C-space and robot problems.
fn solve_and_report<V: ValidityChecker>(
    args: &PlanArgs,
    name: &str,
    problem: &Problem<RealVectorSpace, V, Unconstrained, DiscreteMotionValidator>,
) -> anyhow::Result<()> {
    let mut planner = RrtConnect::new(RrtConnectParams {
        seed: args.seed,
        ..Default::default()
    });
    let solution = planner.solve(problem, TimeLimit::seconds(args.time_limit))?;
    let mut path = solution.path.clone();
    let mut time_s = solution.stats.time.as_secs_f64();
    let simplify = (args.simplify && solution.is_exact()).then(|| {
        let rep = Simplifier::new(SimplifyParams {
            seed: args.seed,
            ..Default::default()
        })
        .simplify(problem, &mut path);
        time_s += rep.time.as_secs_f64();
        rep
    });
    let out = Output {
        problem: name,
        solved: solution.is_exact(),
        time_s,
        length: path.length(problem.space()),
        path: path.to_vecs(),
        stats: solution.stats,
        simplify,
    };
    if args.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        print_table(&out);
    }
    Ok(())
}

fn print_table(o: &Output<'_>) {
    let s = &o.stats;
    println!("problem        {}", o.problem);
    println!(
        "solved         {}",
        if o.solved {
            "yes"
        } else {
            "no (approximate path to the closest state)"
        }
    );
    println!("time           {:.3} ms", o.time_s * 1e3);
    println!("iterations     {}", s.iterations);
    println!(
        "tree sizes     start {} / goal {}",
        s.start_tree_size, s.goal_tree_size
    );
    println!(
        "checks         {} states, {} motions",
        s.checks.state_checks, s.checks.motion_checks
    );
    if !o.solved {
        println!("goal distance  {:.6}", s.goal_distance);
    }
    if let Some(r) = &o.simplify {
        println!(
            "simplified     {} -> {} states, length {:.4} -> {:.4}, {:.3} ms",
            r.states_before,
            r.states_after,
            r.length_before,
            r.length_after,
            r.time.as_secs_f64() * 1e3
        );
    }
    println!(
        "path           {} states, length {:.4}",
        o.path.len(),
        o.length
    );
    for (i, q) in o.path.iter().enumerate() {
        let cells: Vec<String> = q.iter().map(|x| format!("{x:>10.6}")).collect();
        println!("  {i:>4}  {}", cells.join(" "));
    }
}
