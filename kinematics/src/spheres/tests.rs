//! The vectorised checker against the scalar one: same answers on random configurations among
//! random boxes, cylinders, spheres and capsules, lane by lane, and the same sphere centres.

use super::*;
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub(super) fn clutter(seed: u64, n: usize) -> Vec<Obstacle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let pose = Isometry3::new(
                Vector3::new(
                    rng.random_range(-0.8..0.8),
                    rng.random_range(-0.8..0.8),
                    rng.random_range(-0.2..1.0),
                ),
                Vector3::new(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                ),
            );
            let shape = match i % 4 {
                0 => Primitive::Box {
                    half_extents: [
                        rng.random_range(0.01..0.2),
                        rng.random_range(0.01..0.2),
                        rng.random_range(0.01..0.2),
                    ],
                },
                1 => Primitive::Sphere {
                    radius: rng.random_range(0.02..0.15),
                },
                2 => Primitive::Cylinder {
                    radius: rng.random_range(0.02..0.1),
                    half_length: rng.random_range(0.02..0.2),
                },
                _ => Primitive::Capsule {
                    radius: rng.random_range(0.02..0.1),
                    half_length: rng.random_range(0.02..0.2),
                },
            };
            Obstacle::new(&format!("o{i}"), shape, pose)
        })
        .collect()
}

pub(super) fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .chain
        .limits()
        .iter()
        .map(|l| rng.random_range(l.lo..l.hi))
        .collect()
}

pub(super) fn lanes_of(states: &[Vec<f64>], dof: usize) -> Vec<[f64; LANES]> {
    (0..dof)
        .map(|j| std::array::from_fn(|l| states[l.min(states.len() - 1)][j]))
        .collect()
}

#[test]
fn agrees_with_the_scalar_checker_lane_by_lane() {
    let robot = Robot::panda_spherized();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut hits, mut total) = (0, 0);
    for scene in 0..8 {
        let obstacles = clutter(scene, 4 + 2 * scene as usize);
        let scalar = ArmCollision::new(&robot, &obstacles, &[]).unwrap();
        let fast = SphereCollision::new(&robot, &obstacles).unwrap();
        for _ in 0..60 {
            let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
            let want = scalar_mask(&scalar, &states);
            let q = lanes_of(&states, 7);
            assert_eq!(fast.free_mask(&q, LANES), want, "scene {scene}");
            assert_eq!(fast.all_free(&q, LANES), want == 0xff);
            for active in [1, 3, 5] {
                let m = (1u32 << active) - 1;
                assert_eq!(fast.free_mask(&q, active), want & m);
                assert_eq!(fast.all_free(&q, active), want & m == m);
            }
            assert_eq!(fast.is_free(&states[0]), want & 1 == 1);
            hits += LANES - want.count_ones() as usize;
            total += LANES;
        }
    }
    // Free and colliding configurations are both common, so agreement is informative.
    assert!(
        hits > total / 5 && hits < 4 * total / 5,
        "{hits} of {total} collide"
    );
}

/// The scalar checker's free mask of `states` (bit l: state l is free).
pub(super) fn scalar_mask(scalar: &ArmCollision, states: &[Vec<f64>]) -> u32 {
    states
        .iter()
        .enumerate()
        .map(|(l, q)| u32::from(scalar.is_free(q)) << l)
        .sum()
}

/// Every copy of the kernel the CPU can run (AVX-512, AVX2 + FMA, portable) gives the scalar
/// checker's answers: the same full masks, and the same verdict with early exit (whose mask
/// holds the collisions found first, which may differ where fused and unfused rounding put a
/// lane on either side of the certain band). The fused copies compute the same numbers, so
/// their early masks agree too. On a CPU without AVX2 and FMA only the portable copy runs.
#[test]
fn every_kernel_copy_agrees() {
    let robot = Robot::panda_spherized();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for scene in 0..6 {
        let obstacles = clutter(100 + scene, 6 + 3 * scene as usize);
        let scalar = ArmCollision::new(&robot, &obstacles, &[]).unwrap();
        let native = SphereCollision::new(&robot, &obstacles).unwrap();
        assert_eq!(native.isa, Isa::detect());
        let copies: Vec<SphereCollision> = [Isa::Baseline, Isa::Avx2Fma, Isa::Avx512]
            .into_iter()
            .filter(|&isa| isa <= native.isa)
            .map(|isa| {
                let mut c = native.clone();
                c.isa = isa;
                c
            })
            .collect();
        for _ in 0..80 {
            let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
            let want = scalar_mask(&scalar, &states);
            let q = lanes_of(&states, 7);
            for active in [1, 4, LANES] {
                let full = active_mask(active);
                for c in &copies {
                    let isa = c.isa;
                    assert_eq!(
                        c.colliding(&q, active, false),
                        copies[0].colliding(&q, active, false),
                        "scene {scene}, active {active}, {isa:?}"
                    );
                    assert_eq!(
                        c.colliding(&q, active, true) & full == 0,
                        want & full == full,
                        "scene {scene}, active {active}, early exit, {isa:?}"
                    );
                    if isa == Isa::Avx512 {
                        assert_eq!(
                            c.colliding(&q, active, true),
                            copies[1].colliding(&q, active, true),
                            "the fused copies compute the same numbers"
                        );
                    }
                }
            }
            for c in &copies {
                assert_eq!(c.free_mask(&q, LANES), want, "{:?}", c.isa);
            }
        }
    }
}

#[test]
fn self_collision_alone_agrees_with_the_scalar_checker() {
    let robot = Robot::panda_spherized();
    let scalar = ArmCollision::new(&robot, &[], &[]).unwrap();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    assert_eq!(fast.self_pair_count(), scalar.self_pair_count());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut colliding = 0;
    for _ in 0..300 {
        let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
        let want: u32 = states
            .iter()
            .enumerate()
            .map(|(l, q)| u32::from(scalar.is_free(q)) << l)
            .sum();
        assert_eq!(fast.free_mask(&lanes_of(&states, 7), LANES), want);
        colliding += LANES - want.count_ones() as usize;
    }
    assert!(colliding > 20, "{colliding} self-colliding");
}

#[test]
fn f32_centres_are_within_a_tenth_of_the_margin_of_the_f64_ones() {
    let robot = Robot::panda_spherized();
    let scalar = ArmCollision::new(&robot, &[], &[]).unwrap();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let q = random_q(&robot, &mut rng);
        let want = scalar.shape_positions(&q).unwrap();
        let got = fast.sphere_centres(&q).unwrap();
        for (w, g) in want.iter().zip(&got) {
            for k in 0..3 {
                worst = worst.max((w[k] - g[k]).abs());
            }
        }
    }
    assert!(
        worst < SPHERE_F32_MARGIN / 10.0,
        "worst centre error {worst} m"
    );
}

#[test]
fn nan_and_wrong_lengths_are_never_free() {
    let robot = Robot::panda_spherized();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let mut states = vec![ready.to_vec(); LANES];
    states[2][4] = f64::NAN;
    assert_eq!(fast.free_mask(&lanes_of(&states, 7), LANES), 0xff & !0b100);
    assert!(!fast.all_free(&lanes_of(&states, 7), 3));
    assert!(fast.all_free(&lanes_of(&states, 7), 2));
    assert!(!fast.is_free(&ready[..6]));
    assert_eq!(fast.free_mask(&lanes_of(&states, 6), LANES), 0);
    assert!(!is_sphere_body(&Robot::katana()));
    assert!(is_sphere_body(&robot));
}

#[test]
fn a_tenth_of_a_millimetre_decides_against_a_box_face() {
    // The base sphere (body 0) against a small box whose face is `gap` from it.
    let robot = Robot::panda_spherized();
    let base = robot.shapes.iter().find(|s| s.body == 0).unwrap();
    let Primitive::Sphere { radius } = base.shape else {
        unreachable!()
    };
    let c = base.pose.translation.vector;
    let wall = |gap: f64| {
        Obstacle::new(
            "wall",
            Primitive::Box {
                half_extents: [0.1, 0.01, 0.01],
            },
            Isometry3::translation(c.x - radius - 0.1 - gap, c.y, c.z),
        )
    };
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    for (gap, free) in [(1e-3, true), (1e-4, true), (-1e-4, false), (-1e-3, false)] {
        let fast = SphereCollision::new(&robot, &[wall(gap)]).unwrap();
        assert_eq!(fast.is_free(&ready), free, "gap {gap}");
    }
}

#[test]
fn obstacles_out_of_reach_are_culled_once_and_the_rest_kept() {
    let robot = Robot::panda_spherized();
    let far = Obstacle::new(
        "far",
        Primitive::Box {
            half_extents: [0.1, 0.1, 0.1],
        },
        Isometry3::translation(3.0, 0.0, 0.3),
    );
    let shoulder = Obstacle::new(
        "shoulder",
        Primitive::Sphere { radius: 0.01 },
        Isometry3::translation(0.0, 0.0, 0.333),
    );
    let cc = SphereCollision::new(&robot, std::slice::from_ref(&far)).unwrap();
    assert!(cc.near.is_empty(), "nothing reaches 3 m");
    assert!(cc.is_free(&[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]));
    let cc = SphereCollision::new(&robot, &[far, shoulder]).unwrap();
    // Every moving body's reach ball is centred at the shoulder (the first two joint origins),
    // so each of their clusters keeps the shoulder obstacle, and only it.
    for c in &cc.clusters {
        let kept = c.near_end - c.near_start;
        let body = cc.groups[c.first].body;
        assert!(if body == 0 { kept <= 1 } else { kept == 1 }, "{c:?}");
    }
    assert!(
        cc.near.iter().all(|o| o.inflate > 0.0),
        "only the sphere is kept"
    );
}

/// `clutter` turned about the vertical only (the upright shortcut of the frame change), with
/// a tilt of 1e-13 rad on every other obstacle, under the tolerance.
fn upright_clutter(seed: u64, n: usize) -> Vec<Obstacle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    clutter(seed, n)
        .into_iter()
        .enumerate()
        .map(|(i, mut o)| {
            let tilt = if i % 2 == 0 { 1e-13 } else { 0.0 };
            o.pose.rotation =
                nalgebra::UnitQuaternion::from_euler_angles(tilt, 0.0, rng.random_range(-3.0..3.0));
            o
        })
        .collect()
}

#[test]
fn upright_obstacles_agree_with_the_scalar_checker() {
    let robot = Robot::panda_spherized();
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut hits, mut total) = (0, 0);
    for scene in 0..6 {
        let obstacles = upright_clutter(200 + scene, 6 + 2 * scene as usize);
        let lane: Vec<LaneObstacle> = obstacles
            .iter()
            .map(|o| LaneObstacle::new(o, 0).unwrap())
            .collect();
        assert!(lane.iter().all(LaneObstacle::is_upright), "scene {scene}");
        let scalar = ArmCollision::new(&robot, &obstacles, &[]).unwrap();
        let fast = SphereCollision::new(&robot, &obstacles).unwrap();
        for _ in 0..60 {
            let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
            let want = scalar_mask(&scalar, &states);
            assert_eq!(fast.free_mask(&lanes_of(&states, 7), LANES), want);
            hits += LANES - want.count_ones() as usize;
            total += LANES;
        }
    }
    assert!(
        hits > total / 5 && hits < 4 * total / 5,
        "{hits} of {total}"
    );
    // A real tilt is not upright.
    let mut tilted = upright_clutter(7, 1).remove(0);
    tilted.pose.rotation = nalgebra::UnitQuaternion::from_euler_angles(1e-6, 0.0, 0.3);
    assert!(!LaneObstacle::new(&tilted, 0).unwrap().is_upright());
}

#[test]
fn clusters_enclose_their_groups_and_keep_every_self_pair() {
    let robot = Robot::panda_spherized();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    // The hand (body 7 with its fingers) is one cluster of 5 groups, link 5 one of 2.
    let sizes: Vec<usize> = fast.clusters.iter().map(|c| c.end - c.first).collect();
    assert_eq!(sizes, [1, 1, 1, 1, 1, 2, 1, 5]);
    for c in &fast.clusters {
        for g in &fast.groups[c.first..c.end] {
            for s in g.start..g.end {
                let d: f32 = (0..3)
                    .map(|k| (fast.centres[s][k] - c.centre[k]).powi(2))
                    .sum::<f32>()
                    .sqrt();
                assert!(d + fast.radii[s] <= c.radius * (1.0 + 1e-6), "{c:?}");
            }
        }
    }
    let listed: usize = fast.self_clusters.iter().map(|sc| sc.end - sc.start).sum();
    assert_eq!(listed, fast.self_groups.len());
}

/// Pairs proved apart within the limits are not tested; configurations outside the limits
/// (where they may touch) are decided by the scalar checker, so the answers stay its own.
#[test]
fn pruned_self_pairs_keep_the_answers_outside_the_limits_too() {
    let robot = Robot::panda_spherized();
    let scalar = ArmCollision::new(&robot, &[], &[]).unwrap();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    assert!(fast.tested_self_pair_count() < fast.self_pair_count());
    assert!(fast.limits.is_some());
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut colliding = 0;
    for _ in 0..300 {
        // Each joint up to 1.5 rad beyond its limits.
        let states: Vec<Vec<f64>> = (0..LANES)
            .map(|_| {
                robot
                    .chain
                    .limits()
                    .iter()
                    .map(|l| rng.random_range(l.lo - 1.5..l.hi + 1.5))
                    .collect()
            })
            .collect();
        let want = scalar_mask(&scalar, &states);
        assert_eq!(fast.free_mask(&lanes_of(&states, 7), LANES), want);
        colliding += LANES - want.count_ones() as usize;
    }
    assert!(colliding > 20, "{colliding} self-colliding");
}

/// A gated self pair never touches with its joint outside the gate, on random configurations
/// within the limits (and the Panda's hand against link 5 is gated).
#[test]
fn gated_self_pairs_never_touch_outside_their_gate() {
    let robot = Robot::panda_spherized();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    let limits = robot.chain.limits();
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    let mut gated = 0;
    for sg in &fast.self_groups {
        let Some((j, lo, hi)) = sg.gate else {
            continue;
        };
        gated += 1;
        let (ga, gb) = (&fast.groups[sg.a], &fast.groups[sg.b]);
        let below = lo - limits[j].lo;
        let above = limits[j].hi - hi;
        assert!(below > 0.0 || above > 0.0, "a gate narrows the range");
        for _ in 0..1500 {
            let mut q = random_q(&robot, &mut rng);
            // Joint j outside the gate, on either side in proportion to its room.
            let u = rng.random_range(0.0..below.max(0.0) + above.max(0.0));
            q[j] = if u < below.max(0.0) {
                limits[j].lo + u
            } else {
                hi + (u - below.max(0.0)) + 1e-12
            };
            let at = fast.scalar().shape_positions(&q).unwrap();
            for (i, &keep) in (ga.start..ga.end).zip(&sg.keep) {
                for (bit, k) in (gb.start..gb.end).enumerate() {
                    if keep & (1 << bit) == 0 {
                        continue;
                    }
                    let (pi, pk) = (at[fast.original[i]], at[fast.original[k]]);
                    let d = (0..3).map(|c| (pi[c] - pk[c]).powi(2)).sum::<f64>().sqrt();
                    let reach = f64::from(fast.radii[i]) + f64::from(fast.radii[k]);
                    assert!(d >= reach, "pair {i}-{k} touches at {q:?} outside its gate");
                }
            }
        }
    }
    assert!(gated > 0, "no self pair of the Panda is gated");
}

/// The remembered self plan is the one a fresh proof gives, and a robot that differs only in
/// its limits gets its own.
#[test]
fn self_plans_are_remembered_per_robot() {
    let robot = Robot::panda_spherized();
    let fast = SphereCollision::new(&robot, &[]).unwrap();
    let local = cover::body_spheres(&robot, &[]).unwrap();
    let fresh = prove_self_plan(&robot, &local, &fast.original, &fast.groups, &fast.clusters);
    assert_eq!(
        format!("{:?}", fresh.groups),
        format!("{:?}", fast.self_groups)
    );
    assert_eq!(
        format!("{:?}", fresh.clusters),
        format!("{:?}", fast.self_clusters)
    );
    let mut narrow = robot.clone();
    let limits: Vec<_> = robot
        .chain
        .limits()
        .iter()
        .map(|l| crate::JointLimit::new(l.lo * 0.5, l.hi * 0.5))
        .collect();
    narrow.chain = narrow.chain.with_limits(&limits).unwrap();
    let key = |r: &Robot| self_plan_key(r, &local, &fast.original, &fast.groups, &fast.clusters);
    assert_ne!(key(&robot), key(&narrow));
    let tight = SphereCollision::new(&narrow, &[]).unwrap();
    assert!(tight.tested_self_pair_count() <= fast.tested_self_pair_count());
}

/// A URDF sphere body unlike the Panda's: a prismatic torso lift, joints set at angles that
/// are not right angles (the dense frame product), a fixed head beside the arm and a hand with
/// fixed fingers (the chain ends by itself). The kernel answers as the scalar checker there too.
#[test]
fn a_lifted_arm_at_odd_angles_agrees_with_the_scalar_checker() {
    let sphere = |r: f64, z: f64| {
        format!(
            r#"<collision><origin xyz="0 0 {z}"/><geometry><sphere radius="{r}"/></geometry></collision>"#
        )
    };
    let mut links = format!(
        r#"<link name="base">{}</link><link name="torso">{}{}</link><link name="head">{}</link>"#,
        sphere(0.15, 0.1),
        sphere(0.1, 0.0),
        sphere(0.1, 0.2),
        sphere(0.08, 0.0)
    );
    let mut joints = String::from(
        r#"<joint name="lift" type="prismatic"><parent link="base"/><child link="torso"/>
        <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="0" upper="0.4"/></joint>
        <joint name="neck" type="fixed"><parent link="torso"/><child link="head"/>
        <origin xyz="0 0 0.45"/></joint>"#,
    );
    let mut parent = "torso".to_owned();
    for (i, rpy) in [
        "0.3 -0.2 0.7",
        "1.1 0.4 -0.5",
        "-0.6 0.9 0.2",
        "0.2 -1.3 0.8",
        "0.5 0.5 -0.9",
    ]
    .iter()
    .enumerate()
    {
        let link = format!("l{i}");
        links += &format!(
            r#"<link name="{link}">{}{}{}</link>"#,
            sphere(0.05, 0.0),
            sphere(0.045, 0.1),
            sphere(0.04, 0.2)
        );
        joints += &format!(
            r#"<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="{link}"/>
            <origin xyz="0.05 0.02 0.3" rpy="{rpy}"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5"/></joint>"#
        );
        parent = link;
    }
    for (name, y) in [("finger_a", 0.03), ("finger_b", -0.03)] {
        links += &format!(r#"<link name="{name}">{}</link>"#, sphere(0.015, 0.0));
        joints += &format!(
            r#"<joint name="{name}_fix" type="fixed"><parent link="{parent}"/><child link="{name}"/>
            <origin xyz="0 {y} 0.28"/></joint>"#
        );
    }
    let urdf = format!(r#"<robot name="lifted">{links}{joints}</robot>"#);
    let robot = crate::urdf::parse_urdf(&urdf, &crate::urdf::UrdfOptions::default())
        .unwrap()
        .robot;
    assert_eq!((robot.chain.dof(), robot.shapes.len()), (6, 21));
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let (mut hits, mut total) = (0, 0);
    for scene in 0..6 {
        let obstacles = clutter(100 + scene, 3 + scene as usize);
        let scalar = ArmCollision::new(&robot, &obstacles, &[]).unwrap();
        let fast = SphereCollision::new(&robot, &obstacles).unwrap();
        for _ in 0..60 {
            let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
            let want = scalar_mask(&scalar, &states);
            let q = lanes_of(&states, 6);
            assert_eq!(fast.free_mask(&q, LANES), want, "scene {scene}");
            assert_eq!(fast.all_free(&q, LANES), want == 0xff);
            hits += LANES - want.count_ones() as usize;
            total += LANES;
        }
    }
    assert!(
        hits > total / 10 && hits < 9 * total / 10,
        "{hits} of {total} collide"
    );
}
