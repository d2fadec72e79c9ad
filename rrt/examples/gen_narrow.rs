//! Writes the generated narrow-passage problems (`splice_rrt::generate::narrow_shell`) as
//! shared-format JSON files, each verified solvable first.
//!
//! `cargo run --release -p splice-rrt --example gen_narrow -- [OUT_DIR] [FIRST_SEED LAST_SEED]`
//! (default `data/problems/narrow/` of the repository). One problem per dimension 3..=7 and
//! seed (default seeds 1 and 2, the repository's files; other seeds give unseen problems of
//! the same family, for independent checks), two coordinates flipped from start to goal. Each is solved by
//! single-threaded RRT-Connect (seed 1, exact segment-vs-sphere motion test); the path
//! is re-checked state by state at 10× finer resolution, simplified, and stored as the
//! `reference_solution`. A problem that is not solved within 10⁷ iterations is an error.
//! Running it twice writes identical files.

use std::path::PathBuf;

use splice_rrt::format::ReferenceSolution;
use splice_rrt::{
    IterationLimit, Planner, RrtConnect, RrtConnectParams, Simplifier, SimplifyParams,
    generate::narrow_shell,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).map_or_else(
        || {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../data/problems/narrow"
            ))
        },
        PathBuf::from,
    );
    let seed_arg = |i: usize, default: u64| -> Result<u64, Box<dyn std::error::Error>> {
        Ok(std::env::args()
            .nth(i)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(default))
    };
    let seeds = seed_arg(2, 1)?..=seed_arg(3, 2)?;
    std::fs::create_dir_all(&out)?;
    for d in 3..=7 {
        for seed in seeds.clone() {
            let mut file = narrow_shell(d, 2, seed)?;
            // The exact segment test: the reference path is free everywhere, not only at the
            // file's resolution.
            let problem = file.cspace_problem_exact()?;
            let mut rrt = RrtConnect::new(RrtConnectParams {
                seed: 1,
                ..Default::default()
            });
            let sol = rrt.solve(&problem, IterationLimit(10_000_000))?;
            if !sol.is_exact() {
                return Err(format!("{}: not solved in 10^7 iterations", file.name).into());
            }
            let fine = file.resolution * file.extent.unwrap_or(1.0) / 10.0;
            sol.path
                .check_at_resolution(&problem, fine)
                .map_err(|e| format!("{}: {e:?}", file.name))?;
            let mut path = sol.path.clone();
            Simplifier::new(SimplifyParams {
                seed: 1,
                ..Default::default()
            })
            .simplify(&problem, &mut path);
            path.check_at_resolution(&problem, fine)
                .map_err(|e| format!("{}: simplified: {e:?}", file.name))?;
            let round = |x: f64| (x * 1e6).round() / 1e6;
            file.reference_solution = Some(ReferenceSolution {
                method: "splice_rrt RrtConnect (seed 1, exact segment test) + Simplifier \
                         (seed 1); re-checked state by state at 10x finer resolution"
                    .to_string(),
                path: path.to_vecs(),
                length: round(path.length(problem.space())),
                min_continuous_clearance: None,
                verify_solve_seconds: None,
            });
            let name = out.join(format!("{}.json", file.name));
            std::fs::write(&name, serde_json::to_string_pretty(&file)? + "\n")?;
            println!(
                "{}: free fraction {:?}, solved in {} iterations",
                name.display(),
                file.free_fraction_estimate,
                sol.stats.iterations
            );
        }
    }
    Ok(())
}
