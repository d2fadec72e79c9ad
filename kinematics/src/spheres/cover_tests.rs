//! Bodies that are not spheres, and attached objects, through their sphere covers: the
//! vectorised checker answers as the scalar one, lane by lane, on the Katana's and the Panda's
//! capsules among boxes, cylinders, spheres and capsules, with and without a held cup.

use super::tests::{clutter, lanes_of, random_q, scalar_mask};
use super::*;
use crate::spherize;
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn cup() -> Attachment {
    Attachment {
        name: "cup".into(),
        shape: Primitive::Cylinder {
            radius: 0.04,
            half_length: 0.055,
        },
        // Beside the hand, where it meets obstacles the links do not.
        pose: Isometry3::translation(0.1, 0.0, 0.1),
    }
}

#[test]
fn capsule_bodies_with_and_without_a_cup_agree_with_the_scalar_checker() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for robot in [Robot::katana(), Robot::panda()] {
        let dof = robot.chain.dof();
        let (mut colliding, mut total, mut cup_only) = (0, 0, 0);
        for scene in 0..6 {
            let obstacles = clutter(100 + scene, 3 + scene as usize);
            let bare = ArmCollision::new(&robot, &obstacles, &[]).unwrap();
            for attachments in [vec![], vec![cup()]] {
                let scalar = ArmCollision::new(&robot, &obstacles, &attachments).unwrap();
                let fast =
                    SphereCollision::with_attachments(&robot, &obstacles, &attachments).unwrap();
                for _ in 0..40 {
                    let states: Vec<Vec<f64>> =
                        (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
                    let want = scalar_mask(&scalar, &states);
                    let q = lanes_of(&states, dof);
                    assert_eq!(
                        fast.free_mask(&q, LANES),
                        want,
                        "{} scene {scene}",
                        robot.name
                    );
                    assert_eq!(fast.all_free(&q, LANES), want == 0xff);
                    assert_eq!(fast.free_mask(&q, 3), want & 0b111);
                    assert_eq!(fast.is_free(&states[0]), want & 1 == 1);
                    colliding += LANES - want.count_ones() as usize;
                    total += LANES;
                    if !attachments.is_empty() {
                        cup_only += (scalar_mask(&bare, &states) & !want).count_ones();
                    }
                }
            }
        }
        // Both answers are common, and the cup alone decides some lanes.
        assert!(
            colliding > total / 10 && colliding < 4 * total / 5,
            "{}: {colliding} of {total} collide",
            robot.name
        );
        assert!(cup_only > 5, "{}: the cup alone hit {cup_only}", robot.name);
    }
}

#[test]
fn self_collision_of_capsules_agrees_with_the_scalar_checker() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for robot in [Robot::katana(), Robot::panda()] {
        let dof = robot.chain.dof();
        let scalar = ArmCollision::new(&robot, &[], &[cup()]).unwrap();
        let fast = SphereCollision::with_attachments(&robot, &[], &[cup()]).unwrap();
        let mut colliding = 0;
        for _ in 0..200 {
            let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
            let want = scalar_mask(&scalar, &states);
            assert_eq!(fast.free_mask(&lanes_of(&states, dof), LANES), want);
            colliding += LANES - want.count_ones() as usize;
        }
        assert!(colliding > 10, "{}: {colliding} self-colliding", robot.name);
    }
}

#[test]
fn a_base_that_touches_an_obstacle_leaves_nothing_free() {
    let robot = Robot::katana();
    // A ball inside the base column: no configuration is free, as the scalar checker says.
    let ball = Obstacle::new(
        "ball",
        Primitive::Sphere { radius: 0.02 },
        Isometry3::translation(0.0, 0.0, 0.05),
    );
    let scalar = ArmCollision::new(&robot, std::slice::from_ref(&ball), &[]).unwrap();
    let fast = SphereCollision::new(&robot, &[ball]).unwrap();
    let q = [0.3, 1.0, -0.5, 0.2, 0.0];
    assert!(!scalar.is_free(&q) && !fast.is_free(&q));
    // Away from the base, the same ball is missed by the base and found by the arm alone.
    let high = Obstacle::new(
        "ball",
        Primitive::Sphere { radius: 0.02 },
        Isometry3::translation(0.0, 0.0, 0.35),
    );
    let scalar = ArmCollision::new(&robot, std::slice::from_ref(&high), &[]).unwrap();
    let fast = SphereCollision::new(&robot, &[high]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..50 {
        let states: Vec<Vec<f64>> = (0..LANES).map(|_| random_q(&robot, &mut rng)).collect();
        let want = scalar_mask(&scalar, &states);
        assert_eq!(fast.free_mask(&lanes_of(&states, 5), LANES), want);
    }
}

#[test]
fn covers_enclose_the_katana_and_stay_within_the_stack_arrays() {
    let katana = Robot::katana();
    let fast = SphereCollision::with_attachments(&katana, &[], &[cup()]).unwrap();
    let body = Robot::katana_spherized();
    assert_eq!(
        fast.sphere_count(),
        body.shapes.len()
            + spherize::spherize_at_most(&cup().shape, COVER_EXCESS, COVER_MAX_SPHERES,)
                .unwrap()
                .0
                .len()
    );
    assert!(fast.sphere_count() <= MAX_SHAPES);
    // The f32 centres of the cover spheres are the f64 ones of the sphere body.
    let spheres = ArmCollision::new(&body, &[], &[]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let q = random_q(&katana, &mut rng);
        let want = spheres.shape_positions(&q).unwrap();
        let got = fast.sphere_centres(&q).unwrap();
        for (w, g) in want.iter().zip(&got) {
            for k in 0..3 {
                assert!((w[k] - g[k]).abs() < SPHERE_F32_MARGIN / 10.0);
            }
        }
    }
}
