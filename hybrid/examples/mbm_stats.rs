//! Planning statistics on MotionBenchMaker problem files, per family: success rate, median /
//! p95 / mean planning time, median simplification time, median validity checks, and how many
//! paths stay valid when re-checked state by state at 10× the file's resolution.
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example mbm_stats -- DIR [SEEDS=10] [LIMIT_S=1] [CHECKERS=scalar,vectorised]
//! ```
//!
//! CHECKERS: `vectorised` (the 59-sphere body in SIMD lanes with the rake, what `splice plan`
//! uses), `scalar` (the scalar checker state by state, the baseline), or both, comma-separated;
//! both run in the same process, problem by problem, so the ratio is measured in one sitting.
//!
//! DIR holds `rrtc-bench-problem` robot files (e.g. `tests/problems/mbm`, the 70 shared ones,
//! or all 700 of the Panda or the UR5 written by `scripts/mbm_from_vamp.py`); the family is
//! the file name without the `mbm_` prefix and the `_panda_NNNN` (`_ur5_NNNN`) suffix.
//! Single-threaded RRT-Connect, seeds 0..SEEDS, each solve within LIMIT_S seconds; the
//! simplifier runs on every solved path (its time is not part of the planning time). The last
//! row is over all problems. A problem whose start or goal is invalid under its body has no
//! path: it is named on stderr and counted as `refused`, and it is not in `problems` (one of
//! the 700 MBM Panda problems, table pick 41, has its goal 3.6 mm inside a box); any other
//! error stops the run and names the file.

use std::collections::BTreeMap;
use std::path::{Path as FsPath, PathBuf};
use std::time::Duration;

use splice_hybrid::arm::{Checking, robot_problem_checked};
use splice_rrt::{
    Constraint, MotionValidator, Planner, Problem, ProblemFile, RealVectorSpace, RrtConnect,
    RrtConnectParams, Simplifier, SimplifyParams, StateSpace, TimeLimit, ValidityChecker,
};

/// One solve.
#[derive(Debug, Clone, Copy)]
struct Run {
    solved: bool,
    /// Re-checked at 10× finer resolution (solved runs only).
    fine: bool,
    plan: Duration,
    simplify: Duration,
    checks: u64,
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Solves `problem` with seeds `0..seeds`.
fn runs<V, C, M>(
    problem: &Problem<RealVectorSpace, V, C, M>,
    fine_step: f64,
    seeds: u64,
    limit: f64,
) -> Result<Vec<Run>, Box<dyn std::error::Error>>
where
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<RealVectorSpace>,
{
    let mut out = Vec::new();
    for seed in 0..seeds {
        let mut rrt = RrtConnect::new(RrtConnectParams {
            seed,
            ..Default::default()
        });
        let s = rrt.solve(problem, TimeLimit::seconds(limit))?;
        let solved = s.is_exact();
        let (mut fine, mut simplify) = (false, Duration::ZERO);
        if solved {
            fine = s.path.check_at_resolution(problem, fine_step).is_ok();
            let mut path = s.path.clone();
            simplify = Simplifier::new(SimplifyParams {
                seed,
                ..Default::default()
            })
            .simplify(problem, &mut path)
            .time;
        }
        out.push(Run {
            solved,
            fine,
            plan: s.stats.time,
            simplify,
            checks: s.stats.checks.state_checks,
        });
    }
    Ok(out)
}

fn family(name: &str) -> String {
    let stem = name.strip_prefix("mbm_").unwrap_or(name);
    // `<family>_<robot>_NNNN`: drop the last two words.
    let mut parts: Vec<&str> = stem.split('_').collect();
    if parts.len() > 2 {
        parts.truncate(parts.len() - 2);
    }
    parts.join("_")
}

/// The problems of one family (or all) and their solves.
#[derive(Debug, Default)]
struct Family {
    problems: usize,
    /// Problems whose start or goal is invalid under the file's body: no path exists.
    refused: usize,
    runs: Vec<Run>,
}

fn print_row(name: &str, family: &Family) {
    let (problems, refused, runs) = (family.problems, family.refused, &family.runs);
    let solved: Vec<&Run> = runs.iter().filter(|r| r.solved).collect();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut plan: Vec<f64> = solved.iter().map(|r| ms(r.plan)).collect();
    let mut simp: Vec<f64> = solved.iter().map(|r| ms(r.simplify)).collect();
    let mut checks: Vec<f64> = solved.iter().map(|r| r.checks as f64).collect();
    let mean = plan.iter().sum::<f64>() / plan.len().max(1) as f64;
    println!(
        "{name},{problems},{refused},{},{},{},{:.1},{:.4},{:.4},{:.4},{:.4},{:.0}",
        runs.len(),
        solved.len(),
        solved.iter().filter(|r| r.fine).count(),
        100.0 * solved.len() as f64 / runs.len().max(1) as f64,
        quantile(&mut plan, 0.5),
        quantile(&mut plan, 0.95),
        mean,
        quantile(&mut simp, 0.5),
        quantile(&mut checks, 0.5),
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(
        args.first()
            .ok_or("usage: mbm_stats DIR [SEEDS] [LIMIT_S]")?,
    );
    let seeds: u64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(10);
    let limit: f64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let checkers: Vec<(&str, Checking)> = args
        .get(3)
        .map_or("scalar,vectorised", String::as_str)
        .split(',')
        .map(|c| match c {
            "scalar" => Ok(("scalar", Checking::Scalar)),
            "vectorised" => Ok(("vectorised", Checking::Auto)),
            other => Err(format!("unknown checker `{other}` (scalar, vectorised)")),
        })
        .collect::<Result<_, _>>()?;
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    let mut by_family: BTreeMap<(usize, String), Family> = BTreeMap::new();
    for p in &paths {
        let with_path = |e: &dyn std::fmt::Display| format!("{}: {e}", p.display());
        let file =
            ProblemFile::from_json_str(&std::fs::read_to_string(p)?).map_err(|e| with_path(&e))?;
        let fine_step = file.resolution * file.space()?.maximum_extent() / 10.0;
        for (k, &(_, checking)) in checkers.iter().enumerate() {
            let dir = p.parent().or(Some(FsPath::new(".")));
            let entry = by_family.entry((k, family(&file.name))).or_default();
            let problem = match robot_problem_checked(&file, dir, checking) {
                Ok(problem) => problem,
                // No path exists: the problem is reported, counted, and not solved.
                Err(e) if e.is_invalid_endpoint() => {
                    eprintln!("refused {}", with_path(&e));
                    entry.refused += 1;
                    continue;
                }
                Err(e) => return Err(with_path(&e).into()),
            };
            entry.problems += 1;
            entry.runs.extend(runs(&problem, fine_step, seeds, limit)?);
        }
    }
    println!(
        "checker,family,problems,refused,runs,solved,valid_10x_finer,success_pct,median_ms,p95_ms,mean_ms,median_simplify_ms,median_state_checks"
    );
    for (k, (name, _)) in checkers.iter().enumerate() {
        let mut all = Family::default();
        for ((_, family), f) in by_family.range((k, String::new())..(k + 1, String::new())) {
            print_row(&format!("{name},{family}"), f);
            all.problems += f.problems;
            all.refused += f.refused;
            all.runs.extend_from_slice(&f.runs);
        }
        print_row(&format!("{name},all"), &all);
    }
    Ok(())
}
