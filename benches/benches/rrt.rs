//! splice-rrt: RRT-Connect on every shared C-space problem, nearest-neighbour structures and
//! motion validators.
//!
//! `rrt_connect/{problem}` cycles through seeds 1..=100, one solve per criterion iteration, so
//! a sample averages consecutive seeds; `examples/plan_stats.rs` gives the per-seed median
//! that is compared with OMPL's (`../shared/peers/plan/run_ompl.sh`). Three planners per
//! problem: the file's discrete rule (OMPL's work), the exact segment test, and the exact test
//! with two racing workers (`splice plan`'s default). `race/{planner}/{problem}`: one worker
//! against the two race rules on the generated narrow problems of `data/problems/narrow/`.

use std::cell::Cell;
use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use splice_rrt::{
    CheckStats, DiscreteMotionValidator, IterationLimit, KdTree, LinearScan, MotionValidator,
    NearestNeighbors, ParallelParams, ParallelRrtConnect, Planner, ProblemFile, Race,
    RealVectorSpace, RrtConnect, RrtConnectParams, SoaScan, SphereWorld, StateSpace,
};

const PROBLEMS: &[(&str, &str)] = &[
    (
        "cspace_2d_open",
        include_str!("../../rrt/tests/problems/cspace_2d_open.json"),
    ),
    (
        "cspace_2d_cluttered",
        include_str!("../../rrt/tests/problems/cspace_2d_cluttered.json"),
    ),
    (
        "cspace_2d_narrow",
        include_str!("../../rrt/tests/problems/cspace_2d_narrow.json"),
    ),
    (
        "cspace_3d_vampsphere",
        include_str!("../../rrt/tests/problems/cspace_3d_vampsphere.json"),
    ),
    (
        "cspace_6d_open",
        include_str!("../../rrt/tests/problems/cspace_6d_open.json"),
    ),
    (
        "cspace_6d_cluttered",
        include_str!("../../rrt/tests/problems/cspace_6d_cluttered.json"),
    ),
    (
        "cspace_6d_narrow",
        include_str!("../../rrt/tests/problems/cspace_6d_narrow.json"),
    ),
    (
        "cspace_7d_open",
        include_str!("../../rrt/tests/problems/cspace_7d_open.json"),
    ),
    (
        "cspace_7d_cluttered",
        include_str!("../../rrt/tests/problems/cspace_7d_cluttered.json"),
    ),
    (
        "cspace_7d_narrow",
        include_str!("../../rrt/tests/problems/cspace_7d_narrow.json"),
    ),
];

/// The generated narrow problems (`data/problems/narrow/`) of the `race` group: 3-6 D (the 7-D
/// ones take 0.1 s a solve; `examples/race_stats.rs` covers them).
const NARROW: &[(&str, &str)] = &[
    (
        "3d_s1",
        include_str!("../../data/problems/narrow/cspace_3d_narrow_shell_s1.json"),
    ),
    (
        "4d_s1",
        include_str!("../../data/problems/narrow/cspace_4d_narrow_shell_s1.json"),
    ),
    (
        "4d_s2",
        include_str!("../../data/problems/narrow/cspace_4d_narrow_shell_s2.json"),
    ),
    (
        "5d_s1",
        include_str!("../../data/problems/narrow/cspace_5d_narrow_shell_s1.json"),
    ),
    (
        "5d_s2",
        include_str!("../../data/problems/narrow/cspace_5d_narrow_shell_s2.json"),
    ),
    (
        "6d_s2",
        include_str!("../../data/problems/narrow/cspace_6d_narrow_shell_s2.json"),
    ),
];

/// Large enough never to stop a solve of these problems (they take < 2·10⁶ iterations).
const BUDGET: IterationLimit = IterationLimit(50_000_000);
const SEEDS: u64 = 100;

fn rrt_connect(c: &mut Criterion) {
    let mut g = c.benchmark_group("rrt_connect");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for (name, text) in PROBLEMS {
        let file = ProblemFile::from_json_str(text).unwrap();
        let problem = file.cspace_problem().unwrap();
        let exact = file.cspace_problem_exact().unwrap();
        let mut rrt = RrtConnect::new(RrtConnectParams::default());
        let seed = Cell::new(0u64);
        g.bench_with_input(BenchmarkId::new("discrete", name), &problem, |b, p| {
            b.iter(|| {
                seed.set(seed.get() % SEEDS + 1);
                rrt.set_seed(seed.get());
                black_box(rrt.solve(p, BUDGET).unwrap().stats.iterations)
            })
        });
        g.bench_with_input(BenchmarkId::new("exact_segments", name), &exact, |b, p| {
            b.iter(|| {
                seed.set(seed.get() % SEEDS + 1);
                rrt.set_seed(seed.get());
                black_box(rrt.solve(p, BUDGET).unwrap().stats.iterations)
            })
        });
        // What `splice plan` runs by default: exact segments, two racing workers, the one that
        // connects in the fewest iterations wins.
        let mut race = ParallelRrtConnect::new(ParallelParams::default());
        g.bench_with_input(BenchmarkId::new("parallel2_exact", name), &exact, |b, p| {
            b.iter(|| {
                seed.set(seed.get() % SEEDS + 1);
                race.set_seed(seed.get());
                black_box(race.solve(p, BUDGET).unwrap().stats.iterations)
            })
        });
    }
    g.finish();
}

/// One worker against the races, on the generated narrow problems (exact segments), in the
/// same run: `one` is the single-threaded planner, `first_to_connect` the default race of two
/// (pooled threads, solo stretch in time), `fewest_iterations` the deterministic race of two
/// (the default solo stretch in iterations, the winner by work on the race's clock; on the pool).
/// Each iteration is one solve of the next seed of 1..=40, so a sample averages seeds.
fn race(c: &mut Criterion) {
    let mut g = c.benchmark_group("race");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for (name, text) in NARROW {
        let file = ProblemFile::from_json_str(text).unwrap();
        let exact = file.cspace_problem_exact().unwrap();
        let planners = [
            ("one", 1, Race::default()),
            ("first_to_connect", 2, Race::first_to_connect()),
            (
                "fewest_iterations",
                2,
                Race::FewestIterations {
                    solo_iterations: splice_rrt::defaults::PARALLEL_SOLO_ITERATIONS,
                },
            ),
        ];
        for (label, threads, rule) in planners {
            let mut planner = ParallelRrtConnect::new(ParallelParams {
                threads,
                race: rule,
                ..Default::default()
            });
            let seed = Cell::new(0u64);
            g.bench_with_input(BenchmarkId::new(label, name), &exact, |b, p| {
                b.iter(|| {
                    seed.set(seed.get() % 40 + 1);
                    planner.set_seed(seed.get());
                    black_box(planner.solve(p, BUDGET).unwrap().stats.iterations)
                })
            });
        }
    }
    g.finish();
}

/// 256 queries against `n` uniform states in `[-1, 1]^d`.
fn nn_bench<N: NearestNeighbors>(c: &mut Criterion, name: &str, d: usize) {
    let mut g = c.benchmark_group(format!("nearest_neighbour_{d}d"));
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600));
    let space = RealVectorSpace::new(vec![-1.0; d], vec![1.0; d]).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for n in [16usize, 64, 256, 1024, 4096] {
        let mut data = vec![0.0; n * d];
        let mut nn = N::default();
        for id in 0..n {
            space.sample_uniform(&mut rng, &mut data[id * d..(id + 1) * d]);
            nn.insert(&space, &data[..(id + 1) * d], id);
        }
        let mut queries = vec![0.0; 256 * d];
        for q in queries.chunks_exact_mut(d) {
            space.sample_uniform(&mut rng, q);
        }
        g.bench_function(BenchmarkId::new(name, n), |b| {
            b.iter(|| {
                let mut acc = 0usize;
                for q in queries.chunks_exact(d) {
                    acc += nn.nearest(&space, &data, q);
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

fn nearest_neighbour(c: &mut Criterion) {
    for d in [3, 7] {
        nn_bench::<KdTree>(c, "kd_tree", d);
        nn_bench::<SoaScan>(c, "soa_scan", d);
        nn_bench::<LinearScan>(c, "linear_scan", d);
    }
}

fn motion_bench<V: MotionValidator<RealVectorSpace>>(c: &mut Criterion, name: &str, mv: &V) {
    let (_, text) = PROBLEMS[8];
    let file = ProblemFile::from_json_str(text).unwrap();
    let space = file.space().unwrap();
    let world: SphereWorld = file.sphere_world().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let d = space.dimension();
    // 256 motions from valid states, of range length (0.2 × extent) as RRT-Connect makes them.
    let range = 0.2 * space.maximum_extent();
    let mut motions = Vec::new();
    let (mut a, mut t, mut b) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    while motions.len() < 256 {
        space.sample_uniform(&mut rng, &mut a);
        space.sample_uniform(&mut rng, &mut t);
        use splice_rrt::ValidityChecker;
        if !world.is_valid(&a) {
            continue;
        }
        let dist = space.distance(&a, &t);
        space.interpolate(&a, &t, (range / dist).min(1.0), &mut b);
        motions.push((a.clone(), b.clone()));
    }
    let mut g = c.benchmark_group("motion_validator");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600));
    g.bench_function(name, |bch| {
        let mut scratch = vec![0.0; d];
        bch.iter(|| {
            let mut st = CheckStats::default();
            let mut ok = 0;
            for (a, b) in &motions {
                ok += usize::from(mv.check_motion(&space, &world, a, b, &mut scratch, &mut st));
            }
            black_box((ok, st))
        })
    });
    g.finish();
}

fn motion_validator(c: &mut Criterion) {
    let (_, text) = PROBLEMS[8];
    let file = ProblemFile::from_json_str(text).unwrap();
    let discrete: DiscreteMotionValidator = file.motion_validator().unwrap();
    let exact = file.sphere_world().unwrap();
    motion_bench(c, "discrete/cspace_7d_cluttered", &discrete);
    motion_bench(c, "exact_segments/cspace_7d_cluttered", &exact);
}

criterion_group!(
    benches,
    rrt_connect,
    race,
    nearest_neighbour,
    motion_validator
);
criterion_main!(benches);
