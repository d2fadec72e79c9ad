//! `splice demo`: the whole method on synthetic data, in one command. Four demonstrations are
//! synthesised and written as CSV files (the path a user's recordings take), read back and
//! learned; a new scene moves the objects and puts an unknown box on the GP-only path; the skill
//! is reproduced GP-only and hybrid, the two are compared, and the report is written.
//!
//! Modules: [`task`] (what the demonstrations say about grasp, carry and release), [`world`]
//! (the new scene and the collision models a reproduction is judged with), [`splice`] (the one
//! call into the hybrid splicer), [`measure`] (the comparison's figures), [`output`] (table,
//! JSON, files).

mod measure;
mod output;
mod splice;
mod task;
mod world;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use splice_kinematics::{Robot, Scene};
use splice_lfd::demo::read_set;
use splice_lfd::reproduce::{Policy, Space};
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{self, SynthParams, Task};

use crate::io::write_atomic;
use crate::lfd_cmd::{SynthRobot, TaskChoice};
use measure::Figures;
use splice::Spliced;
use task::TaskFacts;
use world::Judge;

/// Demonstrations the demo synthesises (the paper's four).
const DEMONSTRATIONS: usize = 4;

/// What the unknown obstacle of the new scene is built to show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ObstacleChoice {
    /// A box on the GP-only path in the transfer: GP-only collides, hybrid goes around it.
    OnPath,
    /// A box touching the cup where it is grasped: the hybrid reproduction is infeasible and
    /// says which segment and why (exit status 0 when it does).
    AtGrasp,
}

/// Arguments of `splice demo`.
#[derive(Debug, Args)]
pub(crate) struct DemoArgs {
    /// The task demonstrated.
    #[arg(long, value_enum, default_value_t = TaskChoice::GraspAndEmpty)]
    task: TaskChoice,
    /// The robot.
    #[arg(long, value_enum, default_value_t = SynthRobot::Katana)]
    robot: SynthRobot,
    /// The unknown obstacle: on the GP path (the default), or at the grasp (infeasible).
    #[arg(long, value_enum, default_value_t = ObstacleChoice::OnPath)]
    obstacle: ObstacleChoice,
    /// Seed of everything random: demonstrations, the new scene, the planner.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder for the demonstrations, skill, scene and report (created if needed).
    #[arg(long, default_value = "splice-demo")]
    out: PathBuf,
    /// Print one JSON summary object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Wall-clock time of the demo's phases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Phases {
    /// Synthesising and writing the demonstrations.
    pub(crate) synthesis: Duration,
    /// Reading them back and learning the skill (and saving it).
    pub(crate) learning: Duration,
    /// Building the new scene (one GP reproduction to put the box on its path).
    pub(crate) scene: Duration,
    /// The GP-only reproduction in the new scene.
    pub(crate) gp: Duration,
    /// The hybrid reproduction.
    pub(crate) hybrid: Duration,
    /// Measuring both, drawing and writing the report.
    pub(crate) report: Duration,
}

/// Everything the demo found, for the table, the JSON and the files.
#[derive(Debug)]
pub(crate) struct Outcome {
    /// The task.
    pub(crate) task: Task,
    /// The robot.
    pub(crate) robot: Robot,
    /// The seed.
    pub(crate) seed: u64,
    /// The skill.
    pub(crate) skill: Skill,
    /// The new scene.
    pub(crate) scene: Scene,
    /// What the obstacle was built to show.
    pub(crate) obstacle: ObstacleChoice,
    /// The step whose GP-only end-effector position the box was centred on (on the path).
    pub(crate) box_step: Option<usize>,
    /// The GP-only reproduction.
    pub(crate) gp: Policy,
    /// Its figures.
    pub(crate) gp_figures: Figures,
    /// The hybrid reproduction.
    pub(crate) hybrid: Spliced,
    /// Its figures (`None` when infeasible).
    pub(crate) hybrid_figures: Option<Figures>,
    /// Phase times.
    pub(crate) phases: Phases,
    /// Files written so far.
    pub(crate) files: Vec<PathBuf>,
}

fn configuration(robot: SynthRobot, task: Task) -> Result<(Robot, SynthParams)> {
    Ok(match robot {
        SynthRobot::Katana => (Robot::builtin("katana")?, SynthParams::katana(task)),
        SynthRobot::Panda => (Robot::builtin("panda")?, SynthParams::panda(task)),
    })
}

/// Runs `splice demo`.
pub(crate) fn run(args: &DemoArgs) -> Result<()> {
    let started = Instant::now();
    if args.out.exists() && !args.out.is_dir() {
        bail!("--out {}: exists and is not a folder", args.out.display());
    }
    let task = match args.task {
        TaskChoice::GraspAndEmpty => Task::GraspAndEmpty,
        TaskChoice::PickAndPlace => Task::PickAndPlace,
    };
    let (robot, params) = configuration(args.robot, task)?;
    let mut phases = Phases::default();
    let mut files = Vec::new();

    let t = Instant::now();
    let generated = synth::generate_detailed(&robot, &params, DEMONSTRATIONS, args.seed)
        .context("synthesising the demonstrations")?;
    let demos: Vec<_> = generated.iter().map(|g| g.demonstration.clone()).collect();
    let demo_dir = args.out.join("demos");
    let paths = synth::write_demos(&demo_dir, &demos)
        .with_context(|| format!("writing the demonstrations to {}", demo_dir.display()))?;
    phases.synthesis = t.elapsed();
    let facts = TaskFacts::from_demos(task, &generated)
        .context("the demonstrations' plans lack a grasp or a release")?;

    let t = Instant::now();
    let read = read_set(&paths).context("reading the demonstrations back")?;
    let (skill, _) =
        Skill::learn(&read, Some(&robot), &LearnConfig::default()).context("learning the skill")?;
    let skill_path = args.out.join("skill.json");
    let text = skill.to_json_string();
    write_atomic(&skill_path, |tmp| Ok(std::fs::write(tmp, &text)?))?;
    phases.learning = t.elapsed();
    files.extend(paths);
    files.push(skill_path);

    let start = skill
        .model()
        .joint()
        .and_then(|j| j.steps.first())
        .map(|e| e.mean.clone())
        .context("the skill has no joint policy to start from")?;
    let t = Instant::now();
    let objects = world::moved_objects(&robot, &params, args.seed)?;
    let probe = skill
        .reproduce(Some(&robot.chain), &objects, &start, Space::Both)
        .context("reproducing the skill among the moved objects")?;
    let (scene, box_step) = match args.obstacle {
        ObstacleChoice::OnPath => {
            let replanned = splice::replanned_intervals(&robot, &probe)?;
            let probe_q: Vec<Vec<f64>> = probe.steps.iter().map(|s| s.mean.clone()).collect();
            let (scene, step) = world::with_box_on_path(
                |t| replanned.get(t).copied().unwrap_or(false),
                &robot,
                &objects,
                skill.s(),
                &probe_q,
                &probe,
                &facts,
            )?;
            (scene, Some(step))
        }
        ObstacleChoice::AtGrasp => (world::with_box_at_grasp(&objects, task)?, None),
    };
    let scene_path = args.out.join("scene.json");
    let scene_text = scene.to_json_string();
    write_atomic(&scene_path, |tmp| Ok(std::fs::write(tmp, &scene_text)?))?;
    files.push(scene_path);
    phases.scene = t.elapsed();

    let t = Instant::now();
    let gp = skill
        .reproduce(Some(&robot.chain), &scene, &start, Space::Both)
        .context("the GP-only reproduction")?;
    phases.gp = t.elapsed();
    let gp_trajectory: Vec<Vec<f64>> = gp.steps.iter().map(|s| s.mean.clone()).collect();
    let grasp_step = task::nearest_step(skill.s(), facts.grasp_s);
    let [grasped, _] = task.object_names();
    let gp_judge = Judge::new(&robot, &scene, grasped, &gp_trajectory[grasp_step])?;

    let t = Instant::now();
    let hybrid = splice::splice(&robot, &scene, &gp, args.seed, facts.tool_up)?;
    phases.hybrid = t.elapsed();

    let t = Instant::now();
    let gp_figures = measure::measure(&robot, &scene, &gp_judge, &facts, skill.s(), &gp_trajectory)
        .context("measuring the GP-only reproduction")?;
    let hybrid_figures = match &hybrid.trajectory {
        Some(traj) => {
            let judge = Judge::new(&robot, &scene, grasped, &traj[grasp_step])?;
            Some(
                measure::measure(&robot, &scene, &judge, &facts, skill.s(), traj)
                    .context("measuring the hybrid reproduction")?,
            )
        }
        None => None,
    };
    let mut outcome = Outcome {
        task,
        robot,
        seed: args.seed,
        skill,
        scene,
        obstacle: args.obstacle,
        box_step,
        gp,
        gp_figures,
        hybrid,
        hybrid_figures,
        phases,
        files,
    };
    output::write_report(&args.out, &mut outcome)?;
    outcome.phases.report = t.elapsed();
    output::write_summary(&args.out, &mut outcome, started.elapsed())?;
    if args.json {
        println!("{}", output::summary_json(&outcome, started.elapsed()));
    } else {
        output::print_table(&outcome, &args.out);
    }
    let expected = args.obstacle == ObstacleChoice::AtGrasp;
    match (outcome.hybrid.infeasible(), expected) {
        (Some(seg), false) => bail!(
            "the hybrid reproduction is infeasible in steps {}-{}: {} (the scene was built for the hybrid to go around the box; the GP-only pictures are in {})",
            seg.steps.start,
            seg.steps.end.saturating_sub(1),
            seg.why.as_deref().unwrap_or("no reason given"),
            args.out.display()
        ),
        (None, true) => bail!(
            "the scene was built to be infeasible (a box touching the {} at the grasp), but the hybrid reproduction found a collision-free trajectory",
            task.object_names()[0]
        ),
        _ => {}
    }
    Ok(())
}
