//! `replay.html`: a reproduction in 3-D in any browser, offline. One self-contained page — our
//! own canvas-2D renderer (`template.html`, a depth-sorted painter's algorithm with flat
//! shading) with the [`payload`] inlined as JSON — so it opens from a file with no network, no
//! external script and no font.
//!
//! One call, [`write`], serves every command: `splice reproduce --report` passes one motion (GP
//! only); a command with a splicer passes two (GP only and hybrid), which the page switches
//! between or shows as a ghost arm beside the other.

pub(crate) mod hybrid;
pub(crate) mod payload;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use splice_kinematics::collision::{Attachment, Obstacle};
use splice_kinematics::{Robot, Scene};

use super::SegmentKind;
use crate::io::write_atomic;

/// The file name of the replay in the report's folder.
pub(crate) const REPLAY_HTML: &str = "replay.html";

/// The page around the payload; `/*PAYLOAD*/null` is replaced by the JSON.
const TEMPLATE: &str = include_str!("template.html");
/// The placeholder in [`TEMPLATE`].
const PLACEHOLDER: &str = "/*PAYLOAD*/null";

/// Everything a replay shows.
#[derive(Debug, Clone)]
pub(crate) struct ReplayInput<'a> {
    /// The robot, with the collision shapes the planner checks.
    pub(crate) robot: &'a Robot,
    /// The scene the motions were made in.
    pub(crate) scene: &'a Scene,
    /// A line for the page's header.
    pub(crate) title: String,
    /// The motions (at least one).
    pub(crate) modes: Vec<ModeTrajectory>,
    /// Obstacles the command checked besides the scene's and its table (e.g. scene objects that
    /// are not frames of the skill, as the splicer models them); drawn and checked like them.
    pub(crate) extra_obstacles: Vec<Obstacle>,
}

/// An object the tool carries from one step on (the grasped cup).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Carried {
    /// Its shape and its pose in the tool frame.
    pub(crate) attachment: Attachment,
    /// The first step it is carried at.
    pub(crate) from_step: usize,
}

/// One motion of the robot.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ModeTrajectory {
    /// Its name (`GP only`, `hybrid`).
    pub(crate) label: String,
    /// Time of each step (s).
    pub(crate) times: Vec<f64>,
    /// The joint configuration at each step.
    pub(crate) q: Vec<Vec<f64>>,
    /// What each step is (kept, planned, GP only, …).
    pub(crate) kinds: Vec<SegmentKind>,
    /// The object carried, if any: drawn on the tool and checked with the arm from its step.
    pub(crate) carried: Option<Carried>,
}

/// The page's HTML with the payload of `input` inlined.
///
/// # Errors
/// As [`payload::build`].
pub(crate) fn render(input: &ReplayInput<'_>) -> Result<String> {
    let json = payload::to_script_json(&payload::build(input)?)?;
    Ok(TEMPLATE.replacen(PLACEHOLDER, &json, 1))
}

/// Writes `dir/replay.html` (the folder created if needed) atomically; returns its path.
///
/// # Errors
/// As [`render`], or a file that cannot be written.
pub(crate) fn write(dir: &Path, input: &ReplayInput<'_>) -> Result<PathBuf> {
    let html = render(input).context("the replay")?;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating the report folder {}", dir.display()))?;
    let path = dir.join(REPLAY_HTML);
    write_atomic(&path, |tmp| Ok(std::fs::write(tmp, html.as_bytes())?))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::payload::{FORMAT, Payload, VERSION, rotation_of};
    use super::*;
    use splice_kinematics::Kinematics;
    use splice_kinematics::scene::{SceneObject, SceneObstacle, Shape};

    fn scene() -> Scene {
        Scene {
            objects: vec![SceneObject::at("cup", &[0.4, 0.1, 0.0])],
            obstacles: vec![SceneObstacle {
                name: "wall".into(),
                shape: Shape::Box {
                    half_extents: [0.05, 1.0, 1.0],
                },
                position: [0.5, 0.0, 0.0],
                rotation_rpy: None,
                quaternion_xyzw: None,
            }],
            table_height: Some(0.0),
        }
    }

    /// The Katana turning from +x (stretched into the wall) to the side, `n` steps.
    fn turning(n: usize, kind: SegmentKind) -> ModeTrajectory {
        let q = (0..n)
            .map(|i| vec![1.5 * i as f64 / (n - 1) as f64, 0.0, 0.0, 0.0, 0.0])
            .collect();
        ModeTrajectory {
            label: format!("{kind:?}"),
            times: (0..n).map(|i| i as f64 * 0.1).collect(),
            q,
            kinds: vec![kind; n],
            carried: None,
        }
    }

    fn read(html: &str) -> Payload {
        let start = html.find("id=\"payload\"").unwrap();
        let open = start + html[start..].find('>').unwrap() + 1;
        let close = open + html[open..].find("</script>").unwrap();
        serde_json::from_str(&html[open..close]).unwrap()
    }

    #[test]
    fn payload_round_trips_through_the_page() {
        let robot = Robot::katana();
        let scene = scene();
        let mut hybrid = turning(12, SegmentKind::Kept);
        hybrid.kinds[4..8].fill(SegmentKind::Planned);
        let input = ReplayInput {
            robot: &robot,
            scene: &scene,
            title: "a </script> in a name".into(),
            modes: vec![turning(12, SegmentKind::Gp), hybrid],
            extra_obstacles: Vec::new(),
        };
        let built = payload::build(&input).unwrap();
        let html = render(&input).unwrap();
        assert!(!html.contains(PLACEHOLDER));
        assert_eq!(
            html.matches("</script>").count(),
            2,
            "only the page's own scripts close"
        );
        let back = read(&html);
        assert_eq!(back, built);
        assert_eq!(back.format, FORMAT);
        assert_eq!(back.version, VERSION);
        // Shapes and counts: the robot's shapes, one pose per body per step, the wall and the
        // table, the cup's frame.
        assert_eq!(back.robot.shapes.len(), robot.shapes.len());
        assert_eq!(back.robot.bodies.len(), robot.chain.dof() + 2);
        assert_eq!(back.scene.obstacles.len(), 2);
        assert_eq!(back.scene.obstacles[1].name, "table");
        assert_eq!(back.scene.objects.len(), 1);
        let m = &back.modes[1];
        assert_eq!(m.poses.len(), 12);
        assert!(m.poses.iter().all(|p| p.len() == robot.chain.dof() + 2));
        let kinds: Vec<_> = m
            .segments
            .iter()
            .map(|s| (s.kind.as_str(), s.first, s.last))
            .collect();
        assert_eq!(kinds, [("kept", 0, 3), ("planned", 4, 7), ("kept", 8, 11)]);
        // The tool pose is the chain's forward kinematics, to the rounding.
        let q = &input.modes[1].q[7];
        let tool = robot.chain.forward(q).unwrap();
        let p = m.poses[7][robot.chain.dof() + 1];
        for (k, want) in tool.translation.vector.iter().enumerate() {
            assert!((p[k] - want).abs() <= 5e-5);
            assert!((m.ee[7][k] - want).abs() <= 5e-5);
        }
        assert!(rotation_of(&p).angle_to(&tool.rotation) < 1e-3);
    }

    #[test]
    fn contact_is_reported_where_the_arm_hits_the_wall() {
        let robot = Robot::katana();
        let scene = scene();
        let input = ReplayInput {
            robot: &robot,
            scene: &scene,
            title: String::new(),
            modes: vec![turning(20, SegmentKind::Gp)],
            extra_obstacles: Vec::new(),
        };
        let p = payload::build(&input).unwrap();
        let contacts = &p.modes[0].contacts;
        // Pointing at the wall at the start, turned away from it at the end.
        assert_eq!(contacts.first().map(|c| c.step), Some(0));
        assert!(
            contacts
                .iter()
                .all(|c| c.obstacle == "wall" && !c.self_collision)
        );
        assert!(contacts.last().unwrap().step < 19);
        let c = &contacts[0];
        assert_eq!(p.robot.bodies[c.body], c.link);
    }

    #[test]
    fn mismatched_or_invalid_motions_are_errors_that_name_them() {
        let robot = Robot::katana();
        let scene = scene();
        let mut short = turning(5, SegmentKind::Gp);
        short.kinds.pop();
        let mut nan = turning(5, SegmentKind::Gp);
        nan.label = "hybrid".into();
        nan.q[3][2] = f64::NAN;
        for (mode, needle) in [(short, "4 kinds"), (nan, "motion `hybrid`, step 3")] {
            let input = ReplayInput {
                robot: &robot,
                scene: &scene,
                title: String::new(),
                modes: vec![mode],
                extra_obstacles: Vec::new(),
            };
            let e = format!("{:#}", render(&input).unwrap_err());
            assert!(e.contains(needle), "{e}");
        }
        let none = ReplayInput {
            robot: &robot,
            scene: &scene,
            title: String::new(),
            modes: vec![],
            extra_obstacles: Vec::new(),
        };
        assert!(render(&none).is_err());
    }

    #[test]
    fn carried_object_and_extra_obstacles_are_drawn_and_checked() {
        use nalgebra::Isometry3;
        use splice_kinematics::Primitive;
        let robot = Robot::katana();
        // No wall; a post the command adds, off to the side where the arm ends.
        let mut scene = scene();
        scene.obstacles.clear();
        let tool = robot.chain.forward(&[1.5, 0.0, 0.0, 0.0, 0.0]).unwrap();
        let t = tool.translation.vector;
        let post = Obstacle::new(
            "post",
            Primitive::Cylinder {
                radius: 0.03,
                half_length: 0.05,
            },
            Isometry3::translation(t.x, t.y, t.z - 0.16),
        );
        // A cup hanging 0.12 m below the tool from step 10 on: only the cup reaches the post.
        let cup = Attachment {
            name: "cup".into(),
            shape: Primitive::Cylinder {
                radius: 0.03,
                half_length: 0.04,
            },
            pose: tool.inverse() * Isometry3::translation(t.x, t.y, t.z - 0.12),
        };
        let mut mode = turning(20, SegmentKind::Kept);
        mode.carried = Some(Carried {
            attachment: cup,
            from_step: 10,
        });
        let mut without = mode.clone();
        without.label = "no cup".into();
        without.carried = None;
        let input = ReplayInput {
            robot: &robot,
            scene: &scene,
            title: String::new(),
            modes: vec![mode, without],
            extra_obstacles: vec![post],
        };
        let p = read(&render(&input).unwrap());
        let names: Vec<_> = p.scene.obstacles.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(names, ["table", "post"]);
        let carrying = &p.modes[0];
        assert_eq!(
            carrying
                .carried
                .as_ref()
                .map(|c| (c.name.as_str(), c.from_step)),
            Some(("cup", 10))
        );
        let last = carrying
            .contacts
            .last()
            .expect("the carried cup reaches the post");
        assert_eq!(
            (last.step, last.link.as_str(), last.obstacle.as_str()),
            (19, "cup", "post")
        );
        assert!(last.carried);
        assert!(carrying.contacts.iter().all(|c| c.carried && c.step >= 10));
        assert!(p.modes[1].contacts.is_empty(), "{:?}", p.modes[1].contacts);
        assert!(p.modes[1].carried.is_none());
    }
}
