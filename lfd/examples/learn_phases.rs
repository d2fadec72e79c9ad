//! Where the time of `Skill::learn` goes (issue 10, profiling the `lfd/learn` bench): 4 synthetic
//! grasp-and-empty demonstrations × 100 steps on the Katana, per configuration the median over
//! a few runs of the whole learn, of the fits + predictions (`LearnReport::fit_time`) and of the
//! rest (resampling, FK to build the object frames, regrouping), plus FK alone over all samples
//! and one reproduction.
//!
//! ```sh
//! cargo run --profile bench -p splice-lfd --example learn_phases [-- /path/to/lasa/Angle.csv]
//! ```
//! With a LASA fixture CSV (`demo,t,x,y`) it also times a robot-free learn + reproduce on its
//! first 6 demonstrations at T = 100 (the ProMP peer's protocol, `../shared/peers/lfd/`).

use std::time::{Duration, Instant};

use splice_kinematics::{Kinematics, Robot, Scene, SerialChain};
use splice_lfd::demo::{Demonstration, SceneObject};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{KernelChoice, LearnConfig, Skill};
use splice_lfd::synth::{SynthParams, Task, generate, generate_detailed};

const RUNS: usize = 7;

/// One LASA demonstration as read: its index, t, x, y.
type LasaRows = (usize, Vec<f64>, Vec<f64>, Vec<f64>);

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn ms(d: Duration) -> f64 {
    1e3 * d.as_secs_f64()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let katana = Robot::katana();
    let params = SynthParams::katana(Task::GraspAndEmpty);
    let demos = generate(&katana, &params, 4, 7)?;
    let se = LearnConfig {
        kernel: KernelChoice::SquaredExponential,
        ..LearnConfig::default()
    };
    let configs = [
        ("default (hetero Matern-5/2)", LearnConfig::default()),
        (
            "hetero Matern-5/2, restarts 3",
            LearnConfig {
                restarts: None,
                ..LearnConfig::default()
            },
        ),
        (
            "hetero SE, restarts 3 (old default)",
            LearnConfig {
                restarts: None,
                ..se.clone()
            },
        ),
        ("hetero SE, restarts 0", se),
        (
            "homo SE",
            LearnConfig {
                kernel: KernelChoice::SquaredExponential,
                ..LearnConfig::homoscedastic()
            },
        ),
        (
            "homo Matern-5/2 (state-space)",
            LearnConfig::homoscedastic(),
        ),
    ];
    println!("Katana, 4 x 100, {RUNS} runs each (medians):");
    for (name, config) in &configs {
        let (mut total, mut fits, mut rest) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..RUNS {
            let t0 = Instant::now();
            let (_, report) = Skill::learn(&demos, Some(&katana), config)?;
            let all = t0.elapsed();
            total.push(all);
            fits.push(report.fit_time);
            rest.push(all.saturating_sub(report.fit_time));
        }
        println!(
            "  {name:32} learn {:8.2} ms  fits+predictions {:8.2} ms  rest {:6.3} ms",
            ms(median(total)),
            ms(median(fits)),
            ms(median(rest))
        );
    }

    // FK alone over every sample of every demonstration (what building the object frames needs).
    let qs: Vec<Vec<f64>> = demos
        .iter()
        .flat_map(|d| {
            (0..d.len())
                .map(|i| d.channels().iter().map(|c| c[i]).collect::<Vec<f64>>())
                .collect::<Vec<_>>()
        })
        .collect();
    let t0 = Instant::now();
    for q in &qs {
        std::hint::black_box(katana.chain.forward(q)?);
    }
    println!(
        "  FK over all {} samples: {:.3} ms",
        qs.len(),
        ms(t0.elapsed())
    );

    let (skill, _) = Skill::learn(&demos, Some(&katana), &LearnConfig::default())?;
    let g = generate_detailed(&katana, &params, 1, 1000)?.remove(0);
    let scene = g.plan.scene(params.task);
    let mut rep = Vec::new();
    for _ in 0..RUNS {
        let t0 = Instant::now();
        skill.reproduce(
            Some(&katana.chain),
            &scene,
            &g.plan.points[0].q,
            Space::Both,
        )?;
        rep.push(t0.elapsed());
    }
    println!("  reproduce (Both): {:.3} ms", ms(median(rep)));

    if let Some(path) = std::env::args().nth(1) {
        lasa(&path)?;
    }
    Ok(())
}

/// The first 6 demonstrations of a LASA fixture (`demo,t,x,y`, mm), with `start` and `goal` frames.
fn lasa(path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let mut rows: Vec<LasaRows> = Vec::new();
    let mut rdr = csv::Reader::from_path(path)?;
    for rec in rdr.records() {
        let rec = rec?;
        let d: usize = rec[0].parse()?;
        if rows.last().is_none_or(|r| r.0 != d) {
            rows.push((d, Vec::new(), Vec::new(), Vec::new()));
        }
        let r = rows.last_mut().ok_or("no row")?;
        r.1.push(rec[1].parse()?);
        r.2.push(rec[2].parse()?);
        r.3.push(rec[3].parse()?);
    }
    let demos = rows
        .into_iter()
        .take(6)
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
        })
        .collect::<Result<Vec<_>, _>>()?;
    let start = demos[0].object("start").ok_or("no start")?.position.clone();
    let scene = Scene {
        objects: vec![
            SceneObject::at("start", &[start[0] + 3.0, start[1] - 4.0]),
            SceneObject::at("goal", &[0.0, 0.0]),
        ],
        ..Scene::default()
    };
    println!("LASA {path}, 6 x T = 100, robot-free, learn + reproduce (Both), {RUNS} runs:");
    for (name, config) in [
        (
            "homo Matern-5/2 (state-space)",
            LearnConfig::homoscedastic(),
        ),
        ("default (hetero Matern-5/2)", LearnConfig::default()),
        (
            "hetero SE, restarts 3 (old default)",
            LearnConfig {
                kernel: KernelChoice::SquaredExponential,
                restarts: None,
                ..LearnConfig::default()
            },
        ),
    ] {
        let mut v = Vec::new();
        for _ in 0..RUNS {
            let t0 = Instant::now();
            let (skill, _) = Skill::learn(&demos, None, &config)?;
            skill.reproduce(None::<&SerialChain>, &scene, &[], Space::Both)?;
            v.push(t0.elapsed());
        }
        println!("  {name:32} {:8.2} ms", ms(median(v)));
    }
    Ok(())
}
