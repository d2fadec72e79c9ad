//! splice-hybrid: robot planning on the shared robot problem (the Panda sphere cage, VAMP's scene
//! with our Panda's link capsules), one arm validity check, and the upright projection.
//!
//! `robot_plan/panda_sphere_cage` cycles through seeds 0..100, one solve per iteration, so the
//! figure is a mean over consecutive seeds; VAMP's reported median on this scene is the far
//! anchor (`shared/peers/README.md`).
//!
//! `hybrid/<robot>/…`: the hybrid reproduction of issue 11 end to end for one scene (a
//! grasp-and-empty skill from 4 synthetic demonstrations, reproduced where demonstration seed
//! 1001 put the cup and the trash, a 6 cm box on the GP path in the middle of the transfer), and
//! its split: GP reproduction, classification, splicing (planning + simplification + re-timing,
//! the collision checks of kept segments included) and re-timing alone. `splice` checks with
//! the vectorised checker through the robot's sphere covers (the default,
//! [`Checking::Auto`]), `splice_scalar` with the scalar one: the same reproduction (asserted
//! before measuring), so their ratio is what the vectorised checker buys the splicer.
//! `world_vectorised` / `world_scalar`: building the reproduction's two checkers.
//!
//! Measured 2026-12-22 on this 2-core AMD EPYC VM (shared), one sitting,
//! `cargo bench -p splice-benches --bench hybrid -- "hybrid/.*/(world|splice)"`:
//! Katana `splice` 1.24 ms against `splice_scalar` 5.73 ms (4.6×), Panda 7.07 ms against
//! 13.4 ms (1.9×); the worlds take 32 µs against 6 µs (Katana) and 43 µs against 12 µs
//! (Panda), counted in `splice`.
//! Again 2026-12-24 (same machine kind and command, after the fused multiply-adds and
//! RRT-Connect's dynamic domain): Katana 0.98 ms against 4.87 ms (5.0×), Panda 7.22 ms against
//! 19.5 ms (2.7×); worlds 25 µs / 6 µs and 43 µs / 9 µs.

#![allow(missing_docs)]

use std::cell::Cell;
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use splice_hybrid::arm::{Checking, robot_problem, upright_constraint};
use splice_hybrid::classify::{SegmentClassifier, SegmentKind};
use splice_hybrid::scenario::obstacle_on_path;
use splice_hybrid::splice::{Outcome, retime::retime, world::World};
use splice_hybrid::{SpliceParams, Splicer};
use splice_kinematics::{Kinematics, Robot};
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{SynthParams, Task, generate_detailed};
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

fn hybrid(c: &mut Criterion) {
    for (robot, params) in [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ] {
        let demos = generate_detailed(&robot, &params, 4, 7).expect("synthetic demonstrations");
        let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
        let (skill, _) = Skill::learn(&set, Some(&robot), &LearnConfig::default()).expect("learns");
        let g = generate_detailed(&robot, &params, 1, 1001)
            .expect("scene")
            .remove(0);
        let scene = g.plan.scene(params.task);
        let start = g.plan.points[0].q.clone();
        let reproduce = || {
            skill
                .reproduce(Some(&robot.chain), &scene, &start, Space::Both)
                .expect("reproduces")
        };
        let policy = reproduce();
        let mut splicer = Splicer::new(
            RrtConnect::new(RrtConnectParams::default()),
            SpliceParams::default(),
        )
        .expect("valid parameters");
        let plain = splicer.splice(&robot, &scene, &policy).expect("splices");
        let transfer = plain
            .segments
            .iter()
            .find(|s| s.kind == SegmentKind::Cut && s.steps.start > 0)
            .expect("a transfer cut");
        let mid = (transfer.steps.start + transfer.steps.end) / 2;
        let boxed = obstacle_on_path(&policy, &scene, mid, 0.03).expect("box placed");
        let r = splicer.splice(&robot, &boxed, &policy).expect("splices");
        assert!(r.infeasible().is_none(), "the bench scene is feasible");
        // A planned segment to re-time alone: its rows as a polyline, at its steps' times.
        let (from, to) = r
            .segments
            .iter()
            .find_map(|s| match &s.outcome {
                Outcome::Planned(p) => Some(p.anchors),
                _ => None,
            })
            .expect("something planned");
        let rows = r.trajectory.as_ref().expect("trajectory");
        let path = splice_rrt::Path::from_states(
            robot.chain.dof(),
            rows[from..=to].iter().map(|s| s.q.as_slice()),
        );
        let times: Vec<f64> = rows[from..=to].iter().map(|s| s.t).collect();
        let classifier = SegmentClassifier::default();
        let mut scalar = Splicer::new(
            RrtConnect::new(RrtConnectParams::default()),
            SpliceParams {
                checking: Checking::Scalar,
                ..SpliceParams::default()
            },
        )
        .expect("valid parameters");
        let same = scalar.splice(&robot, &boxed, &policy).expect("splices");
        assert_eq!(
            same.trajectory, r.trajectory,
            "both checkers, one reproduction"
        );

        let mut g = c.benchmark_group(format!("hybrid/{}", robot.name));
        g.bench_function("end_to_end", |b| {
            b.iter(|| black_box(splicer.splice(&robot, &boxed, &reproduce())))
        });
        g.bench_function("gp_reproduce", |b| b.iter(|| black_box(reproduce())));
        g.bench_function("classify", |b| {
            b.iter(|| black_box(classifier.classify(&policy, Some(&robot.chain))))
        });
        g.bench_function("splice", |b| {
            b.iter(|| black_box(splicer.splice(&robot, &boxed, &policy)))
        });
        g.bench_function("splice_scalar", |b| {
            b.iter(|| black_box(scalar.splice(&robot, &boxed, &policy)))
        });
        g.bench_function("retime", |b| b.iter(|| black_box(retime(&path, &times))));
        // Building the collision world of one reproduction (the vectorised checkers' covers
        // and tables, or the scalar checkers alone).
        let frames: Vec<String> = policy.steps[0]
            .frames
            .iter()
            .map(|f| f.object.clone())
            .collect();
        let grasp = (
            r.carried.as_ref().expect("a carried cup").0.as_str(),
            start.as_slice(),
        );
        for (name, checking) in [
            ("world_vectorised", Checking::Auto),
            ("world_scalar", Checking::Scalar),
        ] {
            g.bench_function(name, |b| {
                b.iter(|| World::checked(&robot, &boxed, &frames, Some(grasp), checking))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, robot_plan, upright_projection, hybrid);
criterion_main!(benches);
