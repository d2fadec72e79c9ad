//! What the demo shows and writes: the comparison table (or one JSON object), the report's three
//! pictures, the trajectory CSVs and `summary.json`.

use std::path::Path;
use std::time::Duration;

use anyhow::{Context, Result};
use serde_json::{Value, json};
use splice_kinematics::Kinematics;

use super::Outcome;
use super::measure::{FINE, Figures};
use super::splice::Segment;
use crate::io::{write_atomic, write_csv_atomic};
use crate::report::SegmentKind;
use crate::report::policy::{Overlay, SegmentMark};
use crate::report::scene::EePath;

/// The hybrid trajectory's file.
pub(crate) const TRAJECTORY_CSV: &str = "trajectory.csv";
/// The GP-only trajectory's file.
pub(crate) const GP_TRAJECTORY_CSV: &str = "trajectory_gp.csv";
/// The summary's file.
pub(crate) const SUMMARY_JSON: &str = "summary.json";

fn task_name(o: &Outcome) -> &'static str {
    match o.task {
        splice_lfd::synth::Task::GraspAndEmpty => "grasp-and-empty",
        splice_lfd::synth::Task::PickAndPlace => "pick-and-place",
    }
}

fn kind_name(k: SegmentKind) -> &'static str {
    match k {
        SegmentKind::Kept => "kept",
        SegmentKind::Planned => "planned",
        SegmentKind::Infeasible => "infeasible",
        SegmentKind::Gp => "gp",
    }
}

/// `t`, the channels, `var_<channel>`, `source` (docs/ARCHITECTURE.md's trajectory CSV).
fn write_trajectory(
    path: &Path,
    o: &Outcome,
    trajectory: &[Vec<f64>],
    source: &[&str],
) -> Result<()> {
    let names = o.skill.channel_names();
    let mut header = vec!["t".to_owned()];
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|n| format!("var_{n}")));
    header.push("source".to_owned());
    let rows =
        o.gp.steps
            .iter()
            .zip(trajectory)
            .zip(source)
            .map(|((step, q), src)| {
                let mut row = vec![step.time.to_string()];
                row.extend(q.iter().map(f64::to_string));
                row.extend(step.var.iter().map(f64::to_string));
                row.push((*src).to_owned());
                row
            });
    write_csv_atomic(path, &header, rows)
}

/// Draws and writes the three pictures and the trajectory CSVs (the hybrid one only when it is
/// feasible: a trajectory that collides is never written); records the files in `o.files`.
///
/// # Errors
/// A figure that cannot be drawn, a file that cannot be written.
pub(crate) fn write_report(dir: &Path, o: &mut Outcome) -> Result<()> {
    let (policies, mut fused, mut scene_plot) =
        crate::report::gp_report(&o.skill, &o.scene, &o.gp, Some(o.robot.name.as_str()));
    let gp_q: Vec<Vec<f64>> = o.gp.steps.iter().map(|s| s.mean.clone()).collect();
    let n = gp_q.len();
    fused.low_variance = o.hybrid.low_variance.clone();
    fused.segments = o
        .hybrid
        .segments
        .iter()
        .map(|s| SegmentMark {
            steps: s.steps.clone(),
            kind: s.kind,
        })
        .collect();
    match &o.hybrid.trajectory {
        Some(traj) => {
            let kinds = &o.hybrid.rows;
            for (j, c) in fused.channels.iter_mut().enumerate() {
                c.mean = traj.iter().map(|q| q[j]).collect();
                // A planned motion is no GP prediction: no band there.
                for (v, k) in c.var.iter_mut().zip(kinds) {
                    if *k != SegmentKind::Kept {
                        *v = 0.0;
                    }
                }
            }
            fused.overlay = Some(Overlay {
                label: "GP only".into(),
                channels: (0..fused.channels.len())
                    .map(|j| gp_q.iter().map(|q| q[j]).collect())
                    .collect(),
            });
            fused.subtitle = format!(
                "Hybrid on {}: kept (GP band) where the demonstrations agree, re-planned elsewhere; dots: low variance; dashed: GP only.",
                o.robot.name
            );
            let points = traj
                .iter()
                .map(|q| {
                    o.robot
                        .chain
                        .forward(q)
                        .map(|p| p.translation.vector.into())
                        .context("FK of the hybrid trajectory")
                })
                .collect::<Result<Vec<[f64; 3]>>>()?;
            scene_plot.paths.push(EePath {
                label: "hybrid".into(),
                kinds: o.hybrid.rows.clone(),
                points,
            });
            scene_plot.subtitle = format!(
                "{} among the moved objects and an unknown box: GP only and hybrid (kept and planned parts).",
                o.robot.name
            );
        }
        None => {
            scene_plot.subtitle = format!(
                "{}: GP only (blue); the hybrid reproduction is infeasible here (see summary.json).",
                o.robot.name
            );
            fused.subtitle = format!(
                "GP only on {} (the hybrid reproduction is infeasible: red); low-variance marks along the bottom.",
                o.robot.name
            );
        }
    }
    o.files
        .extend(crate::report::write(dir, &policies, &fused, &scene_plot)?);
    let title = format!("splice demo on {}: GP only and hybrid", o.robot.name);
    let replay = crate::report::replay::hybrid::replay_input(
        &o.robot,
        &o.scene,
        &o.gp,
        &o.hybrid.reproduction,
        title,
    )?;
    o.files.push(crate::report::replay::write(dir, &replay)?);
    let gp_path = dir.join(GP_TRAJECTORY_CSV);
    write_trajectory(&gp_path, o, &gp_q, &vec!["gp"; n])?;
    o.files.push(gp_path);
    let path = dir.join(TRAJECTORY_CSV);
    match o.hybrid.trajectory.clone() {
        Some(traj) => {
            let src: Vec<&str> = o.hybrid.rows.iter().map(|&k| kind_name(k)).collect();
            write_trajectory(&path, o, &traj, &src)?;
            o.files.push(path);
        }
        // An earlier run's trajectory would contradict this summary.
        None if path.is_file() => std::fs::remove_file(&path)
            .with_context(|| format!("removing the earlier {}", path.display()))?,
        None => {}
    }
    Ok(())
}

fn figures_json(f: &Figures) -> Value {
    json!({
        "collision_steps": f.collision_steps,
        "touches": f.touches.iter().map(|t| json!({
            "part": t.part, "obstacle": t.obstacle, "samples": t.samples, "first_step": t.first_step,
        })).collect::<Vec<_>>(),
        "min_clearance_m": f.min_clearance,
        "max_tilt_deg": f.max_tilt.to_degrees(),
        "grasp_error_m": f.grasp_error,
        "target_error_m": f.target_error,
    })
}

fn segment_json(s: &Segment) -> Value {
    json!({
        "first": s.steps.start,
        "last": s.steps.end.saturating_sub(1),
        "kind": kind_name(s.kind),
        "why": s.why,
    })
}

/// The summary object (`summary.json`, and `--json`'s output).
pub(crate) fn summary_json(o: &Outcome, total: Duration) -> Value {
    let p = &o.phases;
    let t = &o.hybrid.timings;
    json!({
        "format": "splice-demo-summary",
        "version": 1,
        "task": task_name(o),
        "robot": o.robot.name,
        "seed": o.seed,
        "seeds": {
            "demonstrations": o.seed,
            "scene": o.seed.wrapping_add(super::world::SCENE_SEED_OFFSET),
            "planner": o.seed,
        },
        "demonstrations": super::DEMONSTRATIONS,
        "steps": o.gp.steps.len(),
        "duration_s": o.gp.duration,
        "recheck_factor": FINE,
        "scene": {
            "objects": o.scene.objects.iter().map(|ob| json!({"name": ob.name, "position": ob.position})).collect::<Vec<_>>(),
            "obstacles": o.scene.obstacles.iter().map(|ob| json!({"name": ob.name, "position": ob.position})).collect::<Vec<_>>(),
            "built_to_show": match o.obstacle {
                super::ObstacleChoice::OnPath => "avoidance",
                super::ObstacleChoice::AtGrasp => "infeasible",
            },
            "box_step": o.box_step,
        },
        "gp": figures_json(&o.gp_figures),
        "hybrid": {
            "feasible": o.hybrid.trajectory.is_some(),
            "figures": o.hybrid_figures.as_ref().map(figures_json),
            "segments": o.hybrid.segments.iter().map(segment_json).collect::<Vec<_>>(),
            "timings_s": {
                "classify": t.classify.as_secs_f64(),
                "planning": t.planning.as_secs_f64(),
                "retime": t.retime.as_secs_f64(),
            },
        },
        "timings_s": {
            "synthesis": p.synthesis.as_secs_f64(),
            "learning": p.learning.as_secs_f64(),
            "scene": p.scene.as_secs_f64(),
            "gp_reproduction": p.gp.as_secs_f64(),
            "hybrid": p.hybrid.as_secs_f64(),
            "report": p.report.as_secs_f64(),
            "total": total.as_secs_f64(),
        },
        "files": o.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
    })
}

/// Writes `summary.json` (recording it in `o.files` first, so the summary lists itself).
///
/// # Errors
/// The file cannot be written.
pub(crate) fn write_summary(dir: &Path, o: &mut Outcome, total: Duration) -> Result<()> {
    let path = dir.join(SUMMARY_JSON);
    o.files.push(path.clone());
    let text = format!("{:#}\n", summary_json(o, total));
    write_atomic(&path, |tmp| Ok(std::fs::write(tmp, &text)?))
}

fn millimetres(x: f64) -> String {
    format!("{:.2} mm", 1e3 * x)
}

fn clearance(x: f64) -> String {
    if x.is_finite() {
        millimetres(x)
    } else {
        "no obstacle".to_owned()
    }
}

fn collisions(f: &Figures) -> String {
    if f.collision_steps == 0 {
        "none".to_owned()
    } else if f.collision_steps == 1 {
        "1 step".to_owned()
    } else {
        format!("{} steps", f.collision_steps)
    }
}

/// The readable comparison.
pub(crate) fn print_table(o: &Outcome, dir: &Path) {
    println!(
        "splice demo: {} on {}, seed {}: {} demonstrations learned, reproduced among moved objects and an unknown box",
        task_name(o),
        o.robot.name,
        o.seed,
        super::DEMONSTRATIONS
    );
    for ob in &o.scene.objects {
        let p: Vec<String> = ob.position.iter().map(|x| format!("{x:.3}")).collect();
        println!("  object    {:<6} at ({})", ob.name, p.join(", "));
    }
    for ob in &o.scene.obstacles {
        let p: Vec<String> = ob.position.iter().map(|x| format!("{x:.3}")).collect();
        let where_ = match o.box_step {
            Some(step) => format!("on the GP-only path at step {step}"),
            None => format!(
                "touching the {} where it is grasped",
                o.task.object_names()[0]
            ),
        };
        println!("  obstacle  {:<6} at ({}), {where_}", ob.name, p.join(", "));
    }
    println!();
    let g = &o.gp_figures;
    let h = o.hybrid_figures.as_ref();
    let col = |f: &dyn Fn(&Figures) -> String| h.map_or_else(|| "infeasible".to_owned(), f);
    let rows: Vec<(&str, String, String)> = vec![
        ("collisions (10x re-check)", collisions(g), col(&collisions)),
        (
            "min clearance",
            clearance(g.min_clearance),
            col(&|f| clearance(f.min_clearance)),
        ),
        (
            "cup tilt while carried (max)",
            format!("{:.1}°", g.max_tilt.to_degrees()),
            col(&|f| format!("{:.1}°", f.max_tilt.to_degrees())),
        ),
        (
            "grasp error",
            millimetres(g.grasp_error),
            col(&|f| millimetres(f.grasp_error)),
        ),
        (
            "target error",
            millimetres(g.target_error),
            col(&|f| millimetres(f.target_error)),
        ),
        (
            "planning time",
            "-".to_owned(),
            format!("{:.3} s", o.hybrid.timings.planning.as_secs_f64()),
        ),
    ];
    println!("  {:<30} {:>14} {:>14}", "", "GP only", "hybrid");
    for (name, a, b) in rows {
        println!("  {name:<30} {a:>14} {b:>14}");
    }
    for (label, f) in [("GP only", Some(g)), ("hybrid", h)] {
        for t in f.map_or(&[][..], |f| &f.touches) {
            println!(
                "  {label}: `{}` touches `{}` from step {} ({} of the re-check's samples)",
                t.part, t.obstacle, t.first_step, t.samples
            );
        }
    }
    let segs: Vec<String> = o
        .hybrid
        .segments
        .iter()
        .map(|s| {
            format!(
                "{} {}-{}",
                kind_name(s.kind),
                s.steps.start,
                s.steps.end.saturating_sub(1)
            )
        })
        .collect();
    println!("  segments: {}", segs.join(", "));
    for s in o.hybrid.segments.iter().filter(|s| s.why.is_some()) {
        println!(
            "  hybrid infeasible in steps {}-{}: {}",
            s.steps.start,
            s.steps.end.saturating_sub(1),
            s.why.as_deref().unwrap_or_default()
        );
    }
    if o.hybrid.infeasible().is_some() {
        println!(
            "  no trajectory.csv (a trajectory that collides is never written){}",
            if o.obstacle == super::ObstacleChoice::AtGrasp {
                "; infeasible is what this scene was built to show"
            } else {
                ""
            }
        );
    }
    let p = &o.phases;
    println!(
        "  time: synthesis {:.2} s, learning {:.2} s, scene {:.2} s, GP {:.3} s, hybrid {:.3} s, report {:.2} s",
        p.synthesis.as_secs_f64(),
        p.learning.as_secs_f64(),
        p.scene.as_secs_f64(),
        p.gp.as_secs_f64(),
        p.hybrid.as_secs_f64(),
        p.report.as_secs_f64()
    );
    println!();
    println!("wrote to {}:", dir.display());
    for f in &o.files {
        println!("  {}", f.display());
    }
    println!(
        "open {} in a browser (or `rsvg-convert -o scene.png {}`)",
        dir.join(crate::report::SCENE_SVG).display(),
        dir.join(crate::report::SCENE_SVG).display()
    );
}
