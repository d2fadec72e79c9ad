//! Benchmarks of splice-lfd (issue 10, acceptance "Criterion benches"): learning a skill from
//! 4 synthetic grasp-and-empty demonstrations × 100 steps on the Katana (2 objects, 11 channels:
//! the joints plus the end effector relative to cup and trash); reproducing the learned skill in
//! a moved scene (`Space::Both`) on the Katana and the Panda; and robot-free LASA skills.
//!
//! `lfd/learn/katana_4x100/…`, one configuration each, so that ratios are read in one run:
//! - `hetero_se_restarts`: the default before issue 10's measurement (heteroscedastic, squared
//!   exponential, dense, 3 restarts of the homoscedastic start): the baseline;
//! - `hetero_se`: the same without restarts;
//! - `hetero_matern52_restarts`: heteroscedastic Matérn-5/2 in state-space form, 3 restarts;
//! - `default`: [`LearnConfig::default`], the same without restarts;
//! - `default_dtw`: the default with DTW alignment (what `--align dtw` costs);
//! - `matern52_statespace`: the homoscedastic Matérn-5/2 GP.
//!
//! LASA data: `lfd/lasa/angle_2x1000_…` learns the two subsampled *Angle* demonstrations of
//! `lfd/tests/data/` (201 samples each, compiled in), resampled to T = 1000 steps (homoscedastic
//! Matérn-5/2). `lfd/lasa/angle_6x100_learn_reproduce/…` is the ProMP peer's protocol (6
//! demonstrations of the full *Angle* shape at T = 100, reproduced from the 7th's start); it
//! runs only when `LASA_DIR` names the shared fixtures (`../shared/fixtures/lasa`), since the
//! repository ships no full LASA shape.
//!
//! All data are generated or parsed once, outside the timed loops. Sample sizes and measurement
//! times are small so that the whole file runs in a few minutes.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use splice_kinematics::{Robot, Scene, SerialChain};
use splice_lfd::demo::{Alignment, Demonstration, DtwParams, SceneObject};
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

/// The default before issue 10's measurement: heteroscedastic squared exponential (dense) with
/// the heteroscedastic GP's 3 restarts of its homoscedastic start: the baseline of the ratios.
fn hetero_se_restarts() -> LearnConfig {
    LearnConfig {
        kernel: KernelChoice::SquaredExponential,
        restarts: None,
        ..LearnConfig::default()
    }
}

fn configs() -> Vec<(&'static str, LearnConfig)> {
    vec![
        ("hetero_se_restarts", hetero_se_restarts()),
        (
            "hetero_se",
            LearnConfig {
                restarts: Some(0),
                ..hetero_se_restarts()
            },
        ),
        (
            "hetero_matern52_restarts",
            LearnConfig {
                restarts: None,
                ..LearnConfig::default()
            },
        ),
        ("default", LearnConfig::default()),
        (
            "default_dtw",
            LearnConfig {
                alignment: Alignment::Dtw(DtwParams::default()),
                ..LearnConfig::default()
            },
        ),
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

/// One LASA demonstration as read: its id, t, x, y.
type LasaRows = (String, Vec<f64>, Vec<f64>, Vec<f64>);

/// The 7 demonstrations of a LASA fixture CSV (`demo,t,x,y`, mm) with `start` and `goal` frames.
fn lasa_fixture(path: &std::path::Path) -> Vec<Demonstration> {
    let mut rows: Vec<LasaRows> = Vec::new();
    let mut rdr = csv::Reader::from_path(path).expect("LASA fixture");
    for rec in rdr.records() {
        let rec = rec.expect("LASA row");
        let num = |i: usize| rec[i].parse::<f64>().expect("LASA number");
        if rows.last().is_none_or(|r| r.0 != rec[0]) {
            rows.push((rec[0].to_owned(), Vec::new(), Vec::new(), Vec::new()));
        }
        let r = rows.last_mut().expect("a row");
        r.1.push(num(1));
        r.2.push(num(2));
        r.3.push(num(3));
    }
    rows.into_iter()
        .map(|(d, t, x, y)| {
            let start = [x[0], y[0]];
            Demonstration::new(
                format!("demo{d}"),
                t,
                vec!["x".into(), "y".into()],
                vec![x, y],
                vec![
                    SceneObject::at("start", &start),
                    SceneObject::at("goal", &[0.0, 0.0]),
                ],
            )
            .expect("LASA demonstration")
        })
        .collect()
}

/// The ProMP peer's protocol (`../shared/peers/lfd/`): learn from 6 demonstrations of a shape
/// at T = 100 and reproduce from the 7th's start, timed together as the peer times its fit +
/// condition. Only with `LASA_DIR` set to the shared fixtures (benches ship no full LASA shape).
fn bench_lasa_peer(c: &mut Criterion) {
    let Some(dir) = std::env::var_os("LASA_DIR") else {
        return;
    };
    let demos = lasa_fixture(&std::path::Path::new(&dir).join("Angle.csv"));
    let (train, held) = demos.split_at(6);
    let start = &held[0].object("start").expect("start frame").position;
    let scene = Scene {
        objects: vec![
            SceneObject::at("start", start),
            SceneObject::at("goal", &[0.0, 0.0]),
        ],
        ..Scene::default()
    };
    let mut g = c.benchmark_group("lfd/lasa");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(3));
    for (name, config) in [
        ("hetero_se_restarts", hetero_se_restarts()),
        ("default", LearnConfig::default()),
    ] {
        g.bench_function(BenchmarkId::new("angle_6x100_learn_reproduce", name), |b| {
            b.iter(|| {
                let (skill, _) = Skill::learn(train, None, &config).expect("learn");
                black_box(
                    skill
                        .reproduce(None::<&SerialChain>, &scene, &[], Space::Both)
                        .expect("reproduce"),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_learn,
    bench_reproduce,
    bench_lasa,
    bench_lasa_peer
);
criterion_main!(benches);
