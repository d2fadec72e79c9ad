//! `splice fk`: forward kinematics of a built-in robot or a URDF at one configuration.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use serde::Serialize;
use splice_kinematics::{KinError, Kinematics, Pose, Robot};

use crate::io::{RobotSpec, load_robot, parse_list};

/// Arguments of `splice fk`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("model").required(true).args(["robot", "urdf"])))]
pub(crate) struct FkArgs {
    /// Built-in robot (katana, panda or panda_spherized) or a URDF file (`.urdf`).
    #[arg(long)]
    robot: Option<String>,
    /// URDF file (the chain runs from the root link, or `--base`, to the single leaf link, or
    /// the link above all leaves when only fixed joints follow it, or `--tip`).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// With `--urdf`: the link where the chain ends; needed when the tree branches below a
    /// movable joint (a hand with two sliding fingers). Branches off the chain move with the
    /// link they hang from.
    #[arg(long)]
    tip: Option<String>,
    /// With `--urdf`: the link where the chain starts (default: the root link).
    #[arg(long)]
    base: Option<String>,
    /// With `--urdf`: hold a movable joint off the chain at a value, `NAME=VALUE` (rad or m;
    /// repeatable). Unlisted ones are held at 0.
    #[arg(long = "hold", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    hold: Vec<String>,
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

fn load(args: &FkArgs) -> Result<Robot> {
    if args
        .robot
        .as_deref()
        .is_some_and(|r| r.eq_ignore_ascii_case("none"))
    {
        bail!("fk needs a robot: --robot katana|panda|FILE.urdf or --urdf FILE");
    }
    let spec = RobotSpec {
        robot: args.robot.clone(),
        urdf: args.urdf.clone(),
        tip: args.tip.clone(),
        base: args.base.clone(),
        hold: args.hold.clone(),
    };
    load_robot(&spec)?.context("fk needs a robot")
}

/// Runs the command, printing to stdout.
pub(crate) fn run(args: &FkArgs) -> Result<()> {
    let robot = load(args)?;
    let q = parse_list("--q", &args.q)?;
    let chain = &robot.chain;
    if args.allow_out_of_limits {
        chain.forward(&q).context("--q")?;
    } else {
        match chain.check_limits(&q) {
            Ok(()) => {}
            // Only a value outside its limits can be evaluated anyway; a wrong joint count or a
            // NaN cannot, so they get no hint.
            Err(e @ KinError::OutOfLimits { .. }) => {
                bail!("--q: {e} (use --allow-out-of-limits to evaluate it anyway)");
            }
            Err(e) => return Err(e).context("--q"),
        }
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
