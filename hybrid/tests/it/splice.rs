//! Acceptance of the hybrid splicer (issue 11): a box on the GP path in the middle of the
//! transfer, an obstacle touching the cup at the grasp, and proptests of splicing, on the Katana
//! and the Panda.
//!
//! Everything is judged with the robots loaded from their URDF files
//! (`kinematics/robots/*.urdf`: the URDF parser's chains and shapes), independent of the
//! built-in chains the splicer planned with. A skill is learned once per robot (`OnceLock`).

use std::sync::OnceLock;

use proptest::prelude::*;
use splice_hybrid::arm::TiltFunction;
use splice_hybrid::classify::SegmentKind;
use splice_hybrid::defaults::{TILT_EDGE_MARGIN, TILT_TOLERANCE};
use splice_hybrid::scenario::{first_gp_collision, obstacle_on_path, obstacle_touching};
use splice_hybrid::splice::world::World;
use splice_hybrid::splice::{Outcome, Source, TiltDecision};
use splice_hybrid::{Replan, Reproduction, SpliceParams, Splicer, TiltParams};
use splice_kinematics::urdf::{UrdfOptions, load_urdf};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::{Policy, Space};
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{Generated, SynthParams, Task, ViaPoint, generate_detailed};
use splice_rrt::{RrtConnect, RrtConnectParams, ValidityChecker};

struct Learned {
    robot: Robot,
    judge: Robot,
    params: SynthParams,
    skill: Skill,
}

fn learned(name: &str) -> &'static Learned {
    static KATANA: OnceLock<Learned> = OnceLock::new();
    static PANDA: OnceLock<Learned> = OnceLock::new();
    let cell = if name == "katana" { &KATANA } else { &PANDA };
    cell.get_or_init(|| {
        let (robot, params) = if name == "katana" {
            (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty))
        } else {
            (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty))
        };
        let demos = generate_detailed(&robot, &params, 4, 7).unwrap();
        let set: Vec<Demonstration> = demos.iter().map(|g| g.demonstration.clone()).collect();
        let (skill, _) = Skill::learn(&set, Some(&robot), &LearnConfig::default()).unwrap();
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../kinematics/robots/{name}.urdf"));
        let judge = load_urdf(&path, &UrdfOptions::default()).unwrap().robot;
        Learned {
            robot,
            judge,
            params,
            skill,
        }
    })
}

/// A new scene (the objects of demonstration `seed`), its plan, and the policy there.
fn reproduce(l: &Learned, seed: u64) -> (Generated, Scene, Policy) {
    let g = generate_detailed(&l.robot, &l.params, 1, seed)
        .unwrap()
        .remove(0);
    let scene = g.plan.scene(l.params.task);
    let policy = l
        .skill
        .reproduce(
            Some(&l.robot.chain),
            &scene,
            &g.plan.points[0].q,
            Space::Both,
        )
        .unwrap();
    (g, scene, policy)
}

fn splicer(seed: u64, replan: Replan) -> Splicer<RrtConnect> {
    Splicer::new(
        RrtConnect::new(RrtConnectParams::default()),
        SpliceParams {
            seed,
            replan,
            ..SpliceParams::default()
        },
    )
    .unwrap()
}

/// The middle step of the first cut after a kept segment (the transfer).
fn mid_transfer(r: &Reproduction) -> usize {
    let s = r
        .segments
        .iter()
        .find(|s| s.kind == SegmentKind::Cut && s.steps.start > 0)
        .expect("a transfer cut");
    (s.steps.start + s.steps.end) / 2
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The judge's world: the URDF robot with the same obstacles and, from the attach step, the
/// carried cup.
fn judge_world(l: &Learned, scene: &Scene, policy: &Policy, r: &Reproduction) -> World {
    let frames: Vec<String> = policy.steps[0]
        .frames
        .iter()
        .map(|f| f.object.clone())
        .collect();
    let q = &r.trajectory.as_ref().unwrap();
    let carried = r
        .carried
        .as_ref()
        .map(|(name, k)| (name.as_str(), q[*k].q.as_slice()));
    World::new(&l.judge, scene, &frames, carried).unwrap()
}

/// Every row valid, and every motion between rows `from..=to` free at `step` resolution.
fn free_between(
    world: &World,
    attach: Option<usize>,
    q: &[Vec<f64>],
    from: usize,
    to: usize,
    step: f64,
) -> Result<(), String> {
    for k in from..to {
        let checker = world.at(k, attach);
        let (a, b) = (&q[k], &q[k + 1]);
        let n = (dist(a, b) / step).ceil().max(1.0) as usize;
        for i in 0..=n {
            let u = i as f64 / n as f64;
            let s: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + u * (y - x)).collect();
            if !checker.is_valid(&s) {
                return Err(format!("motion {k} → {} collides at u = {u}", k + 1));
            }
        }
    }
    Ok(())
}

/// The laws of issue 11's proptests, for a feasible reproduction.
fn check_laws(l: &Learned, scene: &Scene, policy: &Policy, r: &Reproduction) -> Result<(), String> {
    let rows = r.trajectory.as_ref().ok_or("no trajectory")?;
    let steps = policy.steps.len();
    // The segments partition the trajectory: no gap, no overlap.
    let mut next = 0;
    for s in &r.segments {
        if s.steps.start != next || s.steps.is_empty() {
            return Err(format!(
                "segment {} starts at {}, expected {next}",
                s.index, s.steps.start
            ));
        }
        next = s.steps.end;
    }
    if next != steps || rows.len() != steps {
        return Err(format!(
            "segments end at {next}, rows {}, steps {steps}",
            rows.len()
        ));
    }
    let q: Vec<Vec<f64>> = rows.iter().map(|r| r.q.clone()).collect();
    for s in &r.segments {
        // Kept segments unchanged, bit for bit.
        if matches!(s.outcome, Outcome::Kept) {
            for k in s.steps.clone() {
                let same = rows[k]
                    .q
                    .iter()
                    .zip(&policy.steps[k].mean)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                if !same || rows[k].source != Source::Kept {
                    return Err(format!("kept step {k} changed"));
                }
            }
        }
        if let Outcome::Planned(p) = &s.outcome {
            let (from, to) = p.anchors;
            // Anchors bit for bit, hence continuous at the junctions.
            for k in [from, to] {
                if !rows[k]
                    .q
                    .iter()
                    .zip(&policy.steps[k].mean)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
                {
                    return Err(format!("anchor {k} moved"));
                }
            }
            // Continuity: no step across a junction is larger than the largest step inside the
            // planned motion or the GP motion next to it.
            let largest =
                |a: usize, b: usize| (a..b).map(|k| dist(&q[k], &q[k + 1])).fold(0.0, f64::max);
            let inside = largest(from, to);
            for (a, b) in [
                (from.saturating_sub(1), from),
                (to, (to + 1).min(steps - 1)),
            ] {
                let gp = dist(&policy.steps[a].mean, &policy.steps[b].mean);
                if dist(&q[a], &q[b]) > inside.max(gp) + 1e-12 {
                    return Err(format!("jump at junction {a}/{b}"));
                }
            }
            // Collision-free at 10× finer resolution (judged by the URDF robot).
            let world = judge_world(l, scene, policy, r);
            let attach = r.carried.as_ref().map(|c| c.1);
            free_between(
                &world,
                attach,
                &q,
                from,
                to,
                SpliceParams::default().max_step / 10.0,
            )
            .map_err(|e| format!("segment {}: {e}", s.index))?;
            // The orientation constraint at every waypoint of a constrained segment.
            let held = match &p.tilt {
                TiltDecision::Held(h) => Some((h, to)),
                TiltDecision::HeldUntil { held, until, .. } => Some((held, *until)),
                _ => None,
            };
            if let Some((h, to)) = held {
                let f = splice_hybrid::arm::TiltFunction::new(
                    &l.judge.chain,
                    &q[h.reference_step],
                    [0.0, 0.0, 1.0],
                )
                .unwrap();
                for (k, qk) in q.iter().enumerate().take(to + 1).skip(from) {
                    let tilt = f.tilt(qk);
                    if tilt > h.tolerance + 1e-9 {
                        return Err(format!("step {k} tilted {tilt} > {}", h.tolerance));
                    }
                }
            }
        }
    }
    Ok(())
}

fn box_mid_transfer(name: &str) {
    let l = learned(name);
    let (g, scene, policy) = reproduce(l, 1001);
    let plain = splicer(0, Replan::All)
        .splice(&l.robot, &scene, &policy)
        .unwrap();
    let boxed = obstacle_on_path(&policy, &scene, mid_transfer(&plain), 0.03).unwrap();
    assert!(
        first_gp_collision(&l.judge, &boxed, &policy)
            .unwrap()
            .is_some(),
        "{name}: the GP path must hit the box"
    );
    for replan in [Replan::All, Replan::Colliding] {
        let r = splicer(3, replan)
            .splice(&l.robot, &boxed, &policy)
            .unwrap();
        if let Some((s, why)) = r.infeasible() {
            panic!("{name} {replan:?}: segment {} infeasible: {why}", s.index);
        }
        check_laws(l, &boxed, &policy, &r).unwrap_or_else(|e| panic!("{name} {replan:?}: {e}"));
        let rows = r.trajectory.as_ref().unwrap();
        let q: Vec<Vec<f64>> = rows.iter().map(|r| r.q.clone()).collect();
        // The whole trajectory is free (kept parts too), cup attached after the grasp.
        let world = judge_world(l, &boxed, &policy, &r);
        free_between(
            &world,
            r.carried.as_ref().map(|c| c.1),
            &q,
            0,
            q.len() - 1,
            0.001,
        )
        .unwrap_or_else(|e| panic!("{name} {replan:?}: {e}"));
        assert!(
            rows.iter().any(|r| r.source == Source::Planned),
            "{name}: nothing re-planned"
        );
        // The grasp within 1 cm of where the demonstration grasped this cup.
        let grasp = g.plan.point(ViaPoint::Grasp).unwrap();
        let s = policy.steps.iter().map(|s| s.time).collect::<Vec<_>>();
        let mid = 0.5 * (grasp.arrive + grasp.leave) / g.plan.duration() * policy.duration;
        let k = (0..s.len())
            .min_by(|&a, &b| (s[a] - mid).abs().total_cmp(&(s[b] - mid).abs()))
            .unwrap();
        let at = l.judge.chain.forward(&q[k]).unwrap().translation.vector;
        let e = dist(at.as_slice(), &grasp.target);
        assert!(e < 0.01, "{name} {replan:?}: grasp {e} m off");
        // Empties at the target: the end within 2 cm of the demonstration's end.
        let want = l
            .judge
            .chain
            .forward(&g.plan.points.last().unwrap().q)
            .unwrap()
            .translation
            .vector;
        let got = l
            .judge
            .chain
            .forward(q.last().unwrap())
            .unwrap()
            .translation
            .vector;
        let e = dist(got.as_slice(), want.as_slice());
        assert!(e < 0.02, "{name} {replan:?}: end {e} m off");
    }
}

#[test]
fn katana_box_mid_transfer_is_avoided() {
    box_mid_transfer("katana");
}

#[test]
fn panda_box_mid_transfer_is_avoided() {
    box_mid_transfer("panda");
}

fn touching_cup(name: &str) {
    let l = learned(name);
    let (_, scene, policy) = reproduce(l, 1001);
    let scene = obstacle_touching(&scene, "cup", 0.01).unwrap();
    let r = splicer(0, Replan::All)
        .splice(&l.robot, &scene, &policy)
        .unwrap();
    assert!(
        r.trajectory.is_none(),
        "{name}: an infeasible reproduction has no trajectory"
    );
    let (s, why) = r.infeasible().expect("infeasible");
    let text = why.to_string();
    assert!(text.contains("`obstacle`"), "{name}: {text}");
    assert!(
        text.contains("attached object `cup`") || text.contains("link `"),
        "{name}: {text}"
    );
    // The segment named is the grasp (the kept segment the cup is attached at the end of), or
    // the cut that reaches it.
    let grasp = r.carried.as_ref().map(|c| c.1).unwrap();
    let at = r
        .segments
        .iter()
        .find(|s| s.steps.contains(&grasp))
        .unwrap();
    assert!(
        s.index == at.index || s.index + 1 == at.index,
        "{name}: segment {} {:?}, grasp at step {grasp} in segment {}",
        s.index,
        s.steps,
        at.index
    );
}

#[test]
fn katana_obstacle_touching_the_cup_is_infeasible() {
    touching_cup("katana");
}

#[test]
fn panda_obstacle_touching_the_cup_is_infeasible() {
    touching_cup("panda");
}

#[test]
fn same_seed_same_trajectory() {
    let l = learned("katana");
    let (_, scene, policy) = reproduce(l, 1002);
    let plain = splicer(0, Replan::All)
        .splice(&l.robot, &scene, &policy)
        .unwrap();
    let boxed = obstacle_on_path(&policy, &scene, mid_transfer(&plain), 0.03).unwrap();
    let a = splicer(5, Replan::All)
        .splice(&l.robot, &boxed, &policy)
        .unwrap();
    let b = splicer(5, Replan::All)
        .splice(&l.robot, &boxed, &policy)
        .unwrap();
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.segments, b.segments);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn splicing_laws(
        panda in any::<bool>(),
        scene_seed in 1000u64..1040,
        at in 0.3f64..0.7,
        half in 0.02f64..0.04,
        seed in 0u64..1000,
        colliding in any::<bool>(),
    ) {
        let l = learned(if panda { "panda" } else { "katana" });
        let (_, scene, policy) = reproduce(l, scene_seed);
        let plain = splicer(0, Replan::All).splice(&l.robot, &scene, &policy).unwrap();
        let cut = plain.segments.iter().find(|s| s.kind == SegmentKind::Cut && s.steps.start > 0);
        prop_assume!(cut.is_some());
        let cut = cut.unwrap();
        let step = cut.steps.start + ((cut.steps.len() as f64) * at) as usize;
        let boxed = obstacle_on_path(&policy, &scene, step, half);
        prop_assume!(boxed.is_ok());
        let boxed = boxed.unwrap();
        let replan = if colliding { Replan::Colliding } else { Replan::All };
        let r = splicer(seed, replan).splice(&l.robot, &boxed, &policy).unwrap();
        match r.infeasible() {
            // Infeasible is an answer, but then there is no trajectory, and it says why.
            Some((_, why)) => prop_assert!(r.trajectory.is_none() && !why.to_string().is_empty()),
            None => {
                let laws = check_laws(l, &boxed, &policy, &r);
                prop_assert!(laws.is_ok(), "{:?}", laws);
            }
        }
    }
}

#[test]
fn no_path_within_the_budget_is_an_answer() {
    let l = learned("katana");
    let (_, scene, policy) = reproduce(l, 1001);
    let plain = splicer(0, Replan::All)
        .splice(&l.robot, &scene, &policy)
        .unwrap();
    let mut boxed = obstacle_on_path(&policy, &scene, mid_transfer(&plain), 0.03).unwrap();
    // A second box where the straight joint-space motion between the transfer's anchors puts
    // the tool, so that the first greedy connection fails too.
    let (from, to) = plain
        .segments
        .iter()
        .find_map(|s| match &s.outcome {
            Outcome::Planned(p) if p.anchors.0 > 0 => Some(p.anchors),
            _ => None,
        })
        .unwrap();
    let mid: Vec<f64> = policy.steps[from]
        .mean
        .iter()
        .zip(&policy.steps[to].mean)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    let at = l.robot.chain.forward(&mid).unwrap().translation.vector;
    boxed
        .obstacles
        .push(splice_kinematics::scene::SceneObstacle {
            name: "straight".into(),
            shape: splice_kinematics::scene::Shape::Sphere { radius: 0.03 },
            position: [at.x, at.y, at.z],
            rotation_rpy: None,
            quaternion_xyzw: None,
        });
    let mut tiny = Splicer::new(
        RrtConnect::new(RrtConnectParams::default()),
        SpliceParams {
            iterations: 1,
            attempts: 1,
            ..SpliceParams::default()
        },
    )
    .unwrap();
    let r = tiny.splice(&l.robot, &boxed, &policy).unwrap();
    let (s, why) = r
        .infeasible()
        .expect("one iteration cannot go around the box");
    assert_eq!(s.kind, SegmentKind::Cut);
    assert!(
        matches!(
            why,
            splice_hybrid::splice::Infeasible::NoPath {
                iterations: 1,
                attempts: 1
            }
        ),
        "{why}"
    );
    assert!(r.trajectory.is_none());
    // Bad settings are refused up front.
    for bad in [
        SpliceParams {
            max_step: 0.0,
            ..SpliceParams::default()
        },
        SpliceParams {
            attempts: 0,
            ..SpliceParams::default()
        },
    ] {
        assert!(Splicer::new(RrtConnect::new(RrtConnectParams::default()), bad).is_err());
    }
    // A robot that is not the policy's is refused with the dimensions.
    let err = splicer(0, Replan::All)
        .splice(&Robot::panda(), &scene, &policy)
        .unwrap_err();
    assert!(err.to_string().contains("expected 7"), "{err}");
}

/// With the cup's axis given ([`TiltParams::axis`]: the demonstrations' `tool_up`), every row of
/// a held cut keeps that axis within the cut's tolerance of world up, judged by the URDF robot:
/// the tilt the task measures, not the tilt from the GP path's (possibly tilted) reference. A
/// tolerance is only widened past [`TILT_TOLERANCE`] to an anchor's own tilt plus the edge
/// margin.
#[test]
fn a_given_cup_axis_is_held_from_world_up() {
    for name in ["katana", "panda"] {
        let l = learned(name);
        let (g, scene, policy) = reproduce(l, 1003);
        let params = SpliceParams {
            seed: 5,
            tilt: TiltParams {
                axis: Some(g.plan.tool_up),
                ..TiltParams::default()
            },
            ..SpliceParams::default()
        };
        let r = Splicer::new(RrtConnect::new(RrtConnectParams::default()), params)
            .unwrap()
            .splice(&l.robot, &scene, &policy)
            .unwrap();
        assert!(r.infeasible().is_none(), "{name}: {:?}", r.infeasible());
        let rows = r.trajectory.as_ref().unwrap();
        let world =
            TiltFunction::with_axis(&l.judge.chain, g.plan.tool_up, [0.0, 0.0, 1.0]).unwrap();
        let mut held_cuts = 0;
        for s in &r.segments {
            let Outcome::Planned(p) = &s.outcome else {
                continue;
            };
            let (h, to) = match &p.tilt {
                TiltDecision::Held(h) => (h, s.steps.end),
                TiltDecision::HeldUntil { held, until, .. } => (held, *until),
                _ => continue,
            };
            held_cuts += 1;
            let anchors = world
                .tilt(&policy.steps[h.reference_step].mean)
                .max(world.tilt(&policy.steps[to.min(rows.len() - 1)].mean));
            assert!(
                h.tolerance <= TILT_TOLERANCE.max(anchors + TILT_EDGE_MARGIN) + 1e-12,
                "{name}: tolerance {} for anchors tilted {anchors}",
                h.tolerance
            );
            for (k, row) in rows.iter().enumerate().take(to + 1).skip(s.steps.start) {
                let tilt = world.tilt(&row.q);
                assert!(
                    tilt <= h.tolerance + 1e-9,
                    "{name} step {k}: the cup tilts {tilt} > {}",
                    h.tolerance
                );
            }
        }
        assert!(held_cuts > 0, "{name}: no held cut to check");
    }
}
