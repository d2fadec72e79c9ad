//! Kinematics hot paths, with openrr's `k` crate as the peer for Panda FK and Jacobian.
//!
//! Run: `cargo bench -p splice-benches --bench kinematics -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Matrix6xX, Vector3};
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::ik::{DlsIk, IkSolver, IkTarget};
use splice_kinematics::robot::{PANDA_DH, PANDA_FLANGE};
use splice_kinematics::{Kinematics, Pose, Primitive, Robot};

const PANDA_Q: [f64; 7] = [0.1, -0.5, 0.3, -2.0, 0.2, 1.6, 0.7];
const KATANA_Q: [f64; 5] = [0.3, 0.8, -0.9, 0.4, 0.2];

/// The same Panda as a `k` chain, built in code from the modified DH table (k's node = a
/// URDF-style joint: origin then rotation about local z).
fn k_panda() -> k::SerialChain<f64> {
    use k::nalgebra as kn;
    let mut nodes: Vec<k::Node<f64>> = PANDA_DH
        .iter()
        .enumerate()
        .map(|(i, &(a, d, alpha))| {
            // Rx(α) Tx(a) Rz(q) Tz(d)  ==  [Rx(α) Tx(a) Tz(d)] Rz(q): the origin, then the joint.
            let origin = kn::Isometry3::rotation(kn::Vector3::x() * alpha)
                * kn::Isometry3::translation(a, 0.0, 0.0)
                * kn::Isometry3::translation(0.0, 0.0, d);
            k::NodeBuilder::new()
                .name(&format!("panda_joint{}", i + 1))
                .origin(origin)
                .joint_type(k::JointType::Rotational {
                    axis: kn::Vector3::z_axis(),
                })
                .into_node()
        })
        .collect();
    nodes.push(
        k::NodeBuilder::new()
            .name("panda_joint8")
            .translation(kn::Translation3::new(0.0, 0.0, PANDA_FLANGE))
            .joint_type(k::JointType::Fixed)
            .into_node(),
    );
    for w in nodes.windows(2) {
        w[1].set_parent(&w[0]);
    }
    k::SerialChain::new_unchecked(k::Chain::from_root(nodes[0].clone()))
}

/// Ten obstacles around the arm, none touching it at the benchmark configurations.
fn scene() -> Vec<Obstacle> {
    (0..10)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 10.0;
            let pose = Isometry3::new(
                Vector3::new(0.75 * a.cos(), 0.75 * a.sin(), 0.1 + 0.08 * i as f64),
                Vector3::new(0.2, 0.1 * i as f64, 0.0),
            );
            let shape = match i % 4 {
                0 => Primitive::Box {
                    half_extents: [0.05, 0.08, 0.1],
                },
                1 => Primitive::Sphere { radius: 0.07 },
                2 => Primitive::Cylinder {
                    radius: 0.04,
                    half_length: 0.1,
                },
                _ => Primitive::Capsule {
                    radius: 0.04,
                    half_length: 0.08,
                },
            };
            Obstacle::new(&format!("o{i}"), shape, pose)
        })
        .collect()
}

fn bench_robot(c: &mut Criterion, robot: &Robot, q: &[f64]) {
    let chain = &robot.chain;
    let name = robot.name.as_str();
    c.bench_with_input(BenchmarkId::new("fk", name), &q, |b, q| {
        b.iter(|| black_box(chain.forward(black_box(q))))
    });
    let mut frames = vec![Pose::identity(); chain.dof() + 1];
    c.bench_with_input(BenchmarkId::new("fk_frames", name), &q, |b, q| {
        b.iter(|| {
            chain.frames_into(black_box(q), &mut frames).unwrap();
            black_box(&frames);
        })
    });
    let mut jac = Matrix6xX::zeros(chain.dof());
    c.bench_with_input(BenchmarkId::new("fk_and_jacobian", name), &q, |b, q| {
        b.iter(|| {
            let pose = chain.jacobian_into(black_box(q), &mut jac).unwrap();
            black_box((&jac, pose));
        })
    });
    let cc = ArmCollision::new(robot, &scene(), &[]).unwrap();
    assert!(
        cc.is_free(q),
        "benchmark configuration must be collision-free (full cost)"
    );
    c.bench_with_input(
        BenchmarkId::new("collision_10_obstacles", name),
        &q,
        |b, q| b.iter(|| black_box(cc.is_free(black_box(q)))),
    );
    let goal = chain.forward(q).unwrap();
    let seed: Vec<f64> = q.iter().map(|x| x + 0.2).collect();
    let ik = DlsIk::default();
    assert!(ik.solve(chain, &IkTarget::Pose(goal), &seed).is_ok());
    c.bench_with_input(BenchmarkId::new("ik_pose", name), &seed, |b, seed| {
        b.iter(|| black_box(ik.solve(chain, &IkTarget::Pose(goal), black_box(seed))))
    });
}

fn kinematics(c: &mut Criterion) {
    bench_robot(c, &Robot::katana(), &KATANA_Q);
    bench_robot(c, &Robot::panda(), &PANDA_Q);

    // Peer: k on the same Panda. Check that it is the same robot first.
    let arm = k_panda();
    arm.set_joint_positions_unchecked(&PANDA_Q);
    let kt = arm.end_transform();
    let ours = Robot::panda().chain.forward(&PANDA_Q).unwrap();
    let d = (Vector3::new(kt.translation.x, kt.translation.y, kt.translation.z)
        - ours.translation.vector)
        .norm();
    assert!(d < 1e-12, "k chain differs from ours by {d} m");
    let kj = k::jacobian(&arm);
    let oj = Robot::panda().chain.jacobian(&PANDA_Q).unwrap();
    let jd = (0..6)
        .flat_map(|r| (0..7).map(move |c| (r, c)))
        .map(|(r, c)| (kj[(r, c)] - oj[(r, c)]).abs())
        .fold(0.0, f64::max);
    assert!(jd < 1e-12, "k Jacobian differs from ours by {jd}");
    c.bench_function("k/fk/panda", |b| {
        b.iter(|| {
            arm.set_joint_positions_unchecked(black_box(&PANDA_Q));
            black_box(arm.end_transform())
        })
    });
    c.bench_function("k/fk_frames/panda", |b| {
        b.iter(|| {
            arm.set_joint_positions_unchecked(black_box(&PANDA_Q));
            black_box(arm.update_transforms())
        })
    });
    c.bench_function("k/fk_and_jacobian/panda", |b| {
        b.iter(|| {
            arm.set_joint_positions_unchecked(black_box(&PANDA_Q));
            black_box(k::jacobian(&arm))
        })
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
