//! `splice plan FILE.json`: solve a planning problem with RRT-Connect.
//!
//! The time limit covers the solve and, with `--simplify`, the simplification (which gets what
//! the solve left); the command returns within it plus `defaults::TIME_LIMIT_MARGIN`, file
//! reading included. No solution within the limit is a result, printed like a solution, with
//! exit status [`EXIT_UNSOLVED`].

use std::path::PathBuf;

use anyhow::{Context, bail};
use splice_rrt::{
    MotionValidator, ParallelParams, ParallelRrtConnect, PlanStats, Problem, ProblemFile,
    ProblemKind, Race, RealVectorSpace, RrtConnectParams, Simplifier, SimplifyParams,
    SimplifyReport, TimeLimit, Unconstrained, ValidityChecker, defaults,
};

/// How motions between states are checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Motion {
    /// C-space spheres: the exact segment-vs-sphere test, so every state on every edge is valid
    /// (stricter than the file's discrete rule, and faster). Robot problems: the discrete rule.
    Auto,
    /// The file's rule: the states at its resolution along each edge (OMPL's discrete motion
    /// validator).
    Discrete,
    /// The exact segment test (C-space sphere problems only).
    Exact,
}

/// The exit status of a plan that found no solution within its time limit (0: solved, 1: bad
/// input or another error, 2: a bad command line, from clap).
pub(crate) const EXIT_UNSOLVED: u8 = 3;

/// No solution within the budget: not bad input, so it has an exit status of its own
/// ([`EXIT_UNSOLVED`]); the report is printed before it.
#[derive(Debug)]
pub(crate) struct Unsolved {
    limit_s: f64,
    goal_distance: f64,
}

impl std::fmt::Display for Unsolved {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no solution within the time limit of {} s (the closest state reached is {:.6} from \
             the goal); a longer --time-limit or another --seed may find one",
            self.limit_s, self.goal_distance
        )
    }
}

impl std::error::Error for Unsolved {}

/// Arguments of `splice plan`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Exit status: 0 solved; 3 no solution within the time limit (the report \
    says \"not solved\", JSON \"solved\": false with the approximate path and no length); \
    1 bad input or another error; 2 a bad command line."
)]
pub(crate) struct PlanArgs {
    /// A problem file in the `rrtc-bench-problem` JSON format.
    file: PathBuf,
    /// Seed of the planner (same seed, same path).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time limit of the solve and of --simplify together, in seconds; the command returns
    /// within it plus 0.3 s.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    time_limit: f64,
    /// Shorten the path (shortcutting and vertex reduction) after solving.
    #[arg(long)]
    simplify: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// How edges are checked.
    #[arg(long, value_enum, default_value_t = Motion::Auto)]
    motion: Motion,
    /// Racing RRT-Connect searches (one thread each; 0: one per core); the one that connects in
    /// the fewest iterations wins, so the same seed and thread count give the same path (see
    /// --first-to-connect). 1 is the plain single-threaded planner. At most 64: more workers
    /// than cores only share them.
    #[arg(long, default_value_t = defaults::PARALLEL_WORKERS)]
    threads: usize,
    /// Race by time instead: the first worker to connect wins (after 100 µs alone, and no race
    /// while the machine's cores are all taken). Never waits for a slow worker, but which worker
    /// wins depends on timing, so the same seed may give another path.
    #[arg(long)]
    first_to_connect: bool,
}

#[derive(Debug, serde::Serialize)]
struct Output<'a> {
    problem: &'a str,
    solved: bool,
    time_s: f64,
    /// The solution (solved only).
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<Vec<Vec<f64>>>,
    /// Its length (solved only).
    #[serde(skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
    /// Unsolved: the path from the start to the explored state closest to the goal.
    #[serde(skip_serializing_if = "Option::is_none")]
    approximate_path: Option<Vec<Vec<f64>>>,
    motion: Motion,
    threads: usize,
    /// Whether the race was by iteration count (`--deterministic`).
    deterministic: bool,
    stats: PlanStats,
    #[serde(skip_serializing_if = "Option::is_none")]
    simplify: Option<SimplifyReport>,
}

/// Runs `splice plan`; an unsolved plan is printed and then returned as an [`Unsolved`] error.
pub(crate) fn run(args: &PlanArgs) -> anyhow::Result<()> {
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        bail!(
            "--time-limit must be a positive number of seconds, got {}",
            args.time_limit
        );
    }
    if args.threads > defaults::MAX_PARALLEL_WORKERS {
        bail!(
            "--threads must be at most {} (more workers than cores only share them, and \
             starting thousands takes longer than a time limit), got {}",
            defaults::MAX_PARALLEL_WORKERS,
            args.threads
        );
    }
    let text = crate::io::read_json_text(&args.file)?;
    let file =
        ProblemFile::from_json_str(&text).with_context(|| format!("{}", args.file.display()))?;
    let in_file = || format!("{}", args.file.display());
    match (file.kind, args.motion) {
        (ProblemKind::Cspace, Motion::Auto | Motion::Exact) => {
            let problem = file.cspace_problem_exact().with_context(in_file)?;
            solve_and_report(args, &file.name, Motion::Exact, CSPACE_SOLO, &problem)
        }
        (ProblemKind::Cspace, Motion::Discrete) => {
            let problem = file.cspace_problem().with_context(in_file)?;
            solve_and_report(args, &file.name, Motion::Discrete, CSPACE_SOLO, &problem)
        }
        (ProblemKind::Robot, Motion::Exact) => bail!(
            "{}: --motion exact needs sphere obstacles in C-space; robot problems are checked \
             by the discrete rule (--motion discrete or auto)",
            in_file()
        ),
        (ProblemKind::Robot, Motion::Auto | Motion::Discrete) => {
            // A URDF named by a relative path is found beside the problem file.
            let dir = args.file.parent();
            let problem =
                splice_hybrid::arm::robot_problem_in_dir(&file, dir).with_context(in_file)?;
            solve_and_report(args, &file.name, Motion::Discrete, ROBOT_SOLO, &problem)
        }
    }
}

/// The race by iteration count (the default): iterations the first worker searches alone. C-space iterations cost tens
/// of nanoseconds, so waking the helpers pays only on problems that need more than about this.
/// (The default race counts its solo stretch in time, which fits every kind of problem.)
const CSPACE_SOLO: u64 = defaults::PARALLEL_SOLO_ITERATIONS;
/// Robot iterations cost microseconds (forward kinematics and collision of every link): the
/// race pays from the first iteration (Panda sphere cage: median 2.01 ms alone, 1.56 ms racing).
const ROBOT_SOLO: u64 = 0;

/// Solves, optionally simplifies, and prints; the same for C-space and robot problems.
fn solve_and_report<V, M>(
    args: &PlanArgs,
    name: &str,
    motion: Motion,
    solo_iterations: u64,
    problem: &Problem<RealVectorSpace, V, Unconstrained, M>,
) -> anyhow::Result<()>
where
    V: ValidityChecker + Sync,
    M: MotionValidator<RealVectorSpace> + Sync,
{
    let mut planner = ParallelRrtConnect::new(ParallelParams {
        rrt: RrtConnectParams {
            seed: args.seed,
            ..Default::default()
        },
        threads: args.threads,
        race: if args.first_to_connect {
            Race::first_to_connect()
        } else {
            Race::FewestIterations { solo_iterations }
        },
    });
    let limit = TimeLimit::seconds(args.time_limit);
    let solution = planner.solve(problem, limit.clone())?;
    let mut path = solution.path.clone();
    let mut time_s = solution.stats.time.as_secs_f64();
    let simplify = (args.simplify && solution.is_exact()).then(|| {
        // What the solve left of the budget.
        let left = limit.limit().saturating_sub(solution.stats.time);
        let rep = Simplifier::new(SimplifyParams {
            seed: args.seed,
            ..Default::default()
        })
        .simplify_within(problem, &mut path, TimeLimit::new(left));
        time_s += rep.time.as_secs_f64();
        rep
    });
    let solved = solution.is_exact();
    let out = Output {
        problem: name,
        solved,
        time_s,
        length: solved.then(|| path.length(problem.space())),
        path: solved.then(|| path.to_vecs()),
        approximate_path: (!solved).then(|| path.to_vecs()),
        motion,
        threads: planner.threads(),
        deterministic: !args.first_to_connect || args.threads == 1,
        stats: solution.stats,
        simplify,
    };
    if args.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        print_table(&out);
    }
    if !solved {
        return Err(Unsolved {
            limit_s: args.time_limit,
            goal_distance: solution.stats.goal_distance,
        }
        .into());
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
            "not solved (below: the approximate path to the closest state)"
        }
    );
    println!("time           {:.3} ms", o.time_s * 1e3);
    println!(
        "planner        RRT-Connect, {} thread(s){}, {} motion checks",
        o.threads,
        if o.deterministic && o.threads > 1 {
            " (deterministic race)"
        } else {
            ""
        },
        match o.motion {
            Motion::Discrete => "discrete",
            _ => "exact",
        }
    );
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
            "simplified     {} -> {} states, length {:.4} -> {:.4}, {:.3} ms{}",
            r.states_before,
            r.states_after,
            r.length_before,
            r.length_after,
            r.time.as_secs_f64() * 1e3,
            if r.interrupted {
                " (stopped by the time limit)"
            } else {
                ""
            }
        );
    }
    let path = match (&o.path, &o.length, &o.approximate_path) {
        (Some(path), Some(length), _) => {
            println!("path           {} states, length {length:.4}", path.len());
            path
        }
        (_, _, Some(path)) => {
            println!("approximate    {} states", path.len());
            path
        }
        _ => return,
    };
    for (i, q) in path.iter().enumerate() {
        let cells: Vec<String> = q.iter().map(|x| format!("{x:>10.6}")).collect();
        println!("  {i:>4}  {}", cells.join(" "));
    }
}
