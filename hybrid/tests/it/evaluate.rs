//! `evaluate`: small fixed-seed evaluations (a few scenes), the independent check against
//! deliberately bad trajectories, impossible scenes, every failure class of the tally, and
//! determinism across thread counts.

use std::sync::OnceLock;
use std::time::Duration;

use nalgebra::Vector3;
use splice_hybrid::evaluate::{
    self, Attempt, Cause, CauseKind, EvalConfig, GpMode, HybridMode, Impossibility, Label, Mode,
    PlanOnlyMode, Reported, ReportedKind, SceneInput, SceneSpec, Setup, Trajectory, check, modes,
    outcome, scenes, seed,
};
use splice_kinematics::scene::{SceneObstacle, Shape};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::synth::{SynthParams, Task};

const SEED: u64 = 3;

fn katana() -> &'static Setup {
    static CELL: OnceLock<Setup> = OnceLock::new();
    CELL.get_or_init(|| {
        Setup::new(
            &Robot::katana(),
            &SynthParams::katana(Task::GraspAndEmpty),
            4,
            SEED,
        )
        .unwrap()
    })
}

fn config(scenes: usize, threads: usize) -> EvalConfig {
    EvalConfig {
        scenes,
        obstacles: 1,
        seed: SEED,
        threads,
        demonstrations: 4,
    }
}

fn scene(index: usize) -> SceneSpec {
    scenes::generate(katana(), index, seed::derive(SEED, index as u64), 1).unwrap()
}

/// `evaluate` of the Katana's grasp-and-empty skill, without progress reports.
fn grasp_and_empty(
    config: &EvalConfig,
    modes: &[&dyn Mode],
) -> Result<evaluate::Evaluation, evaluate::EvalError> {
    evaluate::evaluate(
        &Robot::katana(),
        &SynthParams::katana(Task::GraspAndEmpty),
        config,
        modes,
        &|_| {},
    )
}

/// The scene's objects without any obstacle.
fn without_obstacles(scene: &Scene) -> Scene {
    Scene {
        obstacles: Vec::new(),
        ..scene.clone()
    }
}

fn claimed_success(trajectory: Trajectory) -> Attempt {
    Attempt {
        reported: Reported::Success,
        trajectory: Some(trajectory),
        time: Duration::ZERO,
    }
}

fn run(mode: &dyn Mode, setup: &Setup, scene: &Scene) -> Attempt {
    let policy = setup.reproduce(scene);
    mode.run(&SceneInput {
        setup,
        scene,
        policy: &policy,
        reproduce_time: Duration::ZERO,
        seed: 11,
    })
}

/// The GP trajectory with joint `joint` moved by `delta` at every sample whose normalised time
/// lies in `window`.
fn bent(
    setup: &Setup,
    spec: &SceneSpec,
    joint: usize,
    delta: f64,
    window: (f64, f64),
) -> Trajectory {
    let mut t = Trajectory::from_policy(&spec.free_policy);
    let d = setup.skill.duration();
    for (time, q) in t.times.iter().zip(t.q.iter_mut()) {
        let s = time / d;
        if s >= window.0 && s <= window.1 {
            q[joint] += delta;
        }
    }
    t
}

#[test]
fn criteria_come_from_the_demonstrations() {
    let c = &katana().criteria;
    assert!(c.carry.0 < c.grasp_s && c.grasp_s < c.carry.1);
    assert!(c.transfer.0 > c.grasp_s && c.transfer.1 <= c.carry.1);
    assert_eq!(c.held, (c.grasp_s, 1.0));
    // Upright to sensor noise while carried; the tolerance adds the documented margin.
    assert!(c.demonstrated_tilt < 0.01, "{}", c.demonstrated_tilt);
    assert!((c.tilt_tolerance - c.demonstrated_tilt - 0.05).abs() < 1e-12);
    // The side grasp 10 cm above the cup and the end 22 cm above the trash (the
    // demonstrator's offsets), to IK accuracy.
    assert!(
        (c.grasp_offset[2] - 0.10).abs() < 0.002,
        "{:?}",
        c.grasp_offset
    );
    assert!(
        (c.target_offset[2] - 0.22).abs() < 0.002,
        "{:?}",
        c.target_offset
    );
}

#[test]
fn scenes_repeat_from_their_seed_and_keep_objects_in_the_demonstrated_range() {
    let setup = katana();
    let a = scene(2);
    assert_eq!(a, scene(2));
    assert_ne!(a.scene, scene(3).scene);
    assert_eq!(a.label, Label::Feasible);
    assert_eq!(a.obstacles, 1);
    for (o, (lo, hi)) in a.scene.objects.iter().zip(&setup.object_range) {
        for k in 0..3 {
            assert!(o.position[k] >= lo[k] && o.position[k] <= hi[k], "{o:?}");
        }
    }
    // The obstacle blocks the GP path: the policy among the objects collides with it.
    let gp = check(setup, &a.scene, &Trajectory::from_policy(&a.free_policy)).unwrap();
    assert!(gp.collision.is_some(), "{gp:?}");
}

#[test]
fn gp_in_the_obstacle_free_scene_passes_the_check() {
    let setup = katana();
    for index in [0, 1, 4] {
        let spec = scene(index);
        let free = without_obstacles(&spec.scene);
        let v = check(setup, &free, &Trajectory::from_policy(&spec.free_policy)).unwrap();
        assert_eq!(v.failure(setup), None, "scene {index}: {v:?}");
        assert!(v.min_clearance.is_infinite());
    }
}

#[test]
fn the_check_catches_a_collision_between_samples() {
    let setup = katana();
    let spec = scene(0);
    let free = without_obstacles(&spec.scene);
    // Two samples, the base turned by 0.6 rad between them: the tool sweeps an arc whose
    // middle is far from both ends.
    let a = spec.free_policy.steps[0].mean.clone();
    let mut b = a.clone();
    b[0] += 0.6;
    let mut mid = a.clone();
    mid[0] += 0.3;
    let p = setup.robot.chain.forward(&mid).unwrap().translation.vector;
    let mut blocked = free.clone();
    blocked.obstacles.push(SceneObstacle {
        name: "between".into(),
        shape: Shape::Sphere { radius: 0.02 },
        position: [p.x, p.y, p.z],
        rotation_rpy: None,
        quaternion_xyzw: None,
    });
    let hop = Trajectory {
        times: vec![0.0, 1.0],
        q: vec![a.clone(), b.clone()],
    };
    let cc = splice_kinematics::collision::ArmCollision::from_scene(&setup.robot, &blocked, &[])
        .unwrap();
    assert!(
        cc.is_free(&a) && cc.is_free(&b),
        "the samples themselves are free"
    );
    let v = check(setup, &blocked, &hop).unwrap();
    let found = v.collision.as_deref().unwrap_or_default();
    assert!(found.contains("`between`"), "{v:?}");
    // Claimed a success: counted as a false success, the cause the collision.
    let o = outcome(setup, &blocked, &claimed_success(hop)).unwrap();
    assert!(o.false_success && o.collided && !o.success);
    assert_eq!(o.cause, Some(CauseKind::Collision));
}

#[test]
fn the_check_catches_a_lost_grasp_a_tilt_and_a_missed_target() {
    let setup = katana();
    let c = &setup.criteria;
    let spec = scene(1);
    let free = without_obstacles(&spec.scene);
    // The same trajectory with the cup 5 cm away: the hand closes on nothing.
    let mut moved = free.clone();
    moved.objects[0].position[0] += 0.05;
    let o = outcome(
        setup,
        &moved,
        &claimed_success(Trajectory::from_policy(&spec.free_policy)),
    )
    .unwrap();
    assert_eq!(o.cause, Some(CauseKind::LostGrasp), "{o:?}");
    assert!(o.false_success && !o.collided);
    assert!(o.grasp_error.unwrap() > 0.04);
    // The wrist turned by 0.2 rad during the transfer only: the cup tilts.
    let tilted = bent(setup, &spec, 3, 0.2, c.transfer);
    let o = outcome(setup, &free, &claimed_success(tilted)).unwrap();
    assert_eq!(o.cause, Some(CauseKind::Tilt), "{o:?}");
    assert!(o.max_tilt.unwrap() > c.tilt_tolerance);
    // The base turned by 0.1 rad after the carry: the cup is emptied beside the trash.
    let missed = bent(setup, &spec, 0, 0.1, (c.carry.1 + 0.05, 1.0));
    let o = outcome(setup, &free, &claimed_success(missed)).unwrap();
    assert_eq!(o.cause, Some(CauseKind::MissedTarget), "{o:?}");
    assert!(o.end_error.unwrap() > c.target_tolerance);
}

#[test]
fn the_check_refuses_nan_and_joints_out_of_limits() {
    let setup = katana();
    let spec = scene(1);
    let free = without_obstacles(&spec.scene);
    let mut nan = Trajectory::from_policy(&spec.free_policy);
    nan.q[10][2] = f64::NAN;
    let o = outcome(setup, &free, &claimed_success(nan)).unwrap();
    assert_eq!(o.cause, Some(CauseKind::InvalidTrajectory));
    let mut beyond = Trajectory::from_policy(&spec.free_policy);
    let hi = setup.robot.chain.limits()[4].hi;
    beyond.q[5][4] = hi + 0.2;
    let v = check(setup, &free, &beyond).unwrap();
    assert!(v.out_of_limits.is_some(), "{v:?}");
    // A mode that returns nothing and still claims success fails too.
    let nothing = Attempt {
        reported: Reported::Success,
        trajectory: None,
        time: Duration::ZERO,
    };
    let o = outcome(setup, &free, &nothing).unwrap();
    assert!(o.false_success);
    assert_eq!(o.cause, Some(CauseKind::InvalidTrajectory));
}

fn impossible(kind: Impossibility) -> SceneSpec {
    let index = (0..200)
        .find(|&i| scenes::label_of(i) == Label::Impossible(kind))
        .unwrap();
    scene(index)
}

#[test]
fn impossible_scenes_are_a_tenth_in_three_kinds() {
    let labels: Vec<Label> = (0..60).map(scenes::label_of).collect();
    let count = |l: Label| labels.iter().filter(|&&x| x == l).count();
    assert_eq!(count(Label::Feasible), 54);
    for kind in [
        Impossibility::GraspBlocked,
        Impossibility::TargetEnclosed,
        Impossibility::OutOfReach,
    ] {
        assert_eq!(count(Label::Impossible(kind)), 2, "{kind:?}");
    }
}

#[test]
fn a_blocked_grasp_fails_every_trajectory_that_reaches_it() {
    let setup = katana();
    let spec = impossible(Impossibility::GraspBlocked);
    // The GP path reaches the grasp pose (it did without the blocker) and so collides.
    let v = check(
        setup,
        &spec.scene,
        &Trajectory::from_policy(&spec.free_policy),
    )
    .unwrap();
    assert!(v.grasp_error <= setup.criteria.grasp_tolerance, "{v:?}");
    let found = v.collision.as_deref().unwrap_or_default();
    assert!(found.contains("grasp_blocker"), "{v:?}");
}

#[test]
fn an_enclosed_target_is_reported_infeasible_by_plan_only() {
    let setup = katana();
    let spec = impossible(Impossibility::TargetEnclosed);
    let attempt = run(&PlanOnlyMode::default(), setup, &spec.scene);
    let Reported::Infeasible(cause) = &attempt.reported else {
        panic!("{:?}", attempt.reported);
    };
    assert_eq!(cause.kind, CauseKind::BoundaryInCollision);
    assert!(cause.detail.contains("goal") && cause.detail.contains("target_enclosure"));
    assert!(attempt.trajectory.is_none());
    let o = outcome(setup, &spec.scene, &attempt).unwrap();
    assert_eq!(o.reported, ReportedKind::Infeasible);
    assert!(!o.false_success);
}

#[test]
fn an_object_out_of_reach_is_found_from_the_skill_alone() {
    let setup = katana();
    let spec = impossible(Impossibility::OutOfReach);
    let policy = setup.reproduce(&spec.scene).unwrap();
    let cause = modes::unreached_frame(&policy).unwrap();
    assert_eq!(cause.kind, CauseKind::OutOfReach);
    assert!(cause.detail.contains("`cup`"), "{}", cause.detail);
    // In reachable scenes the same test stays quiet.
    for index in [0, 1, 2] {
        assert_eq!(modes::unreached_frame(&scene(index).free_policy), None);
    }
    // And no trajectory can pass: the grasp point is beyond the arm.
    let v = check(setup, &spec.scene, &Trajectory::from_policy(&policy)).unwrap();
    assert!(v.grasp_error > 0.1, "{v:?}");
}

#[test]
fn plan_only_without_budget_reports_no_path() {
    let setup = katana();
    let spec = scene(0);
    // A ball where the straight joint-space motion from start to end puts the tool halfway.
    let steps = &spec.free_policy.steps;
    let (a, b) = (&steps[0].mean, &steps[steps.len() - 1].mean);
    let mid: Vec<f64> = a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect();
    let p = setup.robot.chain.forward(&mid).unwrap().translation.vector;
    let mut blocked = without_obstacles(&spec.scene);
    blocked.obstacles.push(SceneObstacle {
        name: "wall".into(),
        shape: Shape::Sphere { radius: 0.08 },
        position: [p.x, p.y, p.z],
        rotation_rpy: None,
        quaternion_xyzw: None,
    });
    let attempt = run(&PlanOnlyMode { iterations: 1 }, setup, &blocked);
    let Reported::Failed(cause) = &attempt.reported else {
        panic!("{:?}", attempt.reported);
    };
    assert_eq!(cause.kind, CauseKind::NoPathInBudget);
    let o = outcome(setup, &blocked, &attempt).unwrap();
    assert_eq!(o.cause, Some(CauseKind::NoPathInBudget));
    // With the default budget it goes round.
    let attempt = run(&PlanOnlyMode::default(), setup, &blocked);
    assert_eq!(attempt.reported, Reported::Success);
}

#[test]
fn plan_only_reaches_the_end_but_neither_grasps_nor_stays_upright() {
    let setup = katana();
    let spec = scene(4);
    let attempt = run(&PlanOnlyMode::default(), setup, &spec.scene);
    assert_eq!(attempt.reported, Reported::Success);
    let t = attempt.trajectory.clone().unwrap();
    assert!((t.duration() - setup.skill.duration()).abs() < 1e-9);
    let v = check(setup, &spec.scene, &t).unwrap();
    assert!(v.end_error < setup.criteria.target_tolerance, "{v:?}");
    assert!(v.grasp_error > setup.criteria.grasp_tolerance, "{v:?}");
}

#[test]
fn a_failed_reproduction_is_reported_as_such() {
    let setup = katana();
    let spec = scene(0);
    let policy = Err("no".to_owned());
    let input = SceneInput {
        setup,
        scene: &spec.scene,
        policy: &policy,
        reproduce_time: Duration::ZERO,
        seed: 1,
    };
    for mode in [&GpMode as &dyn Mode, &PlanOnlyMode::default()] {
        let a = mode.run(&input);
        let o = outcome(setup, &spec.scene, &a).unwrap();
        assert_eq!(
            o.cause,
            Some(CauseKind::ReproductionError),
            "{}",
            mode.key()
        );
        assert_eq!(o.reported, ReportedKind::Failed);
    }
}

/// A mode that reports a named segment infeasible, as the splicer does.
struct SegmentRefuser;

impl Mode for SegmentRefuser {
    fn key(&self) -> &'static str {
        "refuser"
    }

    fn run(&self, _: &SceneInput<'_>) -> Attempt {
        Attempt {
            reported: Reported::Infeasible(Cause {
                kind: CauseKind::BoundaryInCollision,
                segment: Some(2),
                detail: "segment 2 starts in collision".into(),
            }),
            trajectory: None,
            time: Duration::from_millis(1),
        }
    }
}

#[test]
fn a_small_run_tallies_rates_causes_and_segments() {
    let plan_only = PlanOnlyMode::default();
    let hybrid = HybridMode::default();
    let modes: [&dyn Mode; 4] = [&GpMode, &hybrid, &plan_only, &SegmentRefuser];
    let eval = grasp_and_empty(&config(40, 2), &modes).unwrap();
    assert_eq!((eval.scenes, eval.feasible), (40, 36));
    let gp = &eval.modes["gp"];
    // Every obstacle is on the GP path.
    assert_eq!(gp.collisions, 36);
    assert_eq!(gp.successes, 0);
    assert_eq!(gp.causes.get("collision"), Some(&36));
    assert_eq!(gp.false_success, 40, "GP-only claims every scene");
    let p = &eval.modes["plan_only"];
    assert_eq!(p.successes, 0);
    let grasp_or_tilt =
        p.causes.get("lost_grasp").unwrap_or(&0) + p.causes.get("tilt").unwrap_or(&0);
    assert!(grasp_or_tilt >= 30, "{:?}", p.causes);
    let h = &eval.modes["hybrid"];
    println!("hybrid: {h:?}");
    assert_eq!(h.infeasible_reported, 4, "every impossible scene");
    // Measured (seed 3): 35 of 36; the issue asks for 95 %. The one failure is a false
    // success: in scene 11 the held cup grazes the obstacle in the fine re-check. The splicer
    // attaches the cup where the tool is at the end of the first kept segment (step 37, 3 mm
    // into the lift) rather than at the grasp, so it plans around a cup 3 mm lower than the
    // hand holds it (reported; not this module's to fix).
    assert!(h.successes >= 33, "{h:?}");
    assert!(h.false_success <= 1, "{h:?}");
    assert!(h.collisions <= 1, "{h:?}");
    let r = &eval.modes["refuser"];
    assert_eq!(r.infeasible_reported, 4);
    assert_eq!(r.infeasible_reported_feasible, 36);
    assert_eq!(r.false_success, 0);
    assert_eq!(r.segments.get("segment 2"), Some(&36));
    assert_eq!(r.causes.get("boundary_in_collision"), Some(&36));
    assert!((r.planning_time_s.median - 0.001).abs() < 1e-9);
}

/// Demonstration seeds 2 and 8 learn Katana skills whose GP path tilts the cup about 0.054 rad
/// where the pour's kept segment begins, so the transfer cut's tolerance is widened for its end.
/// Applied to the whole cut, the widening let the planned cup tilt up to 0.068 rad in the middle
/// of the carry (task tolerance 0.053): 11 and 18 false successes in these 20 scenes (134 and
/// 178 in 200).
#[test]
fn a_tolerance_widened_for_the_cut_end_is_not_spent_on_the_carry() {
    let hybrid = HybridMode::default();
    let modes: [&dyn Mode; 1] = [&hybrid];
    for seed in [2, 8] {
        let config = EvalConfig {
            seed,
            ..config(20, 2)
        };
        let eval = grasp_and_empty(&config, &modes).unwrap();
        let h = &eval.modes["hybrid"];
        assert_eq!(h.causes.get("tilt"), None, "seed {seed}: {h:?}");
        assert!(h.false_success <= 1, "seed {seed}: {h:?}");
        assert!(h.successes >= 16, "seed {seed}: {h:?}");
    }
}

#[test]
fn the_result_does_not_depend_on_the_thread_count() {
    let plan_only = PlanOnlyMode::default();
    let hybrid = HybridMode::default();
    let modes: [&dyn Mode; 3] = [&GpMode, &hybrid, &plan_only];
    let run = |threads| {
        let mut e = grasp_and_empty(&config(6, threads), &modes).unwrap();
        for r in &mut e.records {
            for o in r.modes.values_mut() {
                o.time_s = 0.0;
            }
        }
        e.records
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn bad_settings_are_refused() {
    let modes: [&dyn Mode; 1] = [&GpMode];
    for bad in [
        EvalConfig {
            scenes: 0,
            ..config(1, 1)
        },
        EvalConfig {
            obstacles: 4,
            ..config(1, 1)
        },
        EvalConfig {
            threads: 0,
            ..config(1, 1)
        },
    ] {
        let e = grasp_and_empty(&bad, &modes).unwrap_err();
        assert!(e.to_string().contains("evaluation setting"), "{e}");
    }
}

#[test]
fn obstacles_stay_clear_of_the_objects() {
    let setup = katana();
    for index in 0..6 {
        let spec = scene(index);
        let grasp = setup.grasp_point(&spec.scene).unwrap();
        for o in spec
            .scene
            .obstacles
            .iter()
            .filter(|o| o.name.starts_with("obstacle"))
        {
            let at = Vector3::from(o.position);
            assert!((at - grasp).norm() > 0.06, "scene {index}: {o:?}");
        }
    }
}

#[test]
fn the_hybrid_mode_reports_every_impossible_scene_infeasible() {
    let setup = katana();
    for (kind, causes) in [
        (
            Impossibility::GraspBlocked,
            &[CauseKind::BoundaryInCollision, CauseKind::KeptInCollision][..],
        ),
        (
            Impossibility::TargetEnclosed,
            &[CauseKind::BoundaryInCollision, CauseKind::KeptInCollision],
        ),
        (Impossibility::OutOfReach, &[CauseKind::OutOfReach]),
    ] {
        let spec = impossible(kind);
        let attempt = run(&HybridMode::default(), setup, &spec.scene);
        let Reported::Infeasible(cause) = &attempt.reported else {
            panic!("{kind:?}: {:?}", attempt.reported);
        };
        assert!(causes.contains(&cause.kind), "{kind:?}: {cause:?}");
        assert!(attempt.trajectory.is_none());
        if kind != Impossibility::OutOfReach {
            // The splicer names the segment and what touches what.
            assert!(cause.segment.is_some(), "{cause:?}");
            assert!(cause.detail.contains("touches"), "{cause:?}");
        }
    }
}

#[test]
fn hybrid_succeeds_where_gp_collides() {
    let setup = katana();
    for index in [0, 1, 2] {
        let spec = scene(index);
        let gp = outcome(setup, &spec.scene, &run(&GpMode, setup, &spec.scene)).unwrap();
        let hybrid = run(&HybridMode::default(), setup, &spec.scene);
        let h = outcome(setup, &spec.scene, &hybrid).unwrap();
        assert!(gp.collided, "scene {index}");
        assert!(h.success, "scene {index}: {h:?}");
        assert!(h.min_clearance.unwrap() > 0.0);
    }
}

/// A tiny ball on the tool at an interior step of a kept segment that moves (the lift), clear
/// of the segment's first and last steps: the splicer finds the kept GP path blocked.
#[test]
fn a_blocked_kept_segment_is_reported() {
    use splice_hybrid::classify::SegmentKind;
    use splice_hybrid::splice::{SpliceParams, Splicer};
    use splice_kinematics::collision::ArmCollision;
    use splice_rrt::{RrtConnect, RrtConnectParams};
    let setup = katana();
    let spec = scene(1);
    let free = without_obstacles(&spec.scene);
    let mut splicer = Splicer::new(
        RrtConnect::new(RrtConnectParams::default()),
        SpliceParams::default(),
    )
    .unwrap();
    let r = splicer
        .splice(&setup.robot, &free, &spec.free_policy)
        .unwrap();
    let steps = &spec.free_policy.steps;
    let grasp_time = setup.criteria.grasp_s * setup.skill.duration();
    let q_grasp = Trajectory::from_policy(&spec.free_policy).at(grasp_time);
    let cup = evaluate::check::cup_attachment(setup, &free, &q_grasp).unwrap();
    let probe = ArmCollision::from_scene(&setup.robot, &free, &[]).unwrap();
    let mut found = None;
    'search: for seg in r.segments.iter().filter(|s| s.kind == SegmentKind::Kept) {
        let (a, b) = (seg.steps.start, seg.steps.end - 1);
        for m in a + 1..b {
            // Points of the hand's shapes and of the held cup's rim at step m.
            let tool = setup.robot.chain.forward(&steps[m].mean).unwrap();
            let rim = [(0.04, 0.0), (-0.04, 0.0), (0.0, 0.04), (0.0, -0.04)]
                .into_iter()
                .flat_map(|(x, y)| [(x, y, -0.05), (x, y, 0.05)])
                .map(|(x, y, z)| {
                    let w = tool * cup.pose * nalgebra::Point3::new(x, y, z);
                    [w.x, w.y, w.z]
                });
            let points: Vec<[f64; 3]> = probe
                .shape_positions(&steps[m].mean)
                .unwrap()
                .into_iter()
                .chain(rim)
                .collect();
            for p in points {
                let mut blocked = free.clone();
                blocked.obstacles.push(SceneObstacle {
                    name: "pebble".into(),
                    shape: Shape::Sphere { radius: 0.003 },
                    position: p,
                    rotation_rpy: None,
                    quaternion_xyzw: None,
                });
                let bare = ArmCollision::from_scene(&setup.robot, &blocked, &[]).unwrap();
                let held =
                    ArmCollision::from_scene(&setup.robot, &blocked, std::slice::from_ref(&cup))
                        .unwrap();
                // Clear of the segment's ends and of every other kept step, with and without
                // the cup (cut steps are re-planned, so their GP configurations do not matter).
                let clear = r
                    .segments
                    .iter()
                    .filter(|s| s.kind == SegmentKind::Kept)
                    .flat_map(|s| s.steps.clone())
                    .filter(|&k| k <= a || k >= b)
                    .all(|k| bare.is_free(&steps[k].mean) && held.is_free(&steps[k].mean));
                if clear && !held.is_free(&steps[m].mean) {
                    found = Some(blocked);
                    break 'search;
                }
            }
        }
    }
    let kept: Vec<_> = r
        .segments
        .iter()
        .map(|s| (s.kind, s.steps.clone()))
        .collect();
    let blocked = found.unwrap_or_else(|| panic!("no kept segment that moves: {kept:?}"));
    let attempt = run(&HybridMode::default(), setup, &blocked);
    let Reported::Infeasible(cause) = &attempt.reported else {
        panic!("{:?}", attempt.reported);
    };
    assert_eq!(cause.kind, CauseKind::KeptInCollision, "{cause:?}");
    assert!(cause.detail.contains("kept GP path collides"), "{cause:?}");
    assert_eq!(cause.segment, Some(3));
}
