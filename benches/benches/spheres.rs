//! The vectorised sphere checker against the scalar one, in the same run (issue 15).
//!
//! - `sphere_check/<family>/…`: 8 configurations of one MotionBenchMaker scene per iteration
//!   (cycling through 512 batches drawn uniformly within the limits, seed 7): `scalar_x8` asks
//!   the scalar checker 8 times, `vectorised_batch` checks them in one batch,
//!   `vectorised_single_x8` one lane at a time.
//! - `mbm_plan/<family>/{scalar,vectorised,vectorised_strict_turns}`: single-threaded
//!   RRT-Connect on the first problem of each family, one solve per iteration cycling through
//!   seeds 0..10 (a mean over seeds); `vectorised_strict_turns` grows the trees in strict turns
//!   as OMPL does, the baseline of the default's balance.
//! - `mbm_plan/panda_sphere_cage/…`: the same on the shared sphere-cage problem.
//!
//! machine: AMD EPYC (2 cores, AVX2 + FMA, no AVX-512; the kernel's AVX2 copy runs), shared
//! with other builds; compare ratios within one run, not figures across runs.

#![allow(missing_docs)]

use std::cell::Cell;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_hybrid::arm::{Checking, RobotProblem, robot_problem_checked};
use splice_kinematics::Kinematics;
use splice_rrt::{
    BATCH_LANES, Planner, ProblemFile, RrtConnect, RrtConnectParams, StateBatch, TimeLimit,
    ValidityChecker,
};

const CAGE: &str = include_str!("../../hybrid/tests/problems/robot_panda_sphere_cage.json");
const FAMILIES: [&str; 7] = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
];

fn mbm_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../hybrid/tests/problems/mbm")
}

/// The first problem file (by name) of a family.
fn first_of(family: &str) -> ProblemFile {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(mbm_dir())
        .expect("the MBM problems are in the repository")
        .map(|e| e.expect("readable directory").path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&format!("mbm_{family}_panda_")))
        })
        .collect();
    paths.sort();
    let text = std::fs::read_to_string(&paths[0]).expect("readable problem");
    ProblemFile::from_json_str(&text).expect("shipped problem parses")
}

/// The problem with the scalar checker, and with the vectorised one.
fn both(file: &ProblemFile) -> [RobotProblem; 2] {
    let build = |c| robot_problem_checked(file, None, c).expect("shipped problem builds");
    [build(Checking::Scalar), build(Checking::Auto)]
}

fn sphere_check(c: &mut Criterion) {
    let mut g = c.benchmark_group("sphere_check");
    g.measurement_time(Duration::from_secs(2));
    g.warm_up_time(Duration::from_millis(500));
    for family in FAMILIES {
        let file = first_of(family);
        let [scalar, fast] = both(&file);
        let limits = scalar.checker().collision().robot().chain.limits().to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let states: Vec<Vec<f64>> = (0..512 * BATCH_LANES)
            .map(|_| {
                limits
                    .iter()
                    .map(|l| rng.random_range(l.lo..l.hi))
                    .collect()
            })
            .collect();
        let batches: Vec<StateBatch> = states
            .chunks(BATCH_LANES)
            .map(|c| {
                let mut b = StateBatch::new(7).expect("7-D");
                for q in c {
                    b.push(q);
                }
                b
            })
            .collect();
        let k = Cell::new(0usize);
        let next = || {
            let i = k.get();
            k.set((i + 1) % batches.len());
            i
        };
        g.bench_function(format!("{family}/scalar_x8"), |b| {
            b.iter(|| {
                let i = next();
                let chunk = &states[i * BATCH_LANES..(i + 1) * BATCH_LANES];
                black_box(
                    chunk
                        .iter()
                        .filter(|q| scalar.checker().is_valid(q))
                        .count(),
                )
            })
        });
        g.bench_function(format!("{family}/vectorised_batch"), |b| {
            b.iter(|| black_box(fast.checker().all_valid(&batches[next()])))
        });
        g.bench_function(format!("{family}/vectorised_single_x8"), |b| {
            b.iter(|| {
                let i = next();
                let chunk = &states[i * BATCH_LANES..(i + 1) * BATCH_LANES];
                black_box(chunk.iter().filter(|q| fast.checker().is_valid(q)).count())
            })
        });
    }
    g.finish();
}

fn plan(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    file: &ProblemFile,
) {
    let [scalar, vectorised] = both(file);
    // The vectorised checker with OMPL's strict turns too: what the trees' balance buys.
    let runs = [
        ("scalar", &scalar, false),
        ("vectorised", &vectorised, false),
        ("vectorised_strict_turns", &vectorised, true),
    ];
    for (label, problem, strict_alternation) in runs {
        let seed = Cell::new(0u64);
        g.bench_function(format!("{name}/{label}"), |b| {
            b.iter(|| {
                let s = seed.get();
                seed.set((s + 1) % 10);
                let mut planner: RrtConnect = RrtConnect::new(RrtConnectParams {
                    seed: s,
                    strict_alternation,
                    ..Default::default()
                });
                black_box(planner.solve(problem, TimeLimit::seconds(1.0)))
            })
        });
    }
}

fn mbm_plan(c: &mut Criterion) {
    let mut g = c.benchmark_group("mbm_plan");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(3));
    g.warm_up_time(Duration::from_millis(500));
    for family in FAMILIES {
        plan(&mut g, family, &first_of(family));
    }
    let cage = ProblemFile::from_json_str(CAGE).expect("shipped problem parses");
    plan(&mut g, "panda_sphere_cage", &cage);
    g.finish();
}

criterion_group!(benches, sphere_check, mbm_plan);
criterion_main!(benches);
