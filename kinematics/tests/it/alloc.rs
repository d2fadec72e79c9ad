//! The hot paths allocate nothing: a counting global allocator (per thread) proves it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Isometry3, Matrix3xX, Matrix6xX};
use splice_kinematics::collision::{ArmCollision, Attachment, Obstacle};
use splice_kinematics::{Kinematics, Pose, Primitive, Robot};

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCS.with(Cell::get);
    let r = f();
    (ALLOCS.with(Cell::get) - before, r)
}

#[test]
fn queries_do_not_allocate() {
    // The counter sees allocations (so a zero below means something).
    assert!(allocations(|| std::hint::black_box(vec![1u8; 16])).0 >= 1);
    assert!(allocations(|| Robot::katana().chain.jacobian(&[0.0; 5]).unwrap()).0 >= 1);
    for robot in [Robot::katana(), Robot::panda()] {
        let n = robot.chain.dof();
        let q = vec![0.3; n];
        let mut frames = vec![Pose::identity(); n + 1];
        let mut j6 = Matrix6xX::zeros(n);
        let mut j3 = Matrix3xX::zeros(n);
        let obstacles: Vec<Obstacle> = (0..10)
            .map(|i| {
                Obstacle::new(
                    "o",
                    Primitive::Box {
                        half_extents: [0.05, 0.05, 0.05],
                    },
                    Isometry3::translation(0.2 * i as f64 - 1.0, 0.4, 0.3),
                )
            })
            .collect();
        let cup = Attachment {
            name: "cup".into(),
            shape: Primitive::Cylinder {
                radius: 0.04,
                half_length: 0.05,
            },
            pose: Isometry3::translation(0.0, 0.0, 0.05),
        };
        let cc = ArmCollision::new(&robot, &obstacles, &[cup]).unwrap();
        let (a, _) = allocations(|| {
            robot.chain.forward(&q).unwrap();
            robot.chain.frames_into(&q, &mut frames).unwrap();
            robot.chain.jacobian_into(&q, &mut j6).unwrap();
            robot.chain.position_jacobian_into(&q, &mut j3).unwrap();
            cc.is_free(&q);
            cc.first_collision(&q).unwrap();
            cc.clearance(&q).unwrap();
        });
        assert_eq!(a, 0, "{}: {a} allocations", robot.name);
    }
}
