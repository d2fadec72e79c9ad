//! Figures: reproduction in each demonstration's own scene against that demonstration's mean
//! path (the synthetic demonstrator's path for its objects without the human-like variation),
//! on the Katana and the Panda, for the start coupling's contexts and without it.
//!
//! ```sh
//! cargo run --release -p splice-lfd --example own_scene
//! ```
//! Prints per robot, variation (objects only: objects and sensor noise; full) and coupling the
//! worst step's distance (m) per demonstration, and the distance of the demonstrations' mean
//! carry via-point from the mean path's (what no method can know from 4 demonstrations).

use splice_kinematics::{Kinematics, Robot};
use splice_lfd::coupling::{Context, CouplingConfig, Shrinkage};
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{Generated, SynthParams, Task, Variation, ViaPoint, generate_detailed};

const DEMOS: usize = 4;
const SEED: u64 = 7;

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (robot, full) in [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ] {
        let mut objects_only = full.clone();
        objects_only.variation = Variation {
            object_range: full.variation.object_range,
            sensor_noise: full.variation.sensor_noise,
            ..Variation::none()
        };
        for (vname, params) in [("objects only", objects_only), ("full", full.clone())] {
            let demos = generate_detailed(&robot, &params, DEMOS, SEED)?;
            let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
            let means: Vec<Generated> = demos
                .iter()
                .map(|g| {
                    let mut p = params.clone();
                    p.nominal = g.plan.objects;
                    p.variation = Variation::none();
                    generate_detailed(&robot, &p, 1, 0).map(|mut v| v.remove(0))
                })
                .collect::<Result<_, _>>()?;
            let carry = |g: &Generated| g.plan.point(ViaPoint::Carry).map(|p| p.target);
            let mut avg = [0.0; 3];
            for (g, m) in demos.iter().zip(&means) {
                if let (Some(a), Some(b)) = (carry(g), carry(m)) {
                    for i in 0..3 {
                        avg[i] += (a[i] - b[i]) / DEMOS as f64;
                    }
                }
            }
            println!(
                "\n{} {vname}: mean carry jitter {:.4} m",
                robot.name,
                dist(&avg, &[0.0; 3])
            );
            let variants: Vec<(String, CouplingConfig)> =
                std::iter::once(("uncoupled".to_owned(), CouplingConfig::off()))
                    .chain(
                        [Context::Own, Context::OwnAndJoint, Context::All]
                            .into_iter()
                            .flat_map(|context| {
                                [
                                    Shrinkage::Auto,
                                    Shrinkage::Evidence,
                                    Shrinkage::Fixed(0.1),
                                    Shrinkage::Fixed(0.25),
                                ]
                                .into_iter()
                                .map(move |shrinkage| {
                                    (
                                        format!("{} {shrinkage:?}", context.name()),
                                        CouplingConfig {
                                            enabled: true,
                                            shrinkage,
                                            context,
                                            ..CouplingConfig::default()
                                        },
                                    )
                                })
                            }),
                    )
                    .collect();
            for (cname, coupling) in variants {
                let config = LearnConfig {
                    coupling,
                    ..LearnConfig::default()
                };
                let (skill, _) = Skill::learn(&set, Some(&robot), &config)?;
                let mut worst = Vec::new();
                for (g, m) in demos.iter().zip(&means) {
                    let r = m.demonstration.resample(skill.steps())?;
                    let policy = skill.reproducer().with_iterations(3).reproduce(
                        &robot.chain,
                        &g.plan.scene(params.task),
                        &params.embodiment.start,
                        Space::Both,
                    )?;
                    let mut w = (0.0, 0);
                    for (k, step) in policy.steps.iter().enumerate() {
                        let q: Vec<f64> = r.channels.iter().map(|c| c[k]).collect();
                        let want = robot.chain.forward(&q)?.translation.vector;
                        let e = dist(&step.position, want.as_slice());
                        if e > w.0 {
                            w = (e, k);
                        }
                    }
                    worst.push(w);
                }
                let shrink = skill.model().coupling().map(|c| c.shrinkage.clone());
                println!("  {cname:24} worst (m, step) {worst:.4?}  λ {shrink:.3?}");
            }
        }
    }
    Ok(())
}
