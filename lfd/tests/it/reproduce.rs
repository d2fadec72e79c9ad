//! Reproduction: per-step models built from synthetic demonstrations (sample mean and variance
//! per step across demonstrations, a stand-in for the GPs) reproduced on the Katana and the
//! Panda in the demonstrated scene and in moved scenes; rotated frames, missing objects, the
//! three spaces, joint limits, the robot-free product, errors.

use nalgebra::{DMatrix, DVector, dmatrix};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_kinematics::scene::SceneObject;
use splice_kinematics::{KinError, Kinematics, Robot, Scene};
use splice_lfd::demo::{Alignment, DtwParams, Resampled, prepare};
use splice_lfd::estimates::{FramePolicy, JointPolicy, StepEstimate, StepModel};
use splice_lfd::reproduce::{Dominant, Policy, PolicyKind, Reproducer, Space};
use splice_lfd::synth::{Generated, SynthParams, Task, ViaPoint, generate_detailed};
use splice_lfd::{Gaussian, ReproduceError, product};

/// Steps of the grid in these tests.
const T: usize = 100;
/// Variance floor added to every noise term (m², rad²): (0.1 mm)², so one demonstration gives a
/// valid, very tight model.
const FLOOR: f64 = 1e-8;

fn robots() -> [(Robot, SynthParams); 2] {
    [
        (Robot::katana(), SynthParams::katana(Task::GraspAndEmpty)),
        (Robot::panda(), SynthParams::panda(Task::GraspAndEmpty)),
    ]
}

fn fk(robot: &Robot, q: &[f64]) -> DVector<f64> {
    let p = robot.chain.forward(q).unwrap();
    DVector::from_column_slice(p.translation.vector.as_slice())
}

fn q_at(d: &Resampled, k: usize) -> Vec<f64> {
    d.channels.iter().map(|c| c[k]).collect()
}

/// Per-coordinate sample mean and variance (n − 1; 0 for one sample) → a step estimate with
/// latent variance var/n and noise var + FLOOR.
fn estimate(samples: &[Vec<f64>]) -> StepEstimate {
    let n = samples.len() as f64;
    let dim = samples[0].len();
    let mean: Vec<f64> = (0..dim)
        .map(|i| samples.iter().map(|s| s[i]).sum::<f64>() / n)
        .collect();
    let var: Vec<f64> = (0..dim)
        .map(|i| {
            if samples.len() < 2 {
                0.0
            } else {
                samples
                    .iter()
                    .map(|s| (s[i] - mean[i]).powi(2))
                    .sum::<f64>()
                    / (n - 1.0)
            }
        })
        .collect();
    StepEstimate::new(
        mean,
        var.iter().map(|v| v / n).collect(),
        var.iter().map(|v| v + FLOOR).collect(),
    )
}

/// The sample-statistics model of a set of demonstrations (DTW-aligned to the first).
fn model_of(robot: &Robot, demos: &[Generated]) -> (StepModel, Vec<Resampled>) {
    let raw: Vec<_> = demos.iter().map(|g| g.demonstration.clone()).collect();
    let alignment = if raw.len() > 1 {
        Alignment::Dtw(DtwParams::default())
    } else {
        Alignment::None
    };
    let set = prepare(&raw, T, &alignment).unwrap().demos;
    let names: Vec<String> = set[0].objects.iter().map(|o| o.name.clone()).collect();
    let frames = names
        .iter()
        .map(|name| FramePolicy {
            object: name.clone(),
            steps: (0..T)
                .map(|k| {
                    let rel: Vec<Vec<f64>> = set
                        .iter()
                        .map(|d| {
                            let o = d.objects.iter().find(|o| &o.name == name).unwrap();
                            let x = fk(robot, &q_at(d, k));
                            (0..3).map(|i| x[i] - o.position[i]).collect()
                        })
                        .collect();
                    estimate(&rel)
                })
                .collect(),
        })
        .collect();
    let joint = JointPolicy {
        steps: (0..T)
            .map(|k| estimate(&set.iter().map(|d| q_at(d, k)).collect::<Vec<_>>()))
            .collect(),
    };
    let duration = set.iter().map(|d| d.duration).sum::<f64>() / set.len() as f64;
    let model = StepModel::new(set[0].s.clone(), duration, frames, Some(joint)).unwrap();
    (model, set)
}

fn scene_of(objects: &[SceneObject]) -> Scene {
    Scene {
        objects: objects.to_vec(),
        ..Scene::default()
    }
}

fn max_tracking_error(robot: &Robot, policy: &Policy, demo: &Resampled) -> f64 {
    (0..T)
        .map(|k| {
            let want = fk(robot, &q_at(demo, k));
            (DVector::from_column_slice(&policy.steps[k].position) - want).norm()
        })
        .fold(0.0, f64::max)
}

#[test]
fn one_demonstration_is_followed_in_its_own_scene() {
    for (robot, params) in robots() {
        let demos = generate_detailed(&robot, &params, 1, 5).unwrap();
        let (model, set) = model_of(&robot, &demos);
        let rep = Reproducer::new(model);
        let scene = scene_of(&set[0].objects);
        for space in [Space::Both, Space::Task, Space::Joint] {
            let policy = rep
                .reproduce(&robot.chain, &scene, &q_at(&set[0], 0), space)
                .unwrap();
            let err = max_tracking_error(&robot, &policy, &set[0]);
            eprintln!(
                "{} {space:?}: max end-effector error {err:.2e} m",
                robot.name
            );
            assert!(err < 0.01, "{} {space:?}: {err}", robot.name);
            assert!(policy.skipped.is_empty() && policy.clamps.is_empty());
            assert_eq!(policy.kind, PolicyKind::Robot);
            assert_eq!(policy.steps.len(), T);
            assert!((policy.steps[T - 1].time - set[0].duration).abs() < 1e-12);
        }
    }
}

#[test]
fn re_linearising_removes_the_linearisation_error() {
    for (robot, params) in robots() {
        let demos = generate_detailed(&robot, &params, 1, 5).unwrap();
        let (model, set) = model_of(&robot, &demos);
        let scene = scene_of(&set[0].objects);
        for space in [Space::Both, Space::Task] {
            let run = |iterations: usize| {
                let policy = Reproducer::new(model.clone())
                    .with_iterations(iterations)
                    .reproduce(&robot.chain, &scene, &q_at(&set[0], 0), space)
                    .unwrap();
                max_tracking_error(&robot, &policy, &set[0])
            };
            let (one, three) = (run(1), run(3));
            eprintln!(
                "{} {space:?}: 1 iteration {one:.2e} m, 3 iterations {three:.2e} m",
                robot.name
            );
            assert!(three < 1e-3 && three < one / 3.0, "{one} → {three}");
        }
    }
}

/// The time of the middle of the grasp rest, normalised to the reference demonstration.
fn grasp_step(g: &Generated) -> usize {
    let p = g.plan.point(ViaPoint::Grasp).unwrap();
    let t0 = g.demonstration.times()[0];
    let s = (0.5 * (p.arrive + p.leave) - t0) / g.demonstration.duration();
    (s * (T - 1) as f64).round() as usize
}

#[test]
fn moved_objects_are_grasped_and_emptied_over_several_scenes() {
    let mut worst_grasp = 0.0_f64;
    let mut worst_end = 0.0_f64;
    for (robot, params) in robots() {
        for seed in [1_u64, 2, 3] {
            let demos = generate_detailed(&robot, &params, 4, seed).unwrap();
            let (model, set) = model_of(&robot, &demos);
            let k_grasp = grasp_step(&demos[0]);
            let rep = Reproducer::new(model);
            // New object positions anywhere inside the box the demonstrations spanned.
            let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
            let moved: Vec<SceneObject> = ["cup", "trash"]
                .iter()
                .map(|name| {
                    let p: Vec<[f64; 3]> = set
                        .iter()
                        .map(|d| {
                            let o = d.objects.iter().find(|o| o.name == *name).unwrap();
                            [o.position[0], o.position[1], o.position[2]]
                        })
                        .collect();
                    let pos: Vec<f64> = (0..3)
                        .map(|i| {
                            let lo = p.iter().map(|v| v[i]).fold(f64::INFINITY, f64::min);
                            let hi = p.iter().map(|v| v[i]).fold(f64::NEG_INFINITY, f64::max);
                            if hi > lo {
                                rng.random_range(lo..hi)
                            } else {
                                lo
                            }
                        })
                        .collect();
                    SceneObject::at(name, &pos)
                })
                .collect();
            let scene = scene_of(&moved);
            let policy = rep
                .reproduce(&robot.chain, &scene, &params.embodiment.start, Space::Both)
                .unwrap();
            let cup = DVector::from_column_slice(&moved[0].position);
            let trash = DVector::from_column_slice(&moved[1].position);
            let grasp_want = cup + DVector::from_column_slice(&params.geometry.grasp_offset);
            let end_want = trash + DVector::from_column_slice(&params.geometry.release_offset);
            let at = |k: usize| DVector::from_column_slice(&policy.steps[k].position);
            let grasp_err = (at(k_grasp) - grasp_want).norm();
            let end_err = (at(T - 1) - end_want).norm();
            eprintln!(
                "{} seed {seed}: grasp error {grasp_err:.4} m (step {k_grasp}), end error {end_err:.4} m",
                robot.name
            );
            worst_grasp = worst_grasp.max(grasp_err);
            worst_end = worst_end.max(end_err);
            assert!(
                grasp_err < 0.01,
                "{} seed {seed}: grasp {grasp_err}",
                robot.name
            );
            assert!(end_err < 0.02, "{} seed {seed}: end {end_err}", robot.name);
            // The demonstrations agree relative to the cup at the grasp and relative to the
            // trash at the end: those frames have the smaller spread there (total variance;
            // the precision trace is no test of this, as both frames are tight in z, the
            // height the objects never change).
            let spread = |k: usize, f: usize| policy.steps[k].frames[f].cov.trace();
            assert!(spread(k_grasp, 0) * 10.0 < spread(k_grasp, 1));
            assert!(spread(T - 1, 1) * 10.0 < spread(T - 1, 0));
            // The joint policy alone replays the average demonstration and misses the moved cup
            // by more: the frames are what generalises.
            let joint_only = rep
                .reproduce(&robot.chain, &scene, &params.embodiment.start, Space::Joint)
                .unwrap();
            let cup_again = DVector::from_column_slice(&moved[0].position)
                + DVector::from_column_slice(&params.geometry.grasp_offset);
            let joint_err = (DVector::from_column_slice(&joint_only.steps[k_grasp].position)
                - cup_again)
                .norm();
            eprintln!(
                "{} seed {seed}: joint-only grasp error {joint_err:.4} m",
                robot.name
            );
            assert!(joint_err > 2.0 * grasp_err, "{joint_err} vs {grasp_err}");
            // Joint limits hold at every step.
            for s in &policy.steps {
                robot.chain.check_limits(&s.mean).unwrap();
            }
        }
    }
    eprintln!("worst grasp error {worst_grasp:.4} m, worst end error {worst_end:.4} m");
}

#[test]
fn missing_object_is_skipped_and_reported() {
    let (robot, params) = robots().into_iter().next().unwrap();
    let demos = generate_detailed(&robot, &params, 2, 9).unwrap();
    let (model, set) = model_of(&robot, &demos);
    let rep = Reproducer::new(model);
    let cup_only = scene_of(&[
        set[0].objects[0].clone(),
        SceneObject::at("vase", &[0.3, 0.0, 0.0]), // unknown to the skill: ignored
    ]);
    let start = q_at(&set[0], 0);
    let policy = rep
        .reproduce(&robot.chain, &cup_only, &start, Space::Both)
        .unwrap();
    assert_eq!(policy.skipped, vec!["trash".to_owned()]);
    assert!(
        policy
            .steps
            .iter()
            .all(|s| s.frames.len() == 1 && s.frames[0].object == "cup")
    );
    let none = scene_of(&[]);
    assert_eq!(
        rep.reproduce(&robot.chain, &none, &start, Space::Task)
            .unwrap_err(),
        ReproduceError::NoFramesLeft {
            skipped: vec!["cup".into(), "trash".into()]
        }
    );
    // Joint space needs no frame.
    let joint_only = rep
        .reproduce(&robot.chain, &none, &start, Space::Joint)
        .unwrap();
    assert_eq!(joint_only.skipped.len(), 2);
    assert!(
        joint_only
            .steps
            .iter()
            .all(|s| s.dominant == Dominant::Joint)
    );
}

/// A joint-only model that drives joint 0 linearly from `a` to `b` (others fixed at `rest`).
fn ramp_model(rest: &[f64], a: f64, b: f64) -> StepModel {
    let s = splice_lfd::demo::resample::grid(20).unwrap();
    let n = rest.len();
    let steps = s
        .iter()
        .map(|&u| {
            let mut q = rest.to_vec();
            q[0] = a + u * (b - a);
            StepEstimate::new(q, vec![1e-6; n], vec![1e-4; n])
        })
        .collect();
    StepModel::new(s, 4.0, vec![], Some(JointPolicy { steps })).unwrap()
}

#[test]
fn joint_limits_are_respected_and_clamps_reported() {
    let robot = Robot::katana();
    let start = [0.0, 1.6, -1.2, 0.4, 0.0];
    let hi = robot.chain.limits()[0].hi;
    let model = ramp_model(&start, 0.0, hi + 1.0);
    let policy = Reproducer::new(model.clone())
        .reproduce(&robot.chain, &Scene::default(), &start, Space::Joint)
        .unwrap();
    assert!(policy.steps.iter().all(|s| s.mean[0] <= hi));
    assert!(!policy.clamps.is_empty());
    assert!(
        policy
            .clamps
            .iter()
            .all(|c| c.joint == 0 && c.limit.to_bits() == hi.to_bits() && c.wanted > hi)
    );
    // Exactly the steps whose target lies beyond the limit are clamped.
    let beyond: Vec<usize> = (1..model.steps())
        .filter(|&k| model.s()[k] * (hi + 1.0) > hi)
        .collect();
    let clamped: Vec<usize> = policy.clamps.iter().map(|c| c.step).collect();
    assert_eq!(clamped, beyond);
    // Re-linearising clamps at every iteration but reports each step and joint once.
    let iterated = Reproducer::new(model.clone())
        .with_iterations(3)
        .reproduce(&robot.chain, &Scene::default(), &start, Space::Joint)
        .unwrap();
    let steps: Vec<usize> = iterated.clamps.iter().map(|c| c.step).collect();
    assert_eq!(steps, beyond);
    assert!(iterated.steps.iter().all(|s| s.mean[0] <= hi));
    assert_eq!(policy.steps.last().unwrap().mean[0].to_bits(), hi.to_bits());
}

#[test]
fn rotated_object_turns_the_estimate() {
    // Robot-free, 3-D: the frame says "1 along the object's x", variances 1, 4, 9.
    let e = StepEstimate::new(vec![1.0, 0.0, 0.0], vec![0.0; 3], vec![1.0, 4.0, 9.0]);
    let model = StepModel::new(
        vec![0.0, 1.0],
        1.0,
        vec![FramePolicy {
            object: "box".into(),
            steps: vec![e.clone(), e],
        }],
        None,
    )
    .unwrap();
    let mut o = SceneObject::at("box", &[0.5, 0.5, 0.0]);
    o.rotation_rpy = Some([0.0, 0.0, std::f64::consts::FRAC_PI_2]); // yaw 90°: x → y
    let policy = Reproducer::new(model)
        .reproduce_free(&scene_of(&[o]), Space::Task)
        .unwrap();
    let step = &policy.steps[1];
    let want = [0.5, 1.5, 0.0];
    for (got, want) in step.mean.iter().zip(want) {
        assert!((got - want).abs() < 1e-12, "{:?}", step.mean);
    }
    let cov_want = DMatrix::from_diagonal(&DVector::from_column_slice(&[4.0, 1.0, 9.0]));
    assert!((&step.cov - cov_want).norm() < 1e-12, "{}", step.cov);
    // The frame's own (object-frame) noise term is reported unrotated.
    assert_eq!(step.frames[0].noise_var, vec![1.0, 4.0, 9.0]);
}

#[test]
fn rotated_object_turns_the_robot_target() {
    // A one-demonstration Katana model whose cup frame is used with the cup turned 90° about z
    // and the same position: the grasp target turns with it, so the reproduction differs from
    // the unturned one exactly where the cup-relative offset has an x or y component.
    let robot = Robot::katana();
    let params = SynthParams::katana(Task::GraspAndEmpty);
    let demos = generate_detailed(&robot, &params, 1, 4).unwrap();
    let (model, set) = model_of(&robot, &demos);
    let rep = Reproducer::new(model.clone());
    let mut cup = set[0].objects[0].clone();
    cup.rotation_rpy = Some([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    let policy = rep
        .reproduce(
            &robot.chain,
            &scene_of(&[cup.clone()]),
            &q_at(&set[0], 0),
            Space::Task,
        )
        .unwrap();
    for (k, step) in policy.steps.iter().enumerate() {
        let rel = &model.frames()[0].steps[k].mean;
        let want = [
            cup.position[0] - rel[1],
            cup.position[1] + rel[0],
            cup.position[2] + rel[2],
        ];
        for (got, want) in step.frames[0].mean.iter().zip(want) {
            assert!((got - want).abs() < 1e-12);
        }
    }
}

#[test]
fn task_only_works_on_the_redundant_panda() {
    let robot = Robot::panda();
    let params = SynthParams::panda(Task::GraspAndEmpty);
    let demos = generate_detailed(&robot, &params, 1, 8).unwrap();
    let (model, set) = model_of(&robot, &demos);
    // Without a joint policy: the frames alone, with the documented wide prior.
    let frames_only = StepModel::new(
        model.s().to_vec(),
        model.duration(),
        model.frames().to_vec(),
        None,
    )
    .unwrap();
    let policy = Reproducer::new(frames_only.clone())
        .reproduce(
            &robot.chain,
            &scene_of(&set[0].objects),
            &q_at(&set[0], 0),
            Space::Task,
        )
        .unwrap();
    let err = max_tracking_error(&robot, &policy, &set[0]);
    eprintln!("panda task-only: max end-effector error {err:.2e} m");
    assert!(err < 0.01, "{err}");
    // The fused covariance is positive definite: the prior makes the null space finite.
    assert!(policy.steps.iter().all(|s| s.var.iter().all(|&v| v > 0.0)));
    assert_eq!(
        Reproducer::new(frames_only)
            .reproduce(
                &robot.chain,
                &Scene::default(),
                &q_at(&set[0], 0),
                Space::Both
            )
            .unwrap_err(),
        ReproduceError::NoJointPolicy { space: Space::Both }
    );
}

fn two_frame_model(c1: DMatrix<f64>, c2: DMatrix<f64>) -> StepModel {
    let frame = |object: &str, mean: Vec<f64>, cov: &DMatrix<f64>| FramePolicy {
        object: object.into(),
        steps: vec![StepEstimate::new(mean, vec![0.0; 2], vec![1.0; 2]).with_cov(cov.clone()); 3],
    };
    StepModel::new(
        vec![0.0, 0.5, 1.0],
        3.0,
        vec![
            frame("a", vec![1.0, 2.0], &c1),
            frame("b", vec![-1.0, 0.5], &c2),
        ],
        None,
    )
    .unwrap()
}

#[test]
fn robot_free_product_equals_the_closed_form() {
    let c1 = dmatrix![1.0, 0.3; 0.3, 0.5];
    let c2 = dmatrix![2.0, -0.4; -0.4, 1.0];
    let model = two_frame_model(c1.clone(), c2.clone());
    let scene = scene_of(&[
        SceneObject::at("a", &[0.2, 0.1]),
        SceneObject::at("b", &[3.0, -1.0]),
    ]);
    let policy = Reproducer::new(model)
        .reproduce_free(&scene, Space::Task)
        .unwrap();
    let m1 = DVector::from_column_slice(&[1.2, 2.1]);
    let m2 = DVector::from_column_slice(&[2.0, -0.5]);
    let (p1, p2) = (c1.try_inverse().unwrap(), c2.try_inverse().unwrap());
    let cov = (&p1 + &p2).try_inverse().unwrap();
    let mean = &cov * (&p1 * m1 + &p2 * m2);
    for s in &policy.steps {
        assert!((DVector::from_column_slice(&s.mean) - &mean).norm() < 1e-12);
        assert!((&s.cov - &cov).norm() < 1e-12);
        assert_eq!(s.position, s.mean);
    }
    assert_eq!(policy.kind, PolicyKind::RobotFree);
    assert!((policy.steps[1].time - 1.5).abs() < 1e-15);
    // Frame a's precision trace is the larger one.
    assert_eq!(policy.steps[0].dominant, Dominant::Frame("a".into()));
}

#[test]
fn errors_name_what_is_wrong() {
    let katana = Robot::katana();
    let start = [0.0, 1.6, -1.2, 0.4, 0.0];
    let model = ramp_model(&start, 0.0, 0.1);
    let rep = Reproducer::new(model);
    let scene = Scene::default();
    // NaN start.
    let mut nan = start;
    nan[2] = f64::NAN;
    assert!(matches!(
        rep.reproduce(&katana.chain, &scene, &nan, Space::Joint),
        Err(ReproduceError::Start {
            source: KinError::NonFinite { index: 2, .. }
        })
    ));
    // Start outside the limits.
    let mut out = start;
    out[1] = 3.0;
    assert!(matches!(
        rep.reproduce(&katana.chain, &scene, &out, Space::Joint),
        Err(ReproduceError::Start {
            source: KinError::OutOfLimits { joint: 1, .. }
        })
    ));
    // Wrong number of start values.
    assert!(matches!(
        rep.reproduce(&katana.chain, &scene, &start[..4], Space::Joint),
        Err(ReproduceError::Start {
            source: KinError::DofMismatch {
                expected: 5,
                got: 4
            }
        })
    ));
    // A 5-joint policy on the 7-joint Panda.
    let panda = Robot::panda();
    let ready = splice_kinematics::robot::PANDA_READY;
    assert!(matches!(
        rep.reproduce(&panda.chain, &scene, &ready, Space::Joint),
        Err(ReproduceError::Dimension {
            part: "joints",
            expected: 7,
            got: 5,
            ..
        })
    ));
    // 2-D frames on a robot.
    let planar = two_frame_model(DMatrix::identity(2, 2), DMatrix::identity(2, 2));
    assert!(matches!(
        Reproducer::new(planar.clone()).reproduce(&katana.chain, &scene, &start, Space::Task),
        Err(ReproduceError::Dimension {
            expected: 3,
            got: 2,
            ..
        })
    ));
    // A scene object of the wrong dimension.
    let scene3 = scene_of(&[SceneObject::at("a", &[0.0, 0.0, 0.0])]);
    assert_eq!(
        Reproducer::new(planar.clone())
            .reproduce_free(&scene3, Space::Task)
            .unwrap_err(),
        ReproduceError::ObjectDimension {
            object: "a".into(),
            expected: 2,
            got: 3
        }
    );
    // No frames left.
    assert!(matches!(
        Reproducer::new(planar).reproduce_free(&scene, Space::Task),
        Err(ReproduceError::NoFramesLeft { .. })
    ));
    // A full covariance that is not positive definite is caught by the product, naming the step
    // and the frame.
    let bad = two_frame_model(dmatrix![1.0, 2.0; 2.0, 1.0], DMatrix::identity(2, 2));
    let both = scene_of(&[
        SceneObject::at("a", &[0.0, 0.0]),
        SceneObject::at("b", &[0.0, 0.0]),
    ]);
    assert!(matches!(
        Reproducer::new(bad).reproduce_free(&both, Space::Task),
        Err(ReproduceError::Fusion { step: 0, ref estimate, .. }) if estimate == "a"
    ));
}

#[test]
fn model_errors_name_frame_step_and_part() {
    let good = StepEstimate::new(vec![0.0, 0.0], vec![0.1; 2], vec![0.1; 2]);
    let frame = |steps: Vec<StepEstimate>| FramePolicy {
        object: "cup".into(),
        steps,
    };
    let s = vec![0.0, 0.5, 1.0];
    let mk = |steps| StepModel::new(s.clone(), 1.0, vec![frame(steps)], None);
    let short = StepEstimate::new(vec![0.0], vec![0.1], vec![0.1]);
    assert_eq!(
        mk(vec![good.clone(), short, good.clone()]).unwrap_err(),
        ReproduceError::Dimension {
            frame: "cup".into(),
            step: 1,
            part: "mean",
            expected: 2,
            got: 1
        }
    );
    let mut nan = good.clone();
    nan.noise_var[1] = f64::NAN;
    assert!(matches!(
        mk(vec![good.clone(), good.clone(), nan]).unwrap_err(),
        ReproduceError::NonFinite {
            step: 2,
            part: "noise_var",
            index: 1,
            ..
        }
    ));
    let zero = StepEstimate::new(vec![0.0, 0.0], vec![0.0; 2], vec![0.0; 2]);
    assert!(matches!(
        mk(vec![zero, good.clone(), good.clone()]).unwrap_err(),
        ReproduceError::BadVariance {
            step: 0,
            index: 0,
            ..
        }
    ));
    assert_eq!(
        mk(vec![good.clone(), good.clone()]).unwrap_err(),
        ReproduceError::StepCount {
            frame: "cup".into(),
            expected: 3,
            got: 2
        }
    );
    assert!(matches!(
        StepModel::new(
            vec![0.0, 0.7, 0.5],
            1.0,
            vec![frame(vec![good.clone(); 3])],
            None
        ),
        Err(ReproduceError::BadGrid { step: 2, .. })
    ));
    assert!(matches!(
        StepModel::new(s.clone(), 0.0, vec![frame(vec![good.clone(); 3])], None),
        Err(ReproduceError::BadDuration { .. })
    ));
    assert_eq!(
        StepModel::new(s.clone(), 1.0, vec![], None).unwrap_err(),
        ReproduceError::NoEstimates
    );
    assert_eq!(
        StepModel::new(
            s,
            1.0,
            vec![frame(vec![good.clone(); 3]), frame(vec![good; 3])],
            None
        )
        .unwrap_err(),
        ReproduceError::DuplicateFrame {
            object: "cup".into()
        }
    );
}

proptest! {
    /// Moving every object by d moves the robot-free product by d and leaves its covariance:
    /// the frames are translation-equivariant.
    #[test]
    fn robot_free_product_is_translation_equivariant(
        d in prop::array::uniform2(-5.0f64..5.0),
        va in 0.1f64..3.0, vb in 0.1f64..3.0,
    ) {
        let model = two_frame_model(DMatrix::identity(2, 2) * va, DMatrix::identity(2, 2) * vb);
        let rep = Reproducer::new(model);
        let place = |shift: [f64; 2]| scene_of(&[
            SceneObject::at("a", &[0.2 + shift[0], 0.1 + shift[1]]),
            SceneObject::at("b", &[3.0 + shift[0], -1.0 + shift[1]]),
        ]);
        let p0 = rep.reproduce_free(&place([0.0, 0.0]), Space::Task).unwrap();
        let p1 = rep.reproduce_free(&place(d), Space::Task).unwrap();
        for (a, b) in p0.steps.iter().zip(&p1.steps) {
            for ((bi, ai), di) in b.mean.iter().zip(&a.mean).zip(d) {
                prop_assert!((bi - ai - di).abs() < 1e-9);
            }
            prop_assert!((&a.cov - &b.cov).norm() < 1e-12);
        }
        // And it equals the crate's product of the two world estimates.
        let want = product(&[
            Gaussian::new(DVector::from_column_slice(&[1.2 + d[0], 2.1 + d[1]]), DMatrix::identity(2, 2) * va),
            Gaussian::new(DVector::from_column_slice(&[2.0 + d[0], -0.5 + d[1]]), DMatrix::identity(2, 2) * vb),
        ]).unwrap();
        prop_assert!((DVector::from_column_slice(&p1.steps[0].mean) - want.mean).norm() < 1e-9);
    }
}
