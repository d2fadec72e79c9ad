//! splice-hybrid: robot planning on the shared robot problem (the Panda sphere cage, VAMP's scene
//! with our Panda's link capsules), one arm validity check, and the upright projection.
//!
//! `robot_plan/panda_sphere_cage` cycles through seeds 0..100, one solve per iteration, so the
//! figure is a mean over consecutive seeds; VAMP's reported median on this scene is the far
//! anchor (`shared/peers/README.md`).

#![allow(missing_docs)]

use std::cell::Cell;
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use splice_hybrid::arm::{robot_problem, upright_constraint};
use splice_kinematics::Robot;
use splice_rrt::{
    Constraint, IterationLimit, Planner, ProblemFile, RrtConnect, RrtConnectParams, ValidityChecker,
};

const CAGE: &str = include_str!("../../hybrid/tests/problems/robot_panda_sphere_cage.json");

fn robot_plan(c: &mut Criterion) {
    let file = ProblemFile::from_json_str(CAGE).expect("shipped problem parses");
    let problem = robot_problem(&file).expect("shipped problem builds");
    let mut g = c.benchmark_group("robot_plan");
    g.measurement_time(Duration::from_secs(5));
    let seed = Cell::new(0u64);
    g.bench_function("panda_sphere_cage", |b| {
        b.iter(|| {
            let s = seed.get();
            seed.set((s + 1) % 100);
            let mut planner: RrtConnect = RrtConnect::new(RrtConnectParams {
                seed: s,
                ..Default::default()
            });
            black_box(planner.solve(&problem, IterationLimit(100_000)))
        })
    });
    let q = file.start.clone();
    g.bench_function("panda_cage_validity_check", |b| {
        b.iter(|| black_box(problem.checker().is_valid(black_box(&q))))
    });
    g.finish();
}

fn upright_projection(c: &mut Criterion) {
    let panda = Robot::panda();
    let q_ref = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let constraint =
        upright_constraint(&panda.chain, &q_ref, [0.0, 0.0, 1.0], 1e-3).expect("valid reference");
    let tilted = [0.3, -0.6, 0.2, -2.0, 0.1, 1.4, 0.5];
    c.bench_function("upright_projection/panda", |b| {
        b.iter(|| {
            let mut q = tilted;
            black_box(constraint.apply(&q_ref, &mut q));
            q
        })
    });
}

criterion_group!(benches, robot_plan, upright_projection);
criterion_main!(benches);
