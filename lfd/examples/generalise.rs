//! Figures: a grasp-and-empty skill learned from 4 synthetic demonstrations (T = 100,
//! heteroscedastic GPs) on the Katana and on the Panda, reproduced in 50 new scenes whose cup
//! and trash are drawn inside the demonstrated range.
//!
//! ```sh
//! cargo run --release -p splice-lfd --example generalise
//! ```
//! Prints per robot the learn time, the frames' variance ratios (grasp / transfer for the cup,
//! pour / transfer for the trash), and the distribution of the grasp error (to the held-out
//! demonstration's cup-relative grasp point) and the end error (to its trash-relative final
//! pose) over the 50 scenes.

use splice_kinematics::{Kinematics, Robot};
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{Generated, SynthParams, Task, ViaPoint, generate_detailed};

const DEMOS: usize = 4;
const SCENES: u64 = 50;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (robot, params) in [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ] {
        run(&robot, &params)?;
    }
    Ok(())
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn window(g: &Generated, v: ViaPoint) -> Option<(f64, f64)> {
    let p = g.plan.point(v)?;
    let d = g.plan.duration();
    Some((p.arrive / d, p.leave / d))
}

fn nearest(s: &[f64], x: f64) -> usize {
    (0..s.len())
        .min_by(|&a, &b| (s[a] - x).abs().total_cmp(&(s[b] - x).abs()))
        .unwrap_or(0)
}

fn summary(name: &str, mut v: Vec<f64>) {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    println!(
        "  {name}: median {:.2} mm, 90% {:.2} mm, max {:.2} mm",
        1e3 * v[n / 2],
        1e3 * v[(9 * n) / 10],
        1e3 * v[n - 1]
    );
}

fn run(robot: &Robot, params: &SynthParams) -> Result<(), Box<dyn std::error::Error>> {
    let demos = generate_detailed(robot, params, DEMOS, 7)?;
    let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
    let started = std::time::Instant::now();
    let (skill, report) = Skill::learn(&set, Some(robot), &LearnConfig::default())?;
    println!(
        "{}: learned {} channels in {:.2?} (fits {:.2?})",
        robot.name,
        report.channels.len(),
        started.elapsed(),
        report.fit_time
    );
    let s = skill.s();
    let ratio = |frame: &str, v: ViaPoint| -> Option<f64> {
        let var = &report.variance.iter().find(|f| f.frame == frame)?.total_var;
        let (a, b) = window(&demos[0], v)?;
        let carry = nearest(s, window(&demos[0], ViaPoint::Carry)?.0);
        Some(var[nearest(s, 0.5 * (a + b))] / var[carry])
    };
    println!(
        "  variance ratio: cup grasp/transfer {:.2e}, trash pour/transfer {:.2e}",
        ratio("cup", ViaPoint::Grasp).unwrap_or(f64::NAN),
        ratio("trash", ViaPoint::Pour).unwrap_or(f64::NAN)
    );
    for f in &report.variance {
        println!("  {} tight at steps {:?}", f.frame, f.tight);
    }
    let (mut grasp, mut end) = (Vec::new(), Vec::new());
    for seed in 1000..1000 + SCENES {
        let g = &generate_detailed(robot, params, 1, seed)?[0];
        let scene = g.plan.scene(params.task);
        let policy = skill.reproducer().with_iterations(3).reproduce(
            &robot.chain,
            &scene,
            &g.plan.points[0].q,
            Space::Both,
        )?;
        let (a, b) = window(g, ViaPoint::Grasp).ok_or("no grasp")?;
        let k = nearest(s, 0.5 * (a + b));
        let target = g.plan.point(ViaPoint::Grasp).ok_or("no grasp")?.target;
        grasp.push(dist(&policy.steps[k].position, &target));
        let last = g.plan.points.last().ok_or("empty plan")?;
        let want = robot.chain.forward(&last.q)?.translation.vector;
        let got = &policy.steps.last().ok_or("empty policy")?.position;
        end.push(dist(got, want.as_slice()));
    }
    summary("grasp error", grasp);
    summary("end error", end);
    Ok(())
}
