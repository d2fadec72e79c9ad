//! Benchmarks of splice-lfd (issue 10, acceptance "Criterion benches"): learning a skill from
//! 4 synthetic grasp-and-empty demonstrations × 100 steps on the Katana (2 objects, 11 channels:
//! the joints plus the end effector relative to cup and trash), with the default heteroscedastic
//! squared-exponential GPs and with the homoscedastic Matérn-5/2 kernel (state-space, O(T));
//! reproducing the learned skill in a moved scene (`Space::Both`) on the Katana and the Panda;
//! and a robot-free LASA skill at T = 1000 (learn + reproduce).
//!
//! LASA data: the two subsampled *Angle* demonstrations of `lfd/tests/data/` (201 samples each,
//! compiled in), resampled by `Skill::learn` to T = 1000 steps — so 2 demonstrations × 1000 steps
//! per channel, not the shared fixture's 7 × 1000 (benches may not read `/work/shared`).
//!
//! All data are generated or parsed once, outside the timed loops. Sample sizes and measurement
//! times are small so that the whole file runs in well under two minutes.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use splice_kinematics::{Robot, Scene, SerialChain};
use splice_lfd::demo::{Demonstration, SceneObject};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{KernelChoice, LearnConfig, Skill};
use splice_lfd::synth::{SynthParams, Task, generate, generate_detailed};

const DEMOS: usize = 4;
const DEMO_SEED: u64 = 7;
/// Seed of the held-out scene the skill is reproduced in (objects moved inside the demonstrated box).
const SCENE_SEED: u64 = 1000;
const LASA_STEPS: usize = 1000;

const LASA: [(&str, &str, &str); 2] = [
    (
        "lasa_angle_0.csv",
        include_str!("../../lfd/tests/data/lasa_angle_0.csv"),
        include_str!("../../lfd/tests/data/lasa_angle_0.objects.json"),
    ),
    (
        "lasa_angle_1.csv",
        include_str!("../../lfd/tests/data/lasa_angle_1.csv"),
        include_str!("../../lfd/tests/data/lasa_angle_1.objects.json"),
    ),
];

fn matern_state_space() -> LearnConfig {
    LearnConfig {
        kernel: KernelChoice::Matern52,
        ..LearnConfig::homoscedastic()
    }
}

fn configs() -> [(&'static str, LearnConfig); 2] {
    [
        ("hetero_se", LearnConfig::default()),
        ("matern52_statespace", matern_state_space()),
    ]
}

/// The synthetic set of `robot`, and a moved scene with the start configuration to reproduce in.
fn grasp_and_empty(robot: &Robot, params: &SynthParams) -> (Vec<Demonstration>, Scene, Vec<f64>) {
    let demos = generate(robot, params, DEMOS, DEMO_SEED).expect("synthetic demonstrations");
    let g = generate_detailed(robot, params, 1, SCENE_SEED)
        .expect("held-out scene")
        .remove(0);
    let scene = g.plan.scene(params.task);
    (demos, scene, g.plan.points[0].q.clone())
}

fn bench_learn(c: &mut Criterion) {
    let katana = Robot::katana();
    let (demos, _, _) = grasp_and_empty(&katana, &SynthParams::katana(Task::GraspAndEmpty));
    let mut g = c.benchmark_group("lfd/learn");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    for (name, config) in configs() {
        g.bench_function(BenchmarkId::new("katana_4x100", name), |b| {
            b.iter(|| black_box(Skill::learn(&demos, Some(&katana), &config).expect("learn")))
        });
    }
    g.finish();
}

fn bench_reproduce(c: &mut Criterion) {
    let mut g = c.benchmark_group("lfd/reproduce");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(3));
    for (name, robot, params) in [
        (
            "katana",
            Robot::katana(),
            SynthParams::katana(Task::GraspAndEmpty),
        ),
        (
            "panda",
            Robot::panda(),
            SynthParams::panda(Task::GraspAndEmpty),
        ),
    ] {
        let (demos, scene, start) = grasp_and_empty(&robot, &params);
        let (skill, _) =
            Skill::learn(&demos, Some(&robot), &LearnConfig::default()).expect("learn");
        g.bench_function(BenchmarkId::new("both", name), |b| {
            b.iter(|| {
                black_box(
                    skill
                        .reproduce(Some(&robot.chain), &scene, &start, Space::Both)
                        .expect("reproduce"),
                )
            })
        });
    }
    g.finish();
}

fn lasa_demos() -> Vec<Demonstration> {
    LASA.iter()
        .map(|(name, csv, sidecar)| {
            Demonstration::parse(*name, csv.as_bytes(), Some(sidecar.as_bytes()))
                .expect("LASA test data")
        })
        .collect()
}

fn lasa_scene(demos: &[Demonstration]) -> Scene {
    let start = &demos[0].object("start").expect("start frame").position;
    Scene {
        objects: vec![
            SceneObject::at("start", &[start[0] + 3.0, start[1] - 4.0]),
            SceneObject::at("goal", &[0.0, 0.0]),
        ],
        ..Scene::default()
    }
}

fn bench_lasa(c: &mut Criterion) {
    let demos = lasa_demos();
    let scene = lasa_scene(&demos);
    let config = LearnConfig {
        steps: LASA_STEPS,
        ..matern_state_space()
    };
    let mut g = c.benchmark_group("lfd/lasa");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("angle_2x1000_learn_reproduce", |b| {
        b.iter(|| {
            let (skill, _) = Skill::learn(&demos, None, &config).expect("learn");
            black_box(
                skill
                    .reproduce(None::<&SerialChain>, &scene, &[], Space::Both)
                    .expect("reproduce"),
            )
        })
    });
    let (skill, _) = Skill::learn(&demos, None, &config).expect("learn");
    g.bench_function("angle_2x1000_reproduce", |b| {
        b.iter(|| {
            black_box(
                skill
                    .reproduce(None::<&SerialChain>, &scene, &[], Space::Both)
                    .expect("reproduce"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench_learn, bench_reproduce, bench_lasa);
criterion_main!(benches);
