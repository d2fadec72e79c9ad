//! `splice plan FILE.json`: solve a planning problem with RRT-Connect.
//!
//! The time limit covers the solve and, with `--simplify`, the simplification (which gets what
//! the solve left); the command returns within it plus `defaults::TIME_LIMIT_MARGIN`, file
//! reading included. No solution within the limit is a result, printed like a solution, with
//! exit status [`EXIT_UNSOLVED`].

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, bail};
use splice_rrt::{
    MotionValidator, ParallelParams, ParallelRrtConnect, Path, PlanStats, Problem, ProblemFile,
    ProblemKind, Race, RealVectorSpace, RrtConnectParams, Simplifier, SimplifyParams,
    SimplifyReport, Solution, TimeLimit, Unconstrained, ValidityChecker, defaults,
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
    /// A robot path was found, but the time ran out during its re-check at this many times
    /// the file's resolution.
    uncertified: Option<u32>,
}

impl std::fmt::Display for Unsolved {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(factor) = self.uncertified {
            return write!(
                f,
                "a path was found, but the time limit of {} s ran out while it was re-checked \
                 at {factor}x the file's resolution, so it is not certified; a longer \
                 --time-limit gives the re-check time",
                self.limit_s
            );
        }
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
    /// the least work (state checks) wins, so the same seed and thread count give the same path (see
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

/// A robot path's certificate: valid state by state at `factor`× the file's resolution.
#[derive(Debug, Clone, Copy, serde::Serialize)]
struct Certification {
    factor: u32,
    /// The first path failed the finer re-check, and the problem was solved again at that
    /// resolution.
    refined: bool,
    /// The path passed the finer re-check (false: the time limit ran out during it, and the
    /// plan counts as unsolved).
    valid: bool,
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
    /// Robot problems: the resolution the path is certified at.
    #[serde(skip_serializing_if = "Option::is_none")]
    certified: Option<Certification>,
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
            certify_and_report(args, &file.name, &problem)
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

/// Robot paths are certified at this many times the file's resolution (the issue's
/// acceptance: valid when re-checked state by state 10× finer).
const CERTIFY_FACTOR: u32 = 10;

/// The planner of `args`, with `solo_iterations` alone before a race by iteration count.
fn planner(args: &PlanArgs, solo_iterations: u64) -> ParallelRrtConnect {
    ParallelRrtConnect::new(ParallelParams {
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
    })
}

/// What a solve produced, ready to print.
struct Planned {
    solution: Solution,
    path: Path,
    time: Duration,
    threads: usize,
    certified: Option<Certification>,
}

/// C-space: solves, optionally simplifies (against the problem's own rule, which the exact
/// segment test makes exact), and prints.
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
    let mut planner = planner(args, solo_iterations);
    let solution = planner.solve(problem, TimeLimit::seconds(args.time_limit))?;
    let planned = Planned {
        path: solution.path.clone(),
        time: solution.stats.time,
        threads: planner.threads(),
        certified: None,
        solution,
    };
    simplify_and_report(args, name, motion, problem, planned)
}

/// Robot problems: the discrete rule may accept an edge that clips an obstacle between two of
/// its states, so the path is certified at [`CERTIFY_FACTOR`]× the file's resolution (re-planned
/// at that resolution when the first path fails there), and `--simplify` shortens it against
/// that finer rule, so the printed path is valid state by state at the finer resolution.
fn certify_and_report(
    args: &PlanArgs,
    name: &str,
    problem: &splice_hybrid::arm::RobotProblem,
) -> anyhow::Result<()> {
    let mut planner = planner(args, ROBOT_SOLO);
    let limit = TimeLimit::seconds(args.time_limit).limit();
    let c = splice_hybrid::arm::solve_certified(&mut planner, problem, limit, CERTIFY_FACTOR)?;
    let planned = Planned {
        path: c.solution.path.clone(),
        time: c.time,
        threads: planner.threads(),
        certified: c.solution.is_exact().then_some(Certification {
            factor: CERTIFY_FACTOR,
            refined: c.refined,
            valid: c.certified,
        }),
        solution: c.solution,
    };
    let finer = splice_hybrid::arm::finer_problem(problem, CERTIFY_FACTOR)?;
    simplify_and_report(args, name, Motion::Discrete, &finer, planned)
}

/// Simplifies within what the solve left of the time limit (if asked and solved), prints, and
/// returns [`Unsolved`] for an unsolved plan.
fn simplify_and_report<V, M>(
    args: &PlanArgs,
    name: &str,
    motion: Motion,
    problem: &Problem<RealVectorSpace, V, Unconstrained, M>,
    planned: Planned,
) -> anyhow::Result<()>
where
    V: ValidityChecker,
    M: MotionValidator<RealVectorSpace>,
{
    let Planned {
        solution,
        mut path,
        time,
        threads,
        certified,
    } = planned;
    let limit = TimeLimit::seconds(args.time_limit);
    let mut time_s = time.as_secs_f64();
    // A robot path that could not be certified within the time limit is not a solution.
    let solved = solution.is_exact() && certified.is_none_or(|c| c.valid);
    let simplify = (args.simplify && solved).then(|| {
        let left = limit.limit().saturating_sub(time);
        let rep = Simplifier::new(SimplifyParams {
            seed: args.seed,
            ..Default::default()
        })
        .simplify_within(problem, &mut path, TimeLimit::new(left));
        time_s += rep.time.as_secs_f64();
        rep
    });
    let out = Output {
        problem: name,
        solved,
        time_s,
        length: solved.then(|| path.length(problem.space())),
        path: solved.then(|| path.to_vecs()),
        approximate_path: (!solved).then(|| path.to_vecs()),
        motion,
        threads,
        deterministic: !args.first_to_connect || args.threads == 1,
        certified,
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
            uncertified: certified.filter(|c| !c.valid).map(|c| c.factor),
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
    if let Some(c) = o.certified.filter(|c| !c.valid) {
        println!(
            "certified      no: the time limit ran out while the path was re-checked at {}x \
             the file's resolution",
            c.factor
        );
    }
    if let (Some(c), true) = (o.certified, o.solved) {
        println!(
            "certified      valid at {}x the file's resolution{}",
            c.factor,
            if c.refined {
                " (the first path was not: re-planned at that resolution)"
            } else {
                ""
            }
        );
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
