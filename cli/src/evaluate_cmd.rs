//! `splice evaluate`: how often a skill works in scenes it has not seen, and why it fails when it
//! fails, mode by mode (`splice_hybrid::evaluate`, issue 12).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::Value;
use splice_hybrid::evaluate::{
    self, EvalConfig, Evaluation, GpMode, HybridMode, Mode, ModeSummary, PlanOnlyMode, SceneRecord,
};
use splice_kinematics::Robot;
use splice_lfd::synth::{SynthParams, Task};

use crate::io::write_atomic;
use crate::lfd_cmd::{SynthRobot, TaskChoice};
use crate::report::SegmentKind;
use crate::report::evaluation::EvaluationPlot;
use crate::report::replay::{self, ModeTrajectory, ReplayInput};

/// Arguments of `splice evaluate`.
#[derive(Debug, Args)]
pub(crate) struct EvaluateArgs {
    /// The task demonstrated and evaluated.
    #[arg(long, value_enum, default_value_t = TaskChoice::GraspAndEmpty)]
    task: TaskChoice,
    /// The robot.
    #[arg(long, value_enum, default_value_t = SynthRobot::Katana)]
    robot: SynthRobot,
    /// Number of random scenes (every 10th is impossible by construction).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    scenes: u64,
    /// Unknown obstacles put on the GP path in each scene.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=3))]
    obstacles: u64,
    /// Seed of the demonstrations, scenes and planners (same seed, same result).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Threads running scenes in parallel (the result does not depend on it).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=256))]
    threads: u64,
    /// Print one JSON object instead of the table (no progress bar).
    #[arg(long)]
    json: bool,
    /// Write `evaluation.svg`, `scenes.csv`, `evaluation.json`, `skill.json` and the scene of
    /// every scene a mode failed in (`failures/scene-NNN.json`) into this folder.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

/// The modes compared, in report order.
fn modes() -> Vec<Box<dyn Mode>> {
    vec![
        Box::new(GpMode),
        Box::new(HybridMode::default()),
        Box::new(PlanOnlyMode::default()),
    ]
}

/// Runs `splice evaluate`.
pub(crate) fn run(args: &EvaluateArgs) -> Result<()> {
    if let Some(dir) = &args.report {
        crate::io::check_folder("--report", dir)?;
    }
    let task = match args.task {
        TaskChoice::GraspAndEmpty => Task::GraspAndEmpty,
        TaskChoice::PickAndPlace => Task::PickAndPlace,
    };
    let (robot, params) = match args.robot {
        SynthRobot::Katana => (Robot::katana(), SynthParams::katana(task)),
        SynthRobot::Panda => (Robot::panda(), SynthParams::panda(task)),
    };
    let config = EvalConfig {
        scenes: usize::try_from(args.scenes)?,
        obstacles: usize::try_from(args.obstacles)?,
        seed: args.seed,
        threads: usize::try_from(args.threads)?,
        ..EvalConfig::default()
    };
    let owned = modes();
    let modes: Vec<&dyn Mode> = owned.iter().map(|m| m.as_ref()).collect();
    let bar = if args.json || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::new(args.scenes);
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} scenes {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_message("learning the skill…");
        bar
    };
    let successes: Vec<AtomicUsize> = modes.iter().map(|_| AtomicUsize::new(0)).collect();
    let feasible = AtomicUsize::new(0);
    let progress = |record: &SceneRecord| {
        if record.label.is_feasible() {
            feasible.fetch_add(1, Ordering::Relaxed);
            for (m, count) in modes.iter().zip(&successes) {
                if record.modes.get(m.key()).is_some_and(|o| o.success) {
                    count.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
        let n = feasible.load(Ordering::Relaxed).max(1) as f64;
        let rates: Vec<String> = modes
            .iter()
            .zip(&successes)
            .map(|(m, c)| {
                format!(
                    "{} {:.0} %",
                    m.key(),
                    100.0 * c.load(Ordering::Relaxed) as f64 / n
                )
            })
            .collect();
        bar.set_message(format!("success: {}", rates.join(", ")));
        bar.inc(1);
    };
    let eval = evaluate::evaluate(&robot, &params, &config, &modes, &progress)
        .context("evaluating the skill")?;
    bar.finish_and_clear();
    let summary = serde_json::to_value(&eval).context("serialising the evaluation")?;
    if let Some(dir) = &args.report {
        write_report(dir, &robot, &eval, &summary)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print_table(&eval);
        if let Some(dir) = &args.report {
            println!("report written to {}", dir.display());
        }
    }
    Ok(())
}

fn percent(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

fn print_table(eval: &Evaluation) {
    println!(
        "{} on the {}: {} scenes ({} feasible, {} impossible by construction), {} unknown obstacle(s) each, seed {}",
        eval.task,
        eval.robot,
        eval.scenes,
        eval.feasible,
        eval.scenes - eval.feasible,
        eval.obstacles,
        eval.seed
    );
    println!(
        "learned in {:.2} s; whole run {:.2} s",
        eval.learn_time_s, eval.total_time_s
    );
    println!(
        "{:<10} {:>8} {:>10} {:>11} {:>9} {:>11} {:>11} {:>10}  failures (feasible scenes)",
        "mode", "success", "collision", "infeasible", "false", "time med.", "time p95", "clearance"
    );
    println!(
        "{:<10} {:>8} {:>10} {:>11} {:>9} {:>11} {:>11} {:>10}",
        "", "", "", "reported", "success", "(s)", "(s)", "min (m)"
    );
    for (key, m) in &eval.modes {
        println!(
            "{:<10} {:>8} {:>10} {:>11} {:>9} {:>11.4} {:>11.4} {:>10.4}  {}",
            key,
            percent(m.success_rate),
            percent(m.collision_rate),
            format!("{}/{}", m.infeasible_reported, m.impossible),
            m.false_success,
            m.planning_time_s.median,
            m.planning_time_s.p95,
            m.min_clearance_m.min,
            causes(m)
        );
    }
}

fn causes(m: &ModeSummary) -> String {
    let mut parts: Vec<String> = m.causes.iter().map(|(k, n)| format!("{k} {n}")).collect();
    parts.extend(m.segments.iter().map(|(k, n)| format!("({k}: {n})")));
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

/// The scene file of scene `index` under `dir/failures`.
fn failure_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("failures").join(format!("scene-{index:03}.json"))
}

/// The replay of scene `index` under `dir/failures`.
fn failure_replay_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("failures").join(format!("scene-{index:03}.html"))
}

/// The replay of a failed scene: every mode that produced a trajectory, checked against the
/// scene's obstacles (the carried cup is not drawn: the check attaches it, the replay does not).
/// A hybrid row is `kept` where it is the GP row bit for bit (the splicer keeps kept segments
/// unchanged), else `planned`; plan-only rows are all `planned`.
fn failure_replay(robot: &Robot, record: &SceneRecord) -> Result<String> {
    let gp = record.modes.get("gp").and_then(|o| o.trajectory.as_ref());
    let modes = record
        .modes
        .iter()
        .filter_map(|(key, o)| {
            let t = o.trajectory.as_ref()?;
            let kinds = (0..t.q.len())
                .map(|i| match (key.as_str(), gp.and_then(|g| g.q.get(i))) {
                    ("gp", _) => SegmentKind::Gp,
                    ("hybrid", Some(g)) if *g == t.q[i] => SegmentKind::Kept,
                    _ => SegmentKind::Planned,
                })
                .collect();
            Some(ModeTrajectory {
                label: key.clone(),
                times: t.times.clone(),
                q: t.q.clone(),
                kinds,
                carried: None,
            })
        })
        .collect::<Vec<_>>();
    let input = ReplayInput {
        robot,
        scene: &record.scene,
        title: format!(
            "splice evaluate: scene {} ({})",
            record.index,
            record.label.name()
        ),
        modes,
        extra_obstacles: Vec::new(),
    };
    replay::render(&input).with_context(|| format!("the replay of scene {}", record.index))
}

fn write_report(dir: &Path, robot: &Robot, eval: &Evaluation, summary: &Value) -> Result<()> {
    let failures = dir.join("failures");
    std::fs::create_dir_all(&failures)
        .with_context(|| format!("creating the report folder {}", failures.display()))?;
    let text = |path: PathBuf, body: String| {
        write_atomic(&path, |tmp| Ok(std::fs::write(tmp, body.as_bytes())?))
    };
    text(dir.join("skill.json"), eval.skill.to_json_string())?;
    text(
        dir.join("evaluation.json"),
        serde_json::to_string_pretty(summary)?,
    )?;
    for r in &eval.records {
        if r.modes.values().any(|o| !o.success) {
            text(failure_path(dir, r.index), r.scene.to_json_string())?;
            if r.modes.values().any(|o| o.trajectory.is_some()) {
                text(failure_replay_path(dir, r.index), failure_replay(robot, r)?)?;
            }
        }
    }
    write_atomic(&dir.join("scenes.csv"), |tmp| {
        let mut w = csv::Writer::from_path(tmp)?;
        w.write_record([
            "scene",
            "seed",
            "label",
            "obstacles",
            "largest_obstacle_m",
            "mode",
            "reported",
            "success",
            "collided",
            "false_success",
            "cause",
            "segment",
            "grasp_error_m",
            "end_error_m",
            "max_tilt_rad",
            "min_clearance_m",
            "time_s",
            "scene_file",
            "replay_file",
            "detail",
        ])?;
        let opt = |x: Option<f64>| x.map_or_else(String::new, |v| v.to_string());
        for r in &eval.records {
            for (key, o) in &r.modes {
                let (file, replay_file) = if o.success {
                    (String::new(), String::new())
                } else {
                    let replay = if r.modes.values().any(|m| m.trajectory.is_some()) {
                        format!("failures/scene-{:03}.html", r.index)
                    } else {
                        String::new()
                    };
                    (format!("failures/scene-{:03}.json", r.index), replay)
                };
                let reported = serde_json::to_value(o.reported)?;
                w.write_record([
                    r.index.to_string(),
                    r.seed.to_string(),
                    r.label.name().to_owned(),
                    r.obstacles.to_string(),
                    r.largest_obstacle.to_string(),
                    key.clone(),
                    reported.as_str().unwrap_or_default().to_owned(),
                    o.success.to_string(),
                    o.collided.to_string(),
                    o.false_success.to_string(),
                    o.cause.map_or_else(String::new, |c| c.name().to_owned()),
                    o.segment.map_or_else(String::new, |s| s.to_string()),
                    opt(o.grasp_error),
                    opt(o.end_error),
                    opt(o.max_tilt),
                    opt(o.min_clearance),
                    o.time_s.to_string(),
                    file,
                    replay_file,
                    o.detail.clone(),
                ])?;
            }
        }
        w.flush()?;
        Ok(())
    })?;
    let svg = EvaluationPlot::from_evaluation(eval).render()?;
    text(dir.join("evaluation.svg"), svg)?;
    Ok(())
}
