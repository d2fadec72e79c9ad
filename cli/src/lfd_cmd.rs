//! `splice demos`, `splice learn`, `splice reproduce`: synthetic demonstrations, learning a skill
//! from demonstration files, and reproducing it in a scene (GP only; the hybrid splicer comes
//! with its own issue).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::demo::{Alignment, DtwParams, read_set};
use splice_lfd::reproduce::{Policy, Space};
use splice_lfd::skill::{KernelChoice, LearnConfig, LearnReport, Regression, Skill};
use splice_lfd::synth::{self, SynthParams, Task};

use crate::io::{
    RobotSpec, load_robot, parse_list, read_json_text, write_atomic, write_csv_atomic,
};

/// The synthetic task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum TaskChoice {
    /// Grasp the `cup`, carry it upright to the `trash`, tilt it to empty it.
    GraspAndEmpty,
    /// Pick the `object`, carry it upright to the `target`, place it.
    PickAndPlace,
}

/// The demonstrating robot of `splice demos`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SynthRobot {
    /// The Katana (5 joints).
    Katana,
    /// The Franka Panda (7 joints).
    Panda,
}

/// Arguments of `splice demos`.
#[derive(Debug, Args)]
pub(crate) struct DemosArgs {
    /// The task demonstrated.
    #[arg(long, value_enum)]
    task: TaskChoice,
    /// The robot demonstrating.
    #[arg(long, value_enum, default_value_t = SynthRobot::Katana)]
    robot: SynthRobot,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 4)]
    count: usize,
    /// Seed of the human-like variation (same seed, same demonstrations).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder to write `demo1.csv` + `demo1.objects.json`, … into (created if needed).
    #[arg(long)]
    out: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `splice demos`.
pub(crate) fn run_demos(args: &DemosArgs) -> Result<()> {
    crate::io::check_folder("--out", &args.out)?;
    let task = match args.task {
        TaskChoice::GraspAndEmpty => Task::GraspAndEmpty,
        TaskChoice::PickAndPlace => Task::PickAndPlace,
    };
    let (robot, params) = match args.robot {
        SynthRobot::Katana => (Robot::builtin("katana")?, SynthParams::katana(task)),
        SynthRobot::Panda => (Robot::builtin("panda")?, SynthParams::panda(task)),
    };
    let demos = synth::generate(&robot, &params, args.count, args.seed)
        .context("generating the demonstrations")?;
    let paths = synth::write_demos(&args.out, &demos)?;
    let files: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    if args.json {
        println!(
            "{}",
            json!({
                "robot": robot.name,
                "task": task.object_names(),
                "count": demos.len(),
                "seed": args.seed,
                "files": files,
                "channels": demos[0].channel_names(),
                "samples": demos.iter().map(|d| d.len()).collect::<Vec<_>>(),
            })
        );
    } else {
        println!(
            "{} demonstrations on {} (objects {}), seed {}:",
            demos.len(),
            robot.name,
            task.object_names().join(", "),
            args.seed
        );
        for (d, f) in demos.iter().zip(&files) {
            println!(
                "  {f}  {} samples, {:.2} s (+ {})",
                d.len(),
                d.duration(),
                splice_lfd::demo::io::sidecar_path(std::path::Path::new(f)).display()
            );
        }
    }
    Ok(())
}

/// Time alignment before resampling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum AlignChoice {
    /// Normalised time only.
    None,
    /// Dynamic time warping onto the first demonstration.
    Dtw,
}

/// The channels' kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum LearnKernel {
    /// Squared exponential (the paper's).
    Se,
    /// Matérn ν = 5/2, in exact state-space form (the default: as good, ~15× faster; see
    /// `splice_lfd::skill::KernelChoice`).
    Matern52,
}

/// Arguments of `splice learn`.
#[derive(Debug, Args)]
pub(crate) struct LearnArgs {
    /// Demonstration CSV files (`t,<channels…>`, objects in `<stem>.objects.json` or
    /// `obj.<name>.x/.y/.z` columns).
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// katana, panda, a URDF file (`.urdf`), or `none` for a robot-free task-space skill.
    #[arg(long)]
    robot: String,
    /// With a URDF: the link where the chain ends.
    #[arg(long)]
    tip: Option<String>,
    /// With a URDF: the link where the chain starts.
    #[arg(long)]
    base: Option<String>,
    /// Steps T every demonstration is resampled to.
    #[arg(short = 'T', long = "steps", default_value_t = splice_lfd::defaults::RESAMPLE_STEPS)]
    steps: usize,
    /// Time alignment.
    #[arg(long, value_enum, default_value_t = AlignChoice::None)]
    align: AlignChoice,
    /// The paper's homoscedastic GP per channel instead of the heteroscedastic one.
    #[arg(long)]
    homoscedastic: bool,
    /// Kernel of every channel's GP.
    #[arg(long, value_enum, default_value_t = LearnKernel::Matern52)]
    kernel: LearnKernel,
    /// Where to write the skill (JSON).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `splice learn`.
pub(crate) fn run_learn(args: &LearnArgs) -> Result<()> {
    let robot = load_robot(&RobotSpec {
        robot: Some(args.robot.clone()),
        tip: args.tip.clone(),
        base: args.base.clone(),
        ..RobotSpec::default()
    })?;
    for p in &args.demos {
        if p.is_dir() {
            bail!("demonstration {}: a folder, not a CSV file", p.display());
        }
        if !p.is_file() {
            bail!("demonstration {}: no such file", p.display());
        }
    }
    let demos = read_set(&args.demos).context("reading the demonstrations")?;
    let config = LearnConfig {
        steps: args.steps,
        alignment: match args.align {
            AlignChoice::None => Alignment::None,
            AlignChoice::Dtw => Alignment::Dtw(DtwParams::default()),
        },
        regression: if args.homoscedastic {
            Regression::Homoscedastic
        } else {
            Regression::Heteroscedastic
        },
        kernel: match args.kernel {
            LearnKernel::Se => KernelChoice::SquaredExponential,
            LearnKernel::Matern52 => KernelChoice::Matern52,
        },
        ..LearnConfig::default()
    };
    let files = args
        .demos
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let (skill, report) = Skill::learn(&demos, robot.as_ref(), &config)
        .with_context(|| format!("learning from {files}"))?;
    let text = skill.to_json_string();
    write_atomic(&args.out, |tmp| Ok(std::fs::write(tmp, &text)?))?;
    if args.json {
        println!("{}", learn_json(args, &skill, &report));
    } else {
        print_learn(args, &skill, &report);
    }
    Ok(())
}

fn learn_json(args: &LearnArgs, skill: &Skill, report: &LearnReport) -> Value {
    json!({
        "skill": args.out.display().to_string(),
        "robot": skill.robot(),
        "demonstrations": args.demos.len(),
        "steps": skill.steps(),
        "duration_s": skill.duration(),
        "regression": if args.homoscedastic { "homoscedastic" } else { "heteroscedastic" },
        "channels": report.channels,
        "frames": report.frames,
        "fit_time_s": report.fit_time.as_secs_f64(),
        "fits": report.fits.len(),
        "variance": report.variance.iter().map(|v| json!({
            "frame": v.frame,
            "max": v.max,
            "fraction": v.fraction,
            "tight": v.tight,
        })).collect::<Vec<_>>(),
        "warps": report.warps.iter().map(|w| json!({
            "demo": w.demo,
            "mean_shift": w.mean_shift,
            "max_shift": w.max_shift,
        })).collect::<Vec<_>>(),
    })
}

fn print_learn(args: &LearnArgs, skill: &Skill, report: &LearnReport) {
    println!(
        "skill on {} from {} demonstrations, T = {} steps, {:.2} s: {}",
        skill.robot(),
        args.demos.len(),
        skill.steps(),
        skill.duration(),
        args.out.display()
    );
    println!("channels  {}", report.channels.join(", "));
    println!("frames    {}", report.frames.join(", "));
    println!(
        "fit       {} GPs ({}), {:.3} s",
        report.fits.len(),
        if args.homoscedastic {
            "homoscedastic"
        } else {
            "heteroscedastic"
        },
        report.fit_time.as_secs_f64()
    );
    for w in &report.warps {
        println!(
            "warp      {}: mean shift {:.4}, max {:.4}",
            w.demo, w.mean_shift, w.max_shift
        );
    }
    println!("variance (tight: total variance below the fraction of its maximum)");
    for v in &report.variance {
        let ranges: Vec<String> = v
            .tight
            .iter()
            .map(|r| format!("{}-{}", r.first, r.last))
            .collect();
        println!(
            "  {:<10} max {:.3e}, tight (< {}) at steps {}",
            v.frame,
            v.max,
            v.fraction,
            if ranges.is_empty() {
                "none".to_owned()
            } else {
                ranges.join(", ")
            }
        );
    }
}

/// Which fused estimates reproduction uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SpaceChoice {
    /// The joint policy only.
    Joint,
    /// The object frames only.
    Task,
    /// Both.
    Both,
}

/// How the trajectory is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Mode {
    /// The GP policy alone.
    Gp,
    /// GP segments spliced with planned ones (`splice_hybrid::Splicer`).
    Hybrid,
}

/// Arguments of `splice reproduce`.
#[derive(Debug, Args)]
pub(crate) struct ReproduceArgs {
    /// The skill file (from `splice learn`).
    skill: PathBuf,
    /// The scene (JSON: objects, obstacles, table height).
    #[arg(long)]
    scene: PathBuf,
    /// katana, panda, a URDF file (`.urdf`) or `none`; default: the skill's robot (built-in),
    /// none for a robot-free skill.
    #[arg(long)]
    robot: Option<String>,
    /// With a URDF: the link where the chain ends.
    #[arg(long)]
    tip: Option<String>,
    /// With a URDF: the link where the chain starts.
    #[arg(long)]
    base: Option<String>,
    /// Start configuration, comma separated (rad or m); default: the skill's mean joint start.
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Which estimates are fused.
    #[arg(long, value_enum, default_value_t = SpaceChoice::Both)]
    space: SpaceChoice,
    /// gp: the GP policy; hybrid: kept GP segments spliced with re-planned ones.
    #[arg(long, value_enum, default_value_t = Mode::Gp)]
    mode: Mode,
    /// --mode hybrid: re-plan every cut segment, or only those whose GP path collides.
    #[arg(long, value_enum, default_value_t = crate::hybrid_cmd::ReplanChoice::All)]
    replan: crate::hybrid_cmd::ReplanChoice,
    /// --mode hybrid: the planner's seed (same seed, same trajectory).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// --mode hybrid: the carried object's up axis in the tool frame, `x,y,z`, as the
    /// demonstrations held it; held cuts keep it within the tilt tolerance of world up.
    /// Default: the tool axis that points up at each held cut's start on the GP path.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    tool_up: Option<String>,
    /// Where to write the trajectory CSV: `t`, the channels, `var_<channel>`, `source`.
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Also write the report's pictures into this folder (created if needed): `policies.svg`,
    /// `policy.svg`, `scene.svg`.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

/// Runs `splice reproduce`.
pub(crate) fn run_reproduce(args: &ReproduceArgs) -> Result<()> {
    if let Some(dir) = &args.report {
        crate::io::check_folder("--report", dir)?;
    }
    let skill = Skill::from_json_str(&read_json_text(&args.skill)?)
        .with_context(|| format!("skill {}", args.skill.display()))?;
    let scene = Scene::from_json_str(&read_json_text(&args.scene)?)
        .with_context(|| format!("scene {}", args.scene.display()))?;
    let robot_name = match &args.robot {
        Some(r) => r.clone(),
        None if skill.is_robot_free() => "none".to_owned(),
        None => skill.robot().to_owned(),
    };
    let robot = load_robot(&RobotSpec {
        robot: Some(robot_name.clone()),
        tip: args.tip.clone(),
        base: args.base.clone(),
        ..RobotSpec::default()
    })
    .with_context(|| {
        if args.robot.is_none() {
            format!("the skill's robot `{robot_name}` (give --robot katana|panda|FILE.urdf)")
        } else {
            format!("--robot {robot_name}")
        }
    })?;
    let start = match (&args.start, &robot) {
        (Some(text), _) => parse_list("--start", text)?,
        (None, Some(_)) => skill
            .model()
            .joint()
            .and_then(|j| j.steps.first())
            .map(|e| e.mean.clone())
            .with_context(|| {
                format!(
                    "skill {} has no joint policy to take a start from: give --start",
                    args.skill.display()
                )
            })?,
        (None, None) => Vec::new(),
    };
    let space = match args.space {
        SpaceChoice::Joint => Space::Joint,
        SpaceChoice::Task => Space::Task,
        SpaceChoice::Both => Space::Both,
    };
    let chain = robot.as_ref().map(|r| &r.chain as &dyn Kinematics);
    let policy = skill
        .reproduce(chain, &scene, &start, space)
        .with_context(|| {
            format!(
                "reproducing {} in {}",
                args.skill.display(),
                args.scene.display()
            )
        })?;
    // A frame the skill holds tight that the arm cannot get to (an object out of reach): the
    // trajectory would not do the task, in either mode, so it is refused, as `evaluate` does.
    if robot.is_some()
        && let Some(cause) = splice_hybrid::evaluate::modes::unreached_frame(&policy)
    {
        bail!(
            "out of reach in {}: {}; no trajectory written",
            args.scene.display(),
            cause.detail
        );
    }
    if args.mode == Mode::Hybrid {
        let tool_up = match &args.tool_up {
            Some(text) => match parse_list("--tool-up", text)?[..] {
                [x, y, z] => Some([x, y, z]),
                ref v => bail!(
                    "--tool-up: expected 3 comma-separated numbers x,y,z, got {}",
                    v.len()
                ),
            },
            None => None,
        };
        let run = crate::hybrid_cmd::HybridRun {
            out: &args.out,
            json: args.json,
            seed: args.seed,
            tool_up,
            replan: args.replan,
            skill_path: &args.skill,
            report: args.report.as_deref(),
        };
        return crate::hybrid_cmd::run(&run, &skill, &policy, robot.as_ref(), &scene);
    }
    write_trajectory(args, &skill, &policy)?;
    let pictures = match &args.report {
        Some(dir) => {
            let (policies, fused, scene_plot) = crate::report::gp_report(
                &skill,
                &scene,
                &policy,
                robot.as_ref().map(|r| r.name.as_str()),
            );
            let mut written = crate::report::write(dir, &policies, &fused, &scene_plot)
                .with_context(|| format!("the report in {}", dir.display()))?;
            if let Some(robot) = &robot {
                written.push(write_replay(dir, robot, &scene, &policy, args)?);
            }
            written
        }
        None => Vec::new(),
    };
    let pictures: Vec<String> = pictures.iter().map(|p| p.display().to_string()).collect();
    let end = policy
        .steps
        .last()
        .map(|s| s.position.clone())
        .unwrap_or_default();
    if args.json {
        println!(
            "{}",
            json!({
                "trajectory": args.out.display().to_string(),
                "mode": "gp",
                "robot": robot.as_ref().map_or("none", |r| r.name.as_str()),
                "space": format!("{space:?}").to_lowercase(),
                "steps": policy.steps.len(),
                "duration_s": policy.duration,
                "start": start,
                "skipped": policy.skipped,
                "clamps": policy.clamps.iter().map(|c| json!({
                    "step": c.step, "joint": c.joint, "wanted": c.wanted, "limit": c.limit,
                })).collect::<Vec<_>>(),
                "end_position": end,
                "report": pictures,
            })
        );
    } else {
        println!(
            "reproduced {} on {} in {} ({:?} space, GP only): {}",
            args.skill.display(),
            robot.as_ref().map_or("no robot", |r| r.name.as_str()),
            args.scene.display(),
            space,
            args.out.display()
        );
        println!(
            "steps     {} over {:.2} s",
            policy.steps.len(),
            policy.duration
        );
        println!(
            "skipped   {}",
            if policy.skipped.is_empty() {
                "none".to_owned()
            } else {
                policy.skipped.join(", ")
            }
        );
        println!("clamps    {}", policy.clamps.len());
        for c in policy.clamps.iter().take(5) {
            println!(
                "  step {} joint {}: {:.4} -> {:.4}",
                c.step, c.joint, c.wanted, c.limit
            );
        }
        let e: Vec<String> = end.iter().map(|x| format!("{x:.4}")).collect();
        println!("end       end effector at ({})", e.join(", "));
        if !pictures.is_empty() {
            println!("report    {}", pictures.join(", "));
        }
    }
    Ok(())
}

/// `DIR/replay.html` of a GP-only reproduction: one motion, every step `gp`.
fn write_replay(
    dir: &std::path::Path,
    robot: &Robot,
    scene: &Scene,
    policy: &Policy,
    args: &ReproduceArgs,
) -> Result<PathBuf> {
    use crate::report::SegmentKind;
    use crate::report::replay::{ModeTrajectory, ReplayInput};
    let gp = ModeTrajectory {
        label: "GP only".to_owned(),
        times: policy.steps.iter().map(|s| s.time).collect(),
        q: policy.steps.iter().map(|s| s.mean.clone()).collect(),
        kinds: vec![SegmentKind::Gp; policy.steps.len()],
        carried: None,
    };
    let input = ReplayInput {
        robot,
        scene,
        title: format!(
            "{} in {} on {}: GP-only reproduction",
            file_name(&args.skill),
            file_name(&args.scene),
            robot.name
        ),
        modes: vec![gp],
        extra_obstacles: Vec::new(),
    };
    crate::report::replay::write(dir, &input)
        .with_context(|| format!("the replay in {}", dir.display()))
}

/// The last component of a path, for titles.
fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The trajectory CSV: `t`, the channels, `var_<channel>` for each, `source` (`gp`).
fn write_trajectory(args: &ReproduceArgs, skill: &Skill, policy: &Policy) -> Result<()> {
    let names = skill.channel_names();
    let mut header = vec!["t".to_owned()];
    header.extend(names.iter().cloned());
    header.extend(names.iter().map(|n| format!("var_{n}")));
    header.push("source".to_owned());
    for s in &policy.steps {
        if s.mean.len() != names.len() || s.var.len() != names.len() {
            bail!(
                "the policy has {} coordinates, the skill {} channels",
                s.mean.len(),
                names.len()
            );
        }
    }
    let rows = policy.steps.iter().map(|s| {
        let mut row = vec![s.time.to_string()];
        row.extend(s.mean.iter().map(f64::to_string));
        row.extend(s.var.iter().map(f64::to_string));
        row.push("gp".to_owned());
        row
    });
    write_csv_atomic(&args.out, &header, rows)
}
