//! A grasp-and-empty skill (4 synthetic demonstrations) reproduced GP-only and hybrid in a new
//! scene with a box on the GP path in the middle of the transfer, on the Katana and the Panda;
//! then a scene where a box touches the cup at the grasp (infeasible).
//!
//! ```sh
//! cargo run --release -p splice-hybrid --example splice_demo_scene [pick-and-place]
//! ```

use splice_hybrid::classify::SegmentKind;
use splice_hybrid::scenario::{first_gp_collision, obstacle_on_path, obstacle_touching};
use splice_hybrid::splice::Outcome;
use splice_hybrid::{SpliceParams, Splicer};
use splice_kinematics::Robot;
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{SynthParams, Task, generate_detailed};
use splice_rrt::{RrtConnect, RrtConnectParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let task = if std::env::args().nth(1).as_deref() == Some("pick-and-place") {
        Task::PickAndPlace
    } else {
        Task::GraspAndEmpty
    };
    for (robot, params) in [
        (Robot::katana(), SynthParams::katana(task)),
        (Robot::panda(), SynthParams::panda(task)),
    ] {
        let demos = generate_detailed(&robot, &params, 4, 7)?;
        let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
        let (skill, _) = Skill::learn(&set, Some(&robot), &LearnConfig::default())?;
        let g = &generate_detailed(&robot, &params, 1, 1001)?[0];
        let scene = g.plan.scene(params.task);
        let started = std::time::Instant::now();
        let policy =
            skill.reproduce(Some(&robot.chain), &scene, &g.plan.points[0].q, Space::Both)?;
        let gp_time = started.elapsed();
        let mut splicer = Splicer::new(
            RrtConnect::new(RrtConnectParams::default()),
            SpliceParams::default(),
        )?;
        let plain = splicer.splice(&robot, &scene, &policy)?;
        let cuts: Vec<_> = plain
            .segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Cut)
            .collect();
        println!(
            "{}: segments {:?}",
            robot.name,
            plain
                .segments
                .iter()
                .map(|s| (s.steps.clone(), s.kind))
                .collect::<Vec<_>>()
        );
        let transfer = cuts
            .iter()
            .find(|s| s.steps.start > 0)
            .ok_or("no transfer cut")?;
        let mid = (transfer.steps.start + transfer.steps.end) / 2;
        let boxed = obstacle_on_path(&policy, &scene, mid, 0.03)?;
        println!(
            "  GP-only first collision with the box: {:?}",
            first_gp_collision(&robot, &boxed, &policy)?
        );
        let r = splicer.splice(&robot, &boxed, &policy)?;
        println!("  gp {:?}, timings {:?}", gp_time, r.timings);
        for s in &r.segments {
            match &s.outcome {
                Outcome::Planned(p) => println!("  {} {:?} planned {:?}", s.index, s.steps, p),
                Outcome::Infeasible(w) => println!("  {} {:?} infeasible: {w}", s.index, s.steps),
                Outcome::Kept => println!("  {} {:?} kept", s.index, s.steps),
            }
        }
        let touching = obstacle_touching(&scene, task.object_names()[0], 0.01)?;
        let r = splicer.splice(&robot, &touching, &policy)?;
        match r.infeasible() {
            Some((s, why)) => println!("  touching: segment {} {:?}: {why}", s.index, s.steps),
            None => println!("  touching: feasible?!"),
        }
    }
    Ok(())
}
