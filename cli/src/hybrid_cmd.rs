//! `splice reproduce --mode hybrid`: the GP policy spliced with planned segments
//! (`splice_hybrid::Splicer`), written as the trajectory CSV with `source` = `kept` | `planned`.

use std::path::Path;

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use serde_json::{Value, json};
use splice_hybrid::splice::{HeldTilt, Outcome, Planned, TiltDecision};
use splice_hybrid::{Replan, Reproduction, SpliceParams, Splicer, TiltParams};
use splice_kinematics::{Robot, Scene};
use splice_lfd::reproduce::Policy;
use splice_lfd::skill::Skill;
use splice_rrt::{RrtConnect, RrtConnectParams};

use crate::io::write_csv_atomic;

/// Which cuts `--mode hybrid` re-plans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ReplanChoice {
    /// Every cut segment (the paper).
    All,
    /// Only cut segments whose GP path collides.
    Colliding,
}

/// What `--mode hybrid` needs from the command line.
pub(crate) struct HybridRun<'a> {
    /// `-o`.
    pub out: &'a Path,
    /// `--json`.
    pub json: bool,
    /// `--seed`.
    pub seed: u64,
    /// `--tool-up`: the carried object's up axis in the tool frame.
    pub tool_up: Option<[f64; 3]>,
    /// `--replan`.
    pub replan: ReplanChoice,
    /// The skill file, for messages.
    pub skill_path: &'a Path,
    /// `--report DIR`: the figures and `replay.html` with both motions.
    pub report: Option<&'a Path>,
}

/// Splices `policy` and writes the trajectory; an infeasible segment is an error naming the
/// segment, the part and the obstacle, and nothing is written.
pub(crate) fn run(
    run: &HybridRun<'_>,
    skill: &Skill,
    policy: &Policy,
    robot: Option<&Robot>,
    scene: &Scene,
) -> Result<()> {
    let Some(robot) = robot else {
        bail!(
            "--mode hybrid needs a robot skill; {} is robot-free (use --mode gp)",
            run.skill_path.display()
        );
    };
    let params = SpliceParams {
        seed: run.seed,
        replan: match run.replan {
            ReplanChoice::All => Replan::All,
            ReplanChoice::Colliding => Replan::Colliding,
        },
        tilt: TiltParams {
            axis: run.tool_up,
            ..TiltParams::default()
        },
        ..SpliceParams::default()
    };
    let mut splicer = Splicer::new(RrtConnect::new(RrtConnectParams::default()), params)?;
    let r = splicer
        .splice(robot, scene, policy)
        .context("hybrid reproduction")?;
    if let Some((s, why)) = r.infeasible() {
        bail!(
            "infeasible: segment {} (steps {}..{}, {}): {why}; no trajectory written",
            s.index,
            s.steps.start,
            s.steps.end,
            match s.kind {
                splice_hybrid::classify::SegmentKind::Kept => "kept",
                splice_hybrid::classify::SegmentKind::Cut => "cut",
            }
        );
    }
    write(run.out, skill, policy, &r)?;
    let report = match run.report {
        Some(dir) => crate::report::hybrid::write(
            dir,
            skill,
            policy,
            robot,
            scene,
            &r,
            format!(
                "{} on {}: GP only and hybrid",
                run.skill_path.file_name().map_or_else(
                    || run.skill_path.display().to_string(),
                    |n| n.to_string_lossy().into_owned()
                ),
                robot.name
            ),
        )?,
        None => Vec::new(),
    };
    let report: Vec<String> = report.iter().map(|p| p.display().to_string()).collect();
    if run.json {
        let mut v = summary(run, robot, &r);
        v["report"] = json!(report);
        println!("{v}");
    } else {
        print_table(run, robot, &r);
        if !report.is_empty() {
            println!("report    {}", report.join(", "));
        }
    }
    Ok(())
}

/// The trajectory CSV of docs/ARCHITECTURE.md: `t`, the joints, `var_<joint>` (the GP policy's
/// fused variance at the step), `source`.
fn write(out: &Path, skill: &Skill, policy: &Policy, r: &Reproduction) -> Result<()> {
    let names = skill.channel_names();
    let rows = r.trajectory.as_ref().context("no trajectory")?;
    let mut header = vec!["t".to_owned()];
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|n| format!("var_{n}")));
    header.push("source".to_owned());
    if rows.len() != policy.steps.len() || rows.iter().any(|s| s.q.len() != names.len()) {
        bail!(
            "the spliced trajectory does not have the skill's {} channels",
            names.len()
        );
    }
    let lines = rows.iter().zip(&policy.steps).map(|(row, st)| {
        let mut line = vec![row.t.to_string()];
        line.extend(row.q.iter().map(f64::to_string));
        line.extend(st.var.iter().map(f64::to_string));
        line.push(row.source.as_str().to_owned());
        line
    });
    write_csv_atomic(out, &header, lines)
}

/// "within 0.050 rad", "within 0.064 rad (relaxed)" or, widened for the end only, "within
/// the tolerance, 0.064 rad (relaxed) from step 41".
fn held_text(h: &HeldTilt) -> String {
    match h.widened_from {
        Some(step) => format!(
            "within the tolerance, {:.3} rad (relaxed) from step {step}",
            h.tolerance
        ),
        None => format!(
            "within {:.3} rad{}",
            h.tolerance,
            if h.relaxed { " (relaxed)" } else { "" }
        ),
    }
}

fn tilt_text(p: &Planned) -> String {
    match &p.tilt {
        TiltDecision::Held(h) => format!("upright {}", held_text(h)),
        TiltDecision::NoReference => "free orientation (no kept segment before)".into(),
        TiltDecision::NotHeld { std_dev } => {
            format!("free orientation (demonstrations' tilt sd {std_dev:.3} rad)")
        }
        TiltDecision::EndTilted { tilt, .. } => {
            format!("free orientation (the cut ends tilted {tilt:.3} rad)")
        }
        TiltDecision::HeldUntil { held, until, .. } => format!(
            "upright {} up to step {until}, then free (the cup turns)",
            held_text(held)
        ),
    }
}

fn summary(run: &HybridRun<'_>, robot: &Robot, r: &Reproduction) -> Value {
    let segments: Vec<Value> = r
        .segments
        .iter()
        .map(|s| {
            let mut v = json!({
                "index": s.index,
                "steps": [s.steps.start, s.steps.end],
                "kind": format!("{:?}", s.kind).to_lowercase(),
            });
            match &s.outcome {
                Outcome::Kept => v["outcome"] = json!("kept"),
                Outcome::Planned(p) => {
                    v["outcome"] = json!("planned");
                    v["anchors"] = json!([p.anchors.0, p.anchors.1]);
                    v["waypoints"] = json!(p.waypoints);
                    v["length_rad"] = json!(p.length);
                    v["orientation"] = json!(tilt_text(p));
                    v["carrying"] = json!(p.carrying);
                    v["junction_speed_jump"] = json!(p.junction_speed_jump);
                }
                Outcome::Infeasible(why) => {
                    v["outcome"] = json!("infeasible");
                    v["why"] = json!(why.to_string());
                }
            }
            v
        })
        .collect();
    let t = &r.timings;
    json!({
        "trajectory": run.out.display().to_string(),
        "mode": "hybrid",
        "robot": robot.name,
        "seed": run.seed,
        "replan": format!("{:?}", run.replan).to_lowercase(),
        "carried": r.carried.as_ref().map(|c| json!({"object": c.0, "from_step": c.1})),
        "segments": segments,
        "timings_s": {
            "classify": t.classify.as_secs_f64(),
            "plan": t.plan.as_secs_f64(),
            "retime": t.retime.as_secs_f64(),
        },
    })
}

fn print_table(run: &HybridRun<'_>, robot: &Robot, r: &Reproduction) {
    println!(
        "reproduced {} on {} (hybrid, re-plan {:?}, seed {}): {}",
        run.skill_path.display(),
        robot.name,
        run.replan,
        run.seed,
        run.out.display()
    );
    if let Some((name, k)) = &r.carried {
        println!("carried   `{name}` attached from step {k}");
    }
    for s in &r.segments {
        let what = match &s.outcome {
            Outcome::Kept => "kept".to_owned(),
            Outcome::Planned(p) => format!(
                "planned, {} waypoints, {:.2} rad, {}",
                p.waypoints,
                p.length,
                tilt_text(p)
            ),
            Outcome::Infeasible(why) => format!("infeasible: {why}"),
        };
        println!(
            "segment {} steps {:>3}..{:<3} {:<4}  {what}",
            s.index,
            s.steps.start,
            s.steps.end,
            format!("{:?}", s.kind).to_lowercase()
        );
    }
    let t = &r.timings;
    println!(
        "time      classify {:.2?}, plan {:.2?}, re-time {:.2?}",
        t.classify, t.plan, t.retime
    );
}
