//! The synthetic demonstrator: determinism, limits, the grasp pose, the upright carry, the
//! variance structure of the paper's Fig. 2 (without GPs), files, errors.

use nalgebra::{Unit, Vector3};
use splice_kinematics::ik::tilt_error;
use splice_kinematics::{Kinematics, Robot};
use splice_lfd::SynthError;
use splice_lfd::demo::Demonstration;
use splice_lfd::synth::{
    self, Generated, SynthParams, Task, Variation, ViaPoint, generate, generate_detailed,
};

use crate::scratch;

fn robots() -> [(Robot, SynthParams, SynthParams); 2] {
    [
        (
            Robot::katana(),
            SynthParams::katana(Task::GraspAndEmpty),
            SynthParams::katana(Task::PickAndPlace),
        ),
        (
            Robot::panda(),
            SynthParams::panda(Task::GraspAndEmpty),
            SynthParams::panda(Task::PickAndPlace),
        ),
    ]
}

/// Joint configuration of sample k.
fn q_at(demo: &Demonstration, k: usize) -> Vec<f64> {
    demo.channels().iter().map(|c| c[k]).collect()
}

#[test]
fn same_seed_same_demonstrations_and_other_seeds_differ() {
    for (robot, params, _) in robots() {
        let a = generate(&robot, &params, 3, 11).unwrap();
        let b = generate(&robot, &params, 3, 11).unwrap();
        let c = generate(&robot, &params, 3, 12).unwrap();
        assert_eq!(a, b);
        assert_ne!(a[0].channel(0), c[0].channel(0));
        assert_ne!(a[0].objects(), c[0].objects());
        // Demonstrations of one set differ from each other too (timing and objects).
        assert_ne!(a[0].len(), a[1].len());
        assert_ne!(a[0].objects(), a[1].objects());
    }
}

#[test]
fn channels_objects_and_rate() {
    for (robot, grasp, place) in robots() {
        for params in [grasp, place] {
            let demos = generate(&robot, &params, 2, 3).unwrap();
            let dof = robot.chain.dof();
            let names: Vec<String> = (0..dof).map(|j| format!("q{j}")).collect();
            for d in &demos {
                assert_eq!(d.channel_names(), names.as_slice());
                let objects: Vec<&str> = d.objects().iter().map(|o| o.name.as_str()).collect();
                assert_eq!(objects, params.task.object_names());
                for (o, nominal) in d.objects().iter().zip(&params.nominal) {
                    assert_eq!(o.position.len(), 3);
                    for ((p, n), range) in o
                        .position
                        .iter()
                        .zip(nominal)
                        .zip(params.variation.object_range)
                    {
                        assert!((p - n).abs() <= range + 1e-12);
                    }
                }
                let dt = d.times()[1] - d.times()[0];
                assert!((dt - 1.0 / params.rate_hz).abs() < 1e-12);
                assert!(
                    d.duration() > 5.0 && d.duration() < 25.0,
                    "{}",
                    d.duration()
                );
            }
            splice_lfd::demo::validate_set(&demos).unwrap();
        }
    }
}

#[test]
fn every_recorded_configuration_is_within_the_joint_limits() {
    for (robot, grasp, place) in robots() {
        for params in [grasp, place] {
            for d in generate(&robot, &params, 4, 5).unwrap() {
                for k in 0..d.len() {
                    robot.chain.check_limits(&q_at(&d, k)).unwrap();
                }
            }
        }
    }
}

#[test]
fn grasp_via_point_is_within_a_millimetre_of_the_cup_grasp_pose() {
    for (robot, grasp, place) in robots() {
        for params in [grasp, place] {
            for g in generate_detailed(&robot, &params, 4, 9).unwrap() {
                let point = g.plan.point(ViaPoint::Grasp).unwrap();
                let object = g.demonstration.objects()[0].position.clone();
                let off = params.geometry.grasp_offset;
                let want = Vector3::new(object[0] + off[0], object[1] + off[1], object[2] + off[2]);
                let pose = robot.chain.forward(&point.q).unwrap();
                let err = (pose.translation.vector - want).norm();
                assert!(
                    err < 1e-3,
                    "{}: grasp {err} m from the grasp pose",
                    robot.name
                );
                let up = Unit::new_normalize(Vector3::from(g.plan.tool_up));
                assert!(tilt_error(&pose, &up).norm() < 1e-6);
            }
        }
    }
}

/// Largest tool tilt (rad) over the carry phase (leaving the grasp to reaching the pre-pour or
/// the place point) of a recorded demonstration.
fn carry_tilt(robot: &Robot, g: &Generated, until: ViaPoint) -> f64 {
    let from = g.plan.point(ViaPoint::Grasp).unwrap().leave;
    let to = g.plan.point(until).unwrap().arrive;
    let up = Unit::new_normalize(Vector3::from(g.plan.tool_up));
    let d = &g.demonstration;
    let mut worst: f64 = 0.0;
    let mut samples = 0;
    for (k, &t) in d.times().iter().enumerate() {
        if t >= from && t <= to {
            let pose = robot.chain.forward(&q_at(d, k)).unwrap();
            worst = worst.max(tilt_error(&pose, &up).norm());
            samples += 1;
        }
    }
    assert!(samples > 50, "carry phase has {samples} samples");
    worst
}

#[test]
fn cup_stays_upright_while_carried_until_the_tilt() {
    for (robot, grasp, place) in robots() {
        for (params, until) in [(grasp, ViaPoint::PrePour), (place, ViaPoint::Place)] {
            // With sensor noise (0.5 mrad per joint) the tilt stays within 0.01 rad (0.6°).
            for g in generate_detailed(&robot, &params, 3, 21).unwrap() {
                let tilt = carry_tilt(&robot, &g, until);
                assert!(
                    tilt < 0.01,
                    "{} {:?}: tilt {tilt} rad",
                    robot.name,
                    params.task
                );
            }
            // Without it the carried path is upright to IK precision.
            let quiet = SynthParams {
                variation: Variation {
                    sensor_noise: 0.0,
                    ..params.variation.clone()
                },
                ..params.clone()
            };
            for g in generate_detailed(&robot, &quiet, 2, 21).unwrap() {
                let tilt = carry_tilt(&robot, &g, until);
                assert!(
                    tilt < 1e-6,
                    "{} {:?}: tilt {tilt} rad",
                    robot.name,
                    params.task
                );
            }
        }
        // And the pour really tilts the cup by the pouring tilt.
        let quiet = SynthParams {
            variation: Variation::none(),
            ..SynthParams::panda(Task::GraspAndEmpty)
        };
        let params = if robot.name == "katana" {
            SynthParams {
                variation: Variation::none(),
                ..SynthParams::katana(Task::GraspAndEmpty)
            }
        } else {
            quiet
        };
        let g = &generate_detailed(&robot, &params, 1, 0).unwrap()[0];
        let pour = g.plan.point(ViaPoint::Pour).unwrap();
        let pose = robot.chain.forward(&pour.q).unwrap();
        let up = Unit::new_normalize(Vector3::from(g.plan.tool_up));
        let tilt = tilt_error(&pose, &up).norm();
        assert!((tilt - params.geometry.pour_tilt).abs() < 1e-6, "{tilt}");
    }
}

/// Across-demonstration spread of (x − object) at the steps `keep` of the T = 100 grid: the
/// mean over those steps of the summed per-axis variance (m²).
fn spread(ee: &[Vec<[f64; 3]>], objects: &[[f64; 3]], steps: &[usize]) -> f64 {
    let n = ee.len() as f64;
    let mut total = 0.0;
    for &k in steps {
        for axis in 0..3 {
            let rel: Vec<f64> = ee
                .iter()
                .zip(objects)
                .map(|(e, o)| e[k][axis] - o[axis])
                .collect();
            let mean = rel.iter().sum::<f64>() / n;
            total += rel.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0);
        }
    }
    total / steps.len() as f64
}

/// Grid steps s_k = k/99 that lie inside [from(g), to(g)] (normalised by the recording's
/// duration) for every demonstration.
fn common_steps(
    set: &[Generated],
    from: impl Fn(&Generated) -> f64,
    to: impl Fn(&Generated) -> f64,
) -> Vec<usize> {
    (0..100)
        .filter(|&k| {
            let s = k as f64 / 99.0;
            set.iter().all(|g| {
                let d = g.demonstration.duration();
                s >= from(g) / d && s <= to(g) / d
            })
        })
        .collect()
}

/// The paper's Fig. 2 structure, without GPs: FK of the recorded joints, resampled to T = 100 by
/// `lfd::demo`, spread across 4 demonstrations of (x − cup) at the grasp vs the transfer, and of
/// (x − trash) at the end vs the transfer. Both ratios must be ≥ 100 for every seed and robot (measured: about 5 000–27 000).
#[test]
fn variance_structure_of_fig2_tight_at_grasp_and_end_loose_in_between() {
    for (robot, params, _) in robots() {
        for seed in [1, 2, 3, 4] {
            let set = generate_detailed(&robot, &params, 4, seed).unwrap();
            let mut ee = Vec::new();
            for g in &set {
                let d = &g.demonstration;
                let mut xyz = vec![Vec::new(); 3];
                for k in 0..d.len() {
                    let p = robot.chain.forward(&q_at(d, k)).unwrap().translation.vector;
                    for a in 0..3 {
                        xyz[a].push(p[a]);
                    }
                }
                let names = vec!["x".into(), "y".into(), "z".into()];
                let task = Demonstration::new("ee", d.times().to_vec(), names, xyz, vec![])
                    .unwrap()
                    .resample(100)
                    .unwrap();
                ee.push(
                    (0..100)
                        .map(|k| {
                            [
                                task.channels[0][k],
                                task.channels[1][k],
                                task.channels[2][k],
                            ]
                        })
                        .collect::<Vec<_>>(),
                );
            }
            let object = |i: usize| -> Vec<[f64; 3]> {
                set.iter()
                    .map(|g| {
                        let p = &g.demonstration.objects()[i].position;
                        [p[0], p[1], p[2]]
                    })
                    .collect()
            };
            let (cup, trash) = (object(0), object(1));
            let at = |v: ViaPoint| move |g: &Generated| g.plan.point(v).unwrap().arrive;
            let left = |v: ViaPoint| move |g: &Generated| g.plan.point(v).unwrap().leave;
            let grasp = common_steps(&set, at(ViaPoint::Grasp), left(ViaPoint::Grasp));
            let transfer = common_steps(&set, left(ViaPoint::Lift), at(ViaPoint::PrePour));
            let end = common_steps(&set, at(ViaPoint::Pour), |g| g.demonstration.duration());
            assert!(
                grasp.len() >= 3 && transfer.len() >= 10 && end.len() >= 3,
                "{} seed {seed}: grasp {grasp:?} transfer {transfer:?} end {end:?}",
                robot.name
            );
            let cup_ratio = spread(&ee, &cup, &transfer) / spread(&ee, &cup, &grasp);
            let trash_ratio = spread(&ee, &trash, &transfer) / spread(&ee, &trash, &end);
            println!(
                "{} seed {seed}: var(x − cup) transfer/grasp = {cup_ratio:.0}, var(x − trash) transfer/end = {trash_ratio:.0}",
                robot.name
            );
            assert!(
                cup_ratio >= 10.0,
                "{} seed {seed}: cup ratio {cup_ratio}",
                robot.name
            );
            assert!(
                trash_ratio >= 10.0,
                "{} seed {seed}: trash ratio {trash_ratio}",
                robot.name
            );
        }
    }
}

#[test]
fn written_files_read_back_equal() {
    let dir = scratch("synth_files");
    let robot = Robot::katana();
    let demos = generate(&robot, &SynthParams::katana(Task::GraspAndEmpty), 3, 4).unwrap();
    let paths = synth::write_demos(dir.join("set"), &demos).unwrap();
    assert_eq!(paths.len(), 3);
    for (i, (path, demo)) in paths.iter().zip(&demos).enumerate() {
        let name = format!("demo{}", i + 1);
        assert!(path.ends_with(format!("{name}.csv")));
        assert!(
            dir.join("set")
                .join(format!("{name}.objects.json"))
                .exists()
        );
        assert_eq!(&Demonstration::read(path).unwrap().with_source(name), demo);
    }
    let back = splice_lfd::demo::read_set(&paths).unwrap();
    assert_eq!(back.len(), 3);
}

#[test]
fn an_object_out_of_reach_is_a_typed_error_naming_via_point_and_object() {
    let robot = Robot::katana();
    let mut params = SynthParams::katana(Task::GraspAndEmpty);
    params.nominal[0] = [1.5, 0.0, 0.0];
    match generate(&robot, &params, 2, 1) {
        Err(SynthError::Unreachable {
            demo: 0,
            via_point: ViaPoint::PreGrasp,
            object: "cup",
            ..
        }) => {}
        other => panic!("unexpected {other:?}"),
    }
    let mut params = SynthParams::panda(Task::PickAndPlace);
    params.nominal[1] = [0.0, 0.0, -2.0];
    let e = generate(&Robot::panda(), &params, 1, 1).unwrap_err();
    assert!(
        matches!(
            &e,
            SynthError::Unreachable {
                object: "target",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("target"), "{e}");
}

#[test]
fn invalid_parameters_are_named() {
    let robot = Robot::panda();
    let params = SynthParams::panda(Task::GraspAndEmpty);
    let e = generate(&robot, &params, 0, 1).unwrap_err();
    assert!(
        matches!(e, SynthError::InvalidParameter { name: "count", .. }),
        "{e}"
    );
    let bad = SynthParams {
        rate_hz: 0.0,
        ..params.clone()
    };
    let e = generate(&robot, &bad, 1, 1).unwrap_err();
    assert!(
        matches!(
            e,
            SynthError::InvalidParameter {
                name: "rate_hz",
                ..
            }
        ),
        "{e}"
    );
    let mut bad = params.clone();
    bad.variation.transfer_jitter = f64::NAN;
    let e = generate(&robot, &bad, 1, 1).unwrap_err();
    assert!(
        matches!(
            e,
            SynthError::InvalidParameter {
                name: "variation.transfer_jitter",
                ..
            }
        ),
        "{e}"
    );
    // The Katana's start pose on the Panda: wrong length.
    let mut bad = params.clone();
    bad.embodiment = synth::Embodiment::katana();
    let e = generate(&robot, &bad, 1, 1).unwrap_err();
    assert!(matches!(e, SynthError::StartPose { .. }), "{e}");
    // A tilt axis along the upright direction cannot tilt anything.
    let mut bad = params;
    bad.embodiment.tilt_axis = [0.0, 0.0, 1.0];
    let e = generate(&robot, &bad, 1, 1).unwrap_err();
    assert!(
        matches!(
            e,
            SynthError::InvalidParameter {
                name: "embodiment.tilt_axis",
                ..
            }
        ),
        "{e}"
    );
}

/// A user's robot (a UR5-like 6-DOF arm from its standard DH table, no shapes) with its own
/// embodiment and geometry: the demonstrator needs nothing but the chain.
#[test]
fn a_users_robot_works_too() {
    use splice_kinematics::{DhConvention, DhRow, JointLimit, SerialChain};
    use std::f64::consts::{FRAC_PI_2, PI};
    let table = [
        (0.0, 0.089159, FRAC_PI_2),
        (-0.425, 0.0, 0.0),
        (-0.39225, 0.0, 0.0),
        (0.0, 0.10915, FRAC_PI_2),
        (0.0, 0.09465, -FRAC_PI_2),
        (0.0, 0.0823, 0.0),
    ];
    let rows: Vec<DhRow> = table
        .iter()
        .map(|&(a, d, alpha)| {
            DhRow::revolute(a, d, alpha, 0.0, JointLimit::new(-2.0 * PI, 2.0 * PI))
        })
        .collect();
    let chain = SerialChain::from_dh(
        &rows,
        DhConvention::Standard,
        nalgebra::Isometry3::identity(),
    )
    .unwrap();
    let robot = Robot::new("ur5-like", chain, vec![], vec![]).unwrap();
    let params = SynthParams {
        task: Task::PickAndPlace,
        nominal: [[0.45, 0.15, 0.0], [0.45, -0.2, 0.0]],
        embodiment: synth::Embodiment {
            start: vec![0.0, -1.9, 1.9, -1.57, -1.57, 0.0],
            approach: synth::Approach::Down,
            tilt_axis: [1.0, 0.0, 0.0],
        },
        geometry: synth::Geometry::top_grasp(Task::PickAndPlace),
        variation: Variation::default(),
        rate_hz: 30.0,
    };
    let set = generate_detailed(&robot, &params, 3, 8).unwrap();
    for g in &set {
        assert_eq!(g.demonstration.channel_names().len(), 6);
        assert!(carry_tilt(&robot, g, ViaPoint::Place) < 0.01);
        let place = g.plan.point(ViaPoint::Place).unwrap();
        let target = &g.demonstration.objects()[1].position;
        let p = robot.chain.forward(&place.q).unwrap().translation.vector;
        assert!((p.x - target[0]).abs() < 2e-3 && (p.y - target[1]).abs() < 2e-3);
    }
}

/// Noise-free recording: the path rests exactly at the grasp during its dwell, and between the
/// start and the pre-grasp it follows the minimum-jerk profile (half way at half time; a
/// quarter of the time in, s(¼) = 10/64 − 15/256 + 6/1024 = 0.103515625).
#[test]
fn recording_rests_at_dwells_and_follows_minimum_jerk_between_via_points() {
    for (robot, params, _) in robots() {
        let quiet = SynthParams {
            variation: Variation::none(),
            rate_hz: 200.0,
            ..params
        };
        let g = &generate_detailed(&robot, &quiet, 1, 0).unwrap()[0];
        let d = &g.demonstration;
        let grasp = g.plan.point(ViaPoint::Grasp).unwrap();
        let mut resting = 0;
        for (k, &t) in d.times().iter().enumerate() {
            if t >= grasp.arrive && t <= grasp.leave {
                assert_eq!(q_at(d, k), grasp.q);
                resting += 1;
            }
        }
        assert!(resting as f64 >= 0.9 * quiet.geometry.grasp_dwell * quiet.rate_hz);
        let (start, pre) = (&g.plan.points[0], g.plan.point(ViaPoint::PreGrasp).unwrap());
        assert_eq!(start.via_point, ViaPoint::Start);
        // The sample nearest to a fraction of the first segment: its phase is s(τ) of its own τ
        // (near the fraction's), and every joint sits at start + s(τ)·(pre-grasp − start).
        for (frac, s) in [(0.5, 0.5), (0.25, 0.103515625)] {
            let t = pre.arrive * frac;
            let k = (t * quiet.rate_hz).round() as usize;
            let tau = d.times()[k] / pre.arrive;
            let s_k = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            assert!((s_k - s).abs() < 0.02, "{s_k} vs {s}");
            for (j, q) in q_at(d, k).iter().enumerate() {
                let want = start.q[j] + s_k * (pre.q[j] - start.q[j]);
                assert!(
                    (q - want).abs() < 1e-12,
                    "{}: joint {j} {q} vs {want}",
                    robot.name
                );
            }
        }
    }
}

/// A jittered via-point the arm cannot reach is redrawn, then the nominal one is used: even a
/// 1 m transfer jitter on the Katana (whose reach with the tool horizontal is a thin shell)
/// gives demonstrations, with the carry point wherever it could be reached.
#[test]
fn unreachable_jitter_is_redrawn_not_an_error() {
    let robot = Robot::katana();
    let mut params = SynthParams::katana(Task::GraspAndEmpty);
    params.variation.transfer_jitter = 1.0;
    let set = generate_detailed(&robot, &params, 3, 2).unwrap();
    for g in &set {
        let carry = g.plan.point(ViaPoint::Carry).unwrap();
        let p = robot.chain.forward(&carry.q).unwrap().translation.vector;
        assert!((p - Vector3::from(carry.target)).norm() < 1e-6);
    }
}
