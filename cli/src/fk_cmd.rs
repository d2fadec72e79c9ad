//! `splice fk`: forward kinematics of a built-in robot or a URDF at one configuration.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use splice_kinematics::urdf::{UrdfOptions, load_urdf};
use splice_kinematics::{Kinematics, Pose, Robot};

/// Arguments of `splice fk`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("model").required(true).args(["robot", "urdf"])))]
pub(crate) struct FkArgs {
    /// Built-in robot: katana or panda.
    #[arg(long)]
    robot: Option<String>,
    /// URDF file (the chain runs from the root link to the single leaf link).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Joint values, comma separated (rad or m), e.g. `--q 0.1,-0.5,0.3`.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Also print every link frame.
    #[arg(long)]
    frames: bool,
    /// Evaluate configurations outside the joint limits instead of refusing them.
    #[arg(long)]
    allow_out_of_limits: bool,
}

#[derive(Debug, Serialize)]
struct FrameOut {
    name: String,
    position: [f64; 3],
    quaternion_wxyz: [f64; 4],
    rpy: [f64; 3],
}

#[derive(Debug, Serialize)]
struct FkOut {
    position: [f64; 3],
    quaternion_wxyz: [f64; 4],
    rpy: [f64; 3],
    frames: Vec<FrameOut>,
}

fn frame_out(name: &str, p: &Pose) -> FrameOut {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    let (r, pi, y) = p.rotation.euler_angles();
    FrameOut {
        name: name.to_owned(),
        position: [t.x, t.y, t.z],
        quaternion_wxyz: [q.w, q.i, q.j, q.k],
        rpy: [r, pi, y],
    }
}

fn parse_q(text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .with_context(|| format!("--q: value {i} (`{}`) is not a number", s.trim()))
        })
        .collect()
}

fn load(args: &FkArgs) -> Result<Robot> {
    match (&args.robot, &args.urdf) {
        (Some(name), None) => Ok(Robot::builtin(name)?),
        (None, Some(path)) => {
            let model = load_urdf(path, &UrdfOptions::default())
                .with_context(|| format!("loading {}", path.display()))?;
            for w in &model.warnings {
                eprintln!("warning: {w}");
            }
            Ok(model.robot)
        }
        _ => bail!("give exactly one of --robot and --urdf"),
    }
}

/// Runs the command, printing to stdout.
pub(crate) fn run(args: &FkArgs) -> Result<()> {
    let robot = load(args)?;
    let q = parse_q(&args.q)?;
    let chain = &robot.chain;
    if args.allow_out_of_limits {
        chain.forward(&q)?;
    } else {
        chain
            .check_limits(&q)
            .context("use --allow-out-of-limits to evaluate it anyway")?;
    }
    let tool = chain.forward(&q)?;
    let names = chain.link_names();
    let tool_out = frame_out(names.last().map_or("tool", String::as_str), &tool);
    let frames = if args.frames {
        chain
            .frames(&q)?
            .iter()
            .zip(&names[1..])
            .map(|(p, n)| frame_out(n, p))
            .collect()
    } else {
        Vec::new()
    };
    if args.json {
        let out = FkOut {
            position: tool_out.position,
            quaternion_wxyz: tool_out.quaternion_wxyz,
            rpy: tool_out.rpy,
            frames,
        };
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    let v = |a: &[f64]| {
        a.iter()
            .map(|x| format!("{x:>11.6}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!(
        "robot {} ({} joints), tool frame {}",
        robot.name,
        chain.dof(),
        tool_out.name
    );
    println!("position (m)       {}", v(&tool_out.position));
    println!("quaternion (wxyz)  {}", v(&tool_out.quaternion_wxyz));
    println!("rpy (rad)          {}", v(&tool_out.rpy));
    if args.frames {
        println!();
        println!(
            "{:<32} {:>35}   {:>47}",
            "frame", "position (m)", "quaternion (wxyz)"
        );
        for f in &frames {
            println!(
                "{:<32} {}   {}",
                f.name,
                v(&f.position),
                v(&f.quaternion_wxyz)
            );
        }
    }
    Ok(())
}
