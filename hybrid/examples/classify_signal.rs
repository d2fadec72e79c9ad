//! Which variance should decide what is kept? The measurement behind the classifier's default
//! (`classify` module docs, method notes §1.7).
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example classify_signal
//! ```
//! Learns grasp-and-empty from 3, 4, 6 and 8 synthetic demonstrations (Katana and Panda, the
//! same seed), reproduces in one new scene and prints the kept segments each signal gives with
//! the default 2 mm threshold, plus, for contrast, a latent-only task-space signal (the frames'
//! latent variance v(t), min over frames per coordinate) next to the same with the noise term
//! r(t) (v + r). A signal is good when its kept segments sit on the grasp and the pour and do
//! not move as demonstrations are added.

use splice_hybrid::classify::{ClassifyParams, SegmentClassifier, SegmentKind, Signal, Threshold};
use splice_kinematics::Robot;
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::{Policy, Space};
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{SynthParams, Task, ViaPoint, generate_detailed};

fn kept(c: &SegmentClassifier, var: &[Vec<f64>], mean: &[Vec<f64>]) -> String {
    match c.classify_variances(var, mean) {
        Ok(cl) => cl
            .segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Kept)
            .map(|s| format!("{}..{}", s.steps.start, s.steps.end))
            .collect::<Vec<_>>()
            .join(" "),
        Err(e) => format!("error: {e}"),
    }
}

/// Per step and coordinate, the smallest over frames of `pick(frame)`.
fn frame_min(
    policy: &Policy,
    pick: impl Fn(&splice_lfd::reproduce::FrameStep) -> Vec<f64>,
) -> Vec<Vec<f64>> {
    policy
        .steps
        .iter()
        .map(|st| {
            let mut out = vec![f64::INFINITY; 3];
            for f in &st.frames {
                for (o, v) in out.iter_mut().zip(pick(f)) {
                    *o = o.min(v);
                }
            }
            out
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (robot, params) in [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ] {
        let g = &generate_detailed(&robot, &params, 1, 1001)?[0];
        let window = |v: ViaPoint| {
            g.plan.point(v).map_or(String::new(), |p| {
                let d = g.plan.duration();
                format!("{:.0}..{:.0}", 99.0 * p.arrive / d, 99.0 * p.leave / d)
            })
        };
        println!(
            "{}: grasp dwell at steps {}, emptying at {}",
            robot.name,
            window(ViaPoint::Grasp),
            window(ViaPoint::Pour)
        );
        for n in [3usize, 4, 6, 8] {
            let demos = generate_detailed(&robot, &params, n, 7)?;
            let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
            let (skill, _) = Skill::learn(&set, Some(&robot), &LearnConfig::default())?;
            let scene = g.plan.scene(params.task);
            let policy =
                skill.reproduce(Some(&robot.chain), &scene, &g.plan.points[0].q, Space::Both)?;
            println!("  {n} demonstrations, kept steps:");
            for (name, signal, threshold) in [
                (
                    "task (default)",
                    Signal::Task,
                    ClassifyParams::default().threshold,
                ),
                ("joint, 2 mrad", Signal::Joint, Threshold::StdDev(0.002)),
                ("joint, 5 % range", Signal::Joint, Threshold::Relative(0.05)),
                (
                    "joint r(t), 5 % range",
                    Signal::JointNoise,
                    Threshold::Relative(0.05),
                ),
            ] {
                let c = SegmentClassifier::new(ClassifyParams {
                    signal,
                    threshold,
                    ..ClassifyParams::default()
                })?;
                let (var, mean) =
                    splice_hybrid::classify::signal(&policy, Some(&robot.chain), signal)?;
                println!("    {name:24} {}", kept(&c, &var, &mean));
            }
            let c = SegmentClassifier::default();
            let mean: Vec<Vec<f64>> = policy.steps.iter().map(|s| s.position.clone()).collect();
            let latent = frame_min(&policy, |f| f.latent_var.clone());
            let total = frame_min(&policy, |f| {
                f.latent_var
                    .iter()
                    .zip(&f.noise_var)
                    .map(|(v, r)| v + r)
                    .collect()
            });
            println!(
                "    {:24} {}",
                "frames, latent v only",
                kept(&c, &latent, &mean)
            );
            println!("    {:24} {}", "frames, v + r", kept(&c, &total, &mean));
        }
    }
    Ok(())
}
