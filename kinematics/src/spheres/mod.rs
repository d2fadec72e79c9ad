//! Vectorised collision checking: [`SphereCollision`] checks [`LANES`] configurations at
//! once, for any robot (the MotionBenchMaker / VAMP Panda, a spherized URDF of one's own, the
//! Katana's capsules), with objects attached to the tool, and with no per-robot code.
//!
//! Why: a robot edge is checked state by state, and the scalar checker ([`ArmCollision`]) does
//! the forward kinematics and every sphere test of one state at a time in `f64`. VAMP showed
//! that checking 8 states in SIMD lanes, in `f32`, is where a planner's speed comes from. Here
//! the same layout is built at run time from the robot's chain:
//!
//! - **Structure of arrays.** Every quantity is an array of [`LANES`] `f32`, one entry per
//!   configuration ([`lanes`]); the FK ([`frame`]) and the distance tests ([`obstacle`]) are
//!   branch-free loops over the lanes that LLVM vectorises. The kernel is compiled three
//!   times, for the default target (SSE2: two instructions per 8-lane operation), for AVX2
//!   with FMA (one, and products fused with their sums) and for AVX-512 on the same 8 lanes
//!   (twice the registers), and the best copy the CPU runs is chosen at run time.
//! - **Culling, early exit.** Each body's spheres come in runs of at most six
//!   ([`crate::collision`]'s groups) with an enclosing sphere, tested first: a run far from an
//!   obstacle costs one test for all its spheres. Obstacles that a run cannot reach at any
//!   configuration (a ball fixed in the world holds it, [`reach`]) are dropped for that run
//!   when the checker is built. The chain is walked once, placing every sphere; then the runs
//!   are tested from the last body to the base (the distal links sweep the most space, so a
//!   collision is found sooner), and a check asked whether all lanes are free stops at the
//!   first collision. Self-collision pairs (the robot's rule, [`crate::collision`]) are tested
//!   last, also run against run first.
//! - **Exact answers.** `f32` is not trusted within [`SPHERE_F32_MARGIN`] of contact: a pair
//!   that close is "uncertain", and a lane with an uncertain pair and no certain collision is
//!   decided by the scalar `f64` checker of the same robot and obstacles. So every answer is the
//!   scalar checker's (tested against it and against the MotionBenchMaker labels), and a
//!   configuration with NaN is never free.
//! - **Any shape, through its sphere cover.** A body whose shapes are all spheres is tested
//!   as it is. Any other shape, and every attached object, is replaced by a cover of spheres
//!   that encloses it ([`crate::spherize`]; [`cover`]). Each cover sphere also carries the
//!   radius of the ball about its centre that lies inside the shape: overlap of that inner
//!   ball is a contact for certain, overlap of the cover only possibly one, and the scalar
//!   checker decides those lanes as above. The base does not move, so its contacts with the
//!   obstacles are decided once, when the checker is built.
//!
//! [`SPHERE_F32_MARGIN`]: crate::defaults::SPHERE_F32_MARGIN

#![allow(
    clippy::needless_range_loop,
    reason = "lane loops index several arrays by lane: the form LLVM vectorises"
)]

mod cover;
mod frame;
pub mod lanes;
mod obstacle;
mod prune;
mod reach;

use std::mem::MaybeUninit;

use nalgebra::Vector3;

pub use cover::{COVER_EXCESS, COVER_MAX_SPHERES};
pub use lanes::LANES;

use crate::collision::{ArmCollision, Attachment, GROUP_SIZE, Obstacle, checks_body_pair};
use crate::defaults::{MAX_DOF, MAX_SHAPES, SPHERE_F32_MARGIN};
use crate::error::{KinError, Result};
use crate::joint::JointLimit;
use crate::kinematics::Kinematics;
use crate::robot::Robot;
use crate::shape::Primitive;
use cover::{LocalSphere, body_spheres};
use frame::{ChainWalk, ConstFrame, LaneFrame, LaneJoint};
use lanes::{Lane, madd, sign_mask, splat};
use obstacle::LaneObstacle;
use prune::can_touch;
use reach::reach;

/// Metres added to the static culling distance of [`reach`] (far above `f32` rounding at
/// robot scale, far below any obstacle spacing).
const CULL_SLACK: f32 = 1e-4;

/// A run of at most [`GROUP_SIZE`] spheres of one body, with an enclosing sphere.
#[derive(Debug, Clone, Copy)]
struct Group {
    body: usize,
    /// Spheres of attached objects (never in self-collision pairs).
    attached: bool,
    /// Centre in the body's internal frame.
    centre: [f32; 3],
    radius: f32,
    /// Its spheres: `start..end` of [`SphereCollision::centres`].
    start: usize,
    end: usize,
}

/// The groups of one body (robot shapes or attached objects apart), with a sphere enclosing
/// them all: one test against an obstacle or another body clears all its groups at once (the
/// spherized Panda's hand has 5 groups, its link 5 two). A cluster of one group is that group,
/// and is tested once.
#[derive(Debug, Clone, Copy)]
struct Cluster {
    /// Centre in the body's internal frame (the group's for a single group).
    centre: [f32; 3],
    radius: f32,
    /// Its groups: `first..end` of [`SphereCollision::groups`].
    first: usize,
    end: usize,
    /// The obstacles it can reach at all: `near_start..near_end` of [`SphereCollision::near`],
    /// the spheres first (`near_start..near_spheres`).
    near_start: usize,
    near_spheres: usize,
    near_end: usize,
}

impl Cluster {
    fn is_single(&self) -> bool {
        self.end - self.first == 1
    }
}

/// Two groups whose spheres are tested pairwise for self-collision.
#[derive(Debug, Clone, Copy)]
struct SelfGroup {
    a: usize,
    b: usize,
    /// For sphere `a.start + i`, bit `k` of `keep[i]`: its pair with sphere `b.start + k`
    /// can touch within the joint limits ([`prune`]), so it is tested.
    keep: [u8; GROUP_SIZE],
    /// `(joint, lo, hi)`: the kept pairs can touch only with that joint in `lo..=hi`
    /// ([`prune::gate`]), so the pair is skipped when no lane has it there.
    gate: Option<(usize, f64, f64)>,
}

// A group's spheres fit the bits of `SelfGroup::keep`.
const _: () = assert!(GROUP_SIZE <= 8);

/// Two clusters tested for self-collision: their enclosing spheres first, then the group pairs
/// `start..end` of [`SphereCollision::self_groups`] between them.
#[derive(Debug, Clone, Copy)]
struct SelfCluster {
    a: usize,
    b: usize,
    start: usize,
    end: usize,
    /// Both clusters are single groups: the cluster test was the group test.
    singles: bool,
}

/// Squared distances below `lo` are contacts for certain, below `hi` possibly, for spheres
/// whose inner balls touch at centre distance `inner` and whose covers at `reach` (margin
/// `m`; for two sphere shapes `inner = reach`).
#[inline(always)]
fn band(inner: f32, reach: f32, m: f32) -> (f32, f32) {
    let lo = (inner - m).max(0.0);
    (lo * lo, (reach + m) * (reach + m))
}

/// Lane by lane: whether some pair was certainly, or possibly, in contact, kept as the least
/// `d² − lo` and `d² − hi` seen (a contact iff negative: for finite `f32`, `a − b < 0` iff
/// `a < b`). A packed subtract and min per test, where 0/1 flags ORed per lane were compiled
/// lane by lane; reduced to bit masks once per run of pairs.
#[derive(Debug, Clone, Copy)]
struct Hits {
    certain: Lane,
    maybe: Lane,
}

impl Default for Hits {
    fn default() -> Self {
        Self {
            certain: splat(f32::INFINITY),
            maybe: splat(f32::INFINITY),
        }
    }
}

impl Hits {
    #[inline(always)]
    fn add(&mut self, d2: &Lane, lo: f32, hi: f32) {
        for l in 0..LANES {
            let (c, m) = (d2[l] - lo, d2[l] - hi);
            // `if`, not `f32::min`: the packed min, without NaN handling (none reach here).
            self.certain[l] = if c < self.certain[l] {
                c
            } else {
                self.certain[l]
            };
            self.maybe[l] = if m < self.maybe[l] { m } else { self.maybe[l] };
        }
    }

    /// The certain lanes, and the possible but not certain ones, among `live`.
    ///
    /// From the sign bits (the least values are never −0 or NaN): read lane by lane, the
    /// masks made LLVM keep the running minima as 8 scalars instead of a packed register.
    #[inline(always)]
    fn masks<const AVX: bool>(&self, live: u32) -> (u32, u32) {
        let (c, m) = (
            sign_mask::<AVX>(&self.certain),
            sign_mask::<AVX>(&self.maybe),
        );
        (c & live, m & !c & live)
    }
}

/// Whether every collision shape of `robot` is a sphere (and it has at least one): then every
/// test of [`SphereCollision`] is exact in the lanes; any other body is checked through its
/// shapes' sphere covers, with the scalar checker deciding where a cover may touch.
pub fn is_sphere_body(robot: &Robot) -> bool {
    !robot.shapes.is_empty()
        && robot
            .shapes
            .iter()
            .all(|s| matches!(s.shape, Primitive::Sphere { .. }))
}

/// The vectorised checker of one robot among obstacles, with optional attached objects (see
/// the module docs).
///
/// Sphere shapes are tested as they are. Every other shape, robot link or attached object, is
/// tested through its sphere cover ([`crate::spherize`], [`COVER_EXCESS`]): a lane whose cover
/// spheres are clear is free, a lane where a cover's inner ball overlaps collides, and a lane
/// in between is decided by the scalar checker, so the answers are [`ArmCollision`]'s with the
/// same attachments. Attached objects are tested against the obstacles only, as there. The
/// base (body 0) does not move: its contacts with the obstacles are decided once, when the
/// checker is built.
///
/// Queries take `&self` and allocate nothing (per-query data lives on the stack), so one
/// instance serves planners on several threads.
///
/// # Examples
/// ```
/// use nalgebra::Isometry3;
/// use splice_kinematics::collision::Obstacle;
/// use splice_kinematics::spheres::{LANES, SphereCollision};
/// use splice_kinematics::{Primitive, Robot};
/// let wall = Obstacle::new("wall", Primitive::Box { half_extents: [0.05, 1.0, 1.0] },
///                          Isometry3::translation(0.6, 0.0, 0.5));
/// let panda = Robot::panda_spherized();
/// let cc = SphereCollision::new(&panda, &[wall]).unwrap();
/// let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
/// let reach = [0.0, 0.8, 0.0, -0.5, 0.0, 1.3, 0.785];
/// assert!(cc.is_free(&ready) && !cc.is_free(&reach));
/// // Eight at once, joint by joint: lane l of `q[j]` is joint j of configuration l.
/// let q: Vec<[f64; LANES]> = (0..7).map(|j| [ready[j], ready[j], reach[j], ready[j], ready[j], ready[j], ready[j], ready[j]]).collect();
/// assert_eq!(cc.free_mask(&q, LANES), 0b1111_1011);
/// assert!(!cc.all_free(&q, LANES) && cc.all_free(&q, 2));
/// // The Katana's capsules and base cylinder, through their covers: the same answers.
/// let wall = Obstacle::new("wall", Primitive::Box { half_extents: [0.05, 1.0, 1.0] },
///                          Isometry3::translation(0.5, 0.0, 0.0));
/// let katana = SphereCollision::new(&Robot::katana(), &[wall]).unwrap();
/// assert!(!katana.is_free(&[0.0; 5]) && katana.is_free(&[1.5, 0.0, 0.0, 0.0, 0.0]));
/// ```
#[derive(Debug, Clone)]
pub struct SphereCollision {
    joints: Vec<LaneJoint>,
    tool: ConstFrame,
    /// Sphere centres in their body's internal frame, grouped (see [`Group`]).
    centres: Vec<[f32; 3]>,
    /// Cover radii (the shape is inside).
    radii: Vec<f32>,
    /// Inner radii (inside the shape; equal to `radii` for sphere shapes).
    inner: Vec<f32>,
    /// For each grouped sphere, its index in [`body_spheres`]' order.
    original: Vec<usize>,
    /// Sorted by body.
    groups: Vec<Group>,
    /// The groups by body, in order.
    clusters: Vec<Cluster>,
    /// Grouped by [`SelfCluster`].
    self_groups: Vec<SelfGroup>,
    self_clusters: Vec<SelfCluster>,
    /// Sphere pairs of the self-collision rule, and how many of them are tested (the others
    /// cannot touch within the joint limits).
    rule_pairs: usize,
    tested_pairs: usize,
    /// The joint limits, when some pair was pruned: a lane outside them is decided by the
    /// scalar checker.
    limits: Option<Vec<JointLimit>>,
    /// For each cluster in turn, the obstacles it can reach at all ([`reach`]; none for the
    /// base, whose contacts are decided once: `base_blocked`).
    near: Vec<LaneObstacle>,
    /// For each entry of `near`, the squared centre distance within which its cluster's
    /// enclosing sphere may touch it, `(radius + inflate + margin)²`.
    near_reach2: Vec<f32>,
    /// Whether the base touches an obstacle (then nothing is free).
    base_blocked: bool,
    margin: f32,
    scalar: ArmCollision,
    /// The copy of the kernel the running CPU can run fastest.
    isa: Isa,
}

impl SphereCollision {
    /// The checker of a robot among obstacles (no attached objects).
    ///
    /// # Errors
    /// As [`with_attachments`](Self::with_attachments).
    pub fn new(robot: &Robot, obstacles: &[Obstacle]) -> Result<Self> {
        Self::with_attachments(robot, obstacles, &[])
    }

    /// The checker of a robot among obstacles with objects attached to its tool frame; it
    /// answers as `ArmCollision::new(robot, obstacles, attachments)`.
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for a robot without shapes (`what = "shape list"`), more
    /// cover spheres than [`MAX_SHAPES`] (`what = "sphere cover"`: use [`ArmCollision`]), or
    /// an obstacle or attachment the scalar checker refuses (as [`ArmCollision::new`]).
    pub fn with_attachments(
        robot: &Robot,
        obstacles: &[Obstacle],
        attachments: &[Attachment],
    ) -> Result<Self> {
        if robot.shapes.is_empty() {
            return Err(KinError::InvalidModel {
                what: "shape list",
                index: 0,
                reason: "the vectorised checker needs at least one collision shape",
            });
        }
        let scalar = ArmCollision::new(robot, obstacles, attachments)?;
        let dof = robot.chain.dof();
        let local: Vec<LocalSphere> = body_spheres(robot, attachments)?;
        if local.len() > MAX_SHAPES {
            return Err(KinError::InvalidModel {
                what: "sphere cover",
                index: local.len(),
                reason: "more cover spheres than defaults::MAX_SHAPES",
            });
        }
        // Runs of at most GROUP_SIZE spheres per body (attached objects apart), in order of
        // appearance, then by body.
        let mut runs: Vec<((usize, bool), Vec<usize>)> = Vec::new();
        for (i, s) in local.iter().enumerate() {
            let key = (s.body, s.attached);
            match runs
                .iter_mut()
                .rev()
                .find(|(k, r)| *k == key && r.len() < GROUP_SIZE)
            {
                Some((_, r)) => r.push(i),
                None => runs.push((key, vec![i])),
            }
        }
        runs.sort_by_key(|((b, _), _)| *b);
        let (mut centres, mut radii, mut inner, mut original, mut groups) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for ((body, attached), run) in &runs {
            let (mean, radius) = enclosing(&local, run);
            let start = centres.len();
            for &i in run {
                let c = local[i].centre;
                centres.push([c.x as f32, c.y as f32, c.z as f32]);
                radii.push(local[i].radius as f32);
                inner.push(local[i].inner as f32);
                original.push(i);
            }
            groups.push(Group {
                body: *body,
                attached: *attached,
                centre: [mean.x as f32, mean.y as f32, mean.z as f32],
                radius: radius as f32,
                start,
                end: centres.len(),
            });
        }
        // Clusters: the runs of consecutive groups of one body and kind.
        let mut clusters: Vec<Cluster> = Vec::new();
        let mut reaches = Vec::new();
        let mut first = 0;
        while first < groups.len() {
            let key = |g: &Group| (g.body, g.attached);
            let end = first
                + groups[first..]
                    .iter()
                    .take_while(|g| key(g) == key(&groups[first]))
                    .count();
            let members: Vec<usize> = groups[first..end]
                .iter()
                .flat_map(|g| g.start..g.end)
                .map(|s| original[s])
                .collect();
            let (mean, radius) = enclosing(&local, &members);
            let (centre, radius) = if end - first == 1 {
                (groups[first].centre, groups[first].radius)
            } else {
                ([mean.x as f32, mean.y as f32, mean.z as f32], radius as f32)
            };
            clusters.push(Cluster {
                centre,
                radius,
                first,
                end,
                near_start: 0,
                near_spheres: 0,
                near_end: 0,
            });
            let c = Vector3::new(centre[0], centre[1], centre[2]).cast::<f64>();
            reaches.push(reach(&robot.chain, groups[first].body, &c));
            first = end;
        }
        let margin = SPHERE_F32_MARGIN as f32;
        let plan = self_plan(robot, &local, &original, &groups, &clusters);
        let lane_obstacles = obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| LaneObstacle::new(o, i))
            .collect::<Result<Vec<_>>>()?;
        let (mut near, mut near_reach2) = (Vec::new(), Vec::new());
        for (c, (centre, bound)) in clusters.iter_mut().zip(&reaches) {
            c.near_start = near.len();
            let at: [Lane; 3] = [centre.x, centre.y, centre.z].map(|x| splat(x as f32));
            for o in lane_obstacles.iter().filter(|_| groups[c.first].body != 0) {
                // The kernel's f32 cluster centre is within a tenth of the margin of the exact
                // one, which is within `bound` of `centre`: beyond this, its culling test can
                // never pass (the slack covers the rounding of this test itself).
                let keep = *bound as f32 + c.radius + o.inflate + 2.0 * margin + CULL_SLACK;
                if o.distance_squared::<false>(&at)[0] < keep * keep || !keep.is_finite() {
                    near.push(*o);
                }
            }
            c.near_end = near.len();
            // Spheres first, in order (a stable sort), so their culling loop has no dispatch.
            near[c.near_start..].sort_by_key(|o: &LaneObstacle| !o.is_sphere());
            c.near_spheres = c.near_start + near[c.near_start..].partition_point(|o| o.is_sphere());
            near_reach2.extend(near[c.near_start..].iter().map(|o| {
                let reach = c.radius + o.inflate + margin;
                reach * reach
            }));
        }
        let joints = robot
            .chain
            .joints
            .iter()
            .map(|j| LaneJoint {
                pre: ConstFrame::from_frame(&j.pre),
                revolute: j.motion == crate::chain::Motion::Revolute,
            })
            .collect();
        debug_assert_eq!(dof, robot.chain.joints.len());
        Ok(Self {
            joints,
            tool: ConstFrame::from_frame(&robot.chain.tool),
            centres,
            radii,
            inner,
            original,
            groups,
            clusters,
            limits: (plan.tested_pairs < plan.rule_pairs).then(|| robot.chain.limits().to_vec()),
            self_groups: plan.groups.clone(),
            self_clusters: plan.clusters.clone(),
            rule_pairs: plan.rule_pairs,
            tested_pairs: plan.tested_pairs,
            near,
            near_reach2,
            base_blocked: base_blocked(robot, obstacles)?,
            margin,
            scalar,
            isa: Isa::detect(),
        })
    }

    /// Number of spheres tested (the covers of the robot's shapes and attachments).
    pub fn sphere_count(&self) -> usize {
        self.centres.len()
    }

    /// The scalar `f64` checker of the same robot, obstacles and attachments (it decides the
    /// uncertain lanes, and explains contacts).
    pub fn scalar(&self) -> &ArmCollision {
        &self.scalar
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Number of self-collision sphere pairs (the robot's rule, between cover spheres).
    pub fn self_pair_count(&self) -> usize {
        self.rule_pairs
    }

    /// Number of those pairs tested: the others are proved never to touch within the joint
    /// limits ([`prune`]).
    pub fn tested_self_pair_count(&self) -> usize {
        self.tested_pairs
    }

    /// Bit `l` set for each of the first `active` configurations that is collision-free
    /// (limits are not checked here). `q[j][l]` is joint `j` of configuration `l`; `q` must
    /// have one entry per joint (else nothing is free). A configuration with a non-finite
    /// value is not free. No early exit: every active configuration is decided.
    pub fn free_mask(&self, q: &[[f64; LANES]], active: usize) -> u32 {
        let full = active_mask(active);
        full & !self.colliding(q, active, false)
    }

    /// Whether all of the first `active` configurations are collision-free (see
    /// [`free_mask`](Self::free_mask)); returns at the first collision found.
    pub fn all_free(&self, q: &[[f64; LANES]], active: usize) -> bool {
        self.colliding(q, active, true) & active_mask(active) == 0
    }

    /// Whether one configuration is collision-free (it fills one lane; for single states the
    /// scalar checker may be as fast).
    pub fn is_free(&self, q: &[f64]) -> bool {
        if q.len() != self.dof() {
            return false;
        }
        let mut lanes = [[0.0; LANES]; MAX_DOF];
        for (row, &x) in lanes.iter_mut().zip(q) {
            *row = [x; LANES];
        }
        self.all_free(&lanes[..q.len()], 1)
    }

    /// World sphere centres and cover radii `[x, y, z, r]` at `q`, as the `f32` lanes compute
    /// them: the robot's shapes in order (each shape's cover in turn; one sphere per sphere
    /// shape), then the attachments'. Allocates; for tests and inspection.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`].
    pub fn sphere_centres(&self, q: &[f64]) -> Result<Vec<[f64; 4]>> {
        self.scalar.robot().chain.validate(q)?;
        let lanes: Vec<[f64; LANES]> = q.iter().map(|&x| [x; LANES]).collect();
        let mut out = vec![[0.0; 4]; self.centres.len()];
        let mut walk = ChainWalk::<false>::new(&self.joints, &self.tool, &lanes);
        for g in &self.groups {
            let frame = walk.advance_to(g.body);
            for s in g.start..g.end {
                let c = frame.apply::<false>(&self.centres[s]);
                out[self.original[s]] = [
                    f64::from(c[0][0]),
                    f64::from(c[1][0]),
                    f64::from(c[2][0]),
                    f64::from(self.radii[s]),
                ];
            }
        }
        Ok(out)
    }

    /// The colliding lanes among the first `active` (inactive lanes repeat lane 0). With
    /// `early`, returns as soon as one is found (then the mask may miss others).
    ///
    /// Compiled three times from [`colliding_lanes`](Self::colliding_lanes) ([`Isa`]): for
    /// AVX2 with FMA (one instruction per 8-lane operation, and one per product and sum,
    /// [`lanes::madd`]), for AVX-512 on the same 8 lanes (the same instructions and results,
    /// with 32 vector registers instead of 16, so that less of a query's state is spilled to
    /// the stack), and for the default target (two SSE2 instructions, products and sums
    /// apart: Rust does not fuse `a * b + c` by itself, and `mul_add` would be a libm call
    /// there). Fused sums round differently, so the fused copies' `f32` distances differ from
    /// the default one's in the last bits; all are within the kernel's margin of the exact
    /// ones, so all give the scalar checker's answers (tested), and a full mask is the same
    /// from each.
    fn colliding(&self, q: &[[f64; LANES]], active: usize, early: bool) -> u32 {
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        match self.isa {
            // SAFETY: `isa` is `Avx512` only when the running CPU reports the features the
            // copy is compiled for, and `Avx2Fma` only when it reports AVX2 and FMA (`detect`).
            Isa::Avx512 => return unsafe { self.colliding_avx512(q, active, early) },
            Isa::Avx2Fma => return unsafe { self.colliding_avx2_fma(q, active, early) },
            Isa::Baseline => {}
        }
        self.colliding_lanes::<false>(q, active, early)
    }

    /// [`colliding_lanes`](Self::colliding_lanes) compiled for AVX-512 (on 8 lanes, with its
    /// registers) with AVX2 and FMA.
    ///
    /// # Safety
    /// The CPU must support every feature enabled here ([`Isa::detect`]).
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512bw,avx512dq")]
    unsafe fn colliding_avx512(&self, q: &[[f64; LANES]], active: usize, early: bool) -> u32 {
        self.colliding_lanes::<true>(q, active, early)
    }

    /// [`colliding_lanes`](Self::colliding_lanes) compiled for AVX2 and FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn colliding_avx2_fma(&self, q: &[[f64; LANES]], active: usize, early: bool) -> u32 {
        self.colliding_lanes::<true>(q, active, early)
    }

    /// The body of [`colliding`](Self::colliding), inlined into each ISA's copy; `FMA` fuses
    /// products and sums ([`lanes::madd`]).
    #[inline(always)]
    fn colliding_lanes<const FMA: bool>(
        &self,
        q: &[[f64; LANES]],
        active: usize,
        early: bool,
    ) -> u32 {
        let active = active.min(LANES);
        let full = active_mask(active);
        if active == 0 {
            return 0;
        }
        if q.len() != self.dof() || self.base_blocked {
            return full;
        }
        // Non-finite lanes collide; the lanes computed are all finite (inactive and
        // non-finite ones replaced by a finite active lane, or zeros).
        let mut nonfinite = [0u64; LANES];
        for row in q {
            for l in 0..LANES {
                nonfinite[l] |= u64::from(!row[l].is_finite());
            }
        }
        let bad = flag_bits(&nonfinite) & full;
        if early && bad != 0 {
            return bad;
        }
        // A full batch of finite lanes (the rake's usual one) is used as it is; otherwise the
        // copy's rows are all written, so the buffer is left uninitialised (zeroing it cost a
        // memset per query).
        let mut lanes = [const { MaybeUninit::<[f64; LANES]>::uninit() }; MAX_DOF];
        let q = if bad == 0 && active == LANES {
            q
        } else {
            let donor = (0..active).find(|l| bad & (1 << l) == 0);
            for (row, src) in lanes.iter_mut().zip(q) {
                let mut copy = [0.0; LANES];
                for l in 0..LANES {
                    let take = if l < active && bad & (1 << l) == 0 {
                        Some(l)
                    } else {
                        donor
                    };
                    copy[l] = take.map_or(0.0, |t| src[t]);
                }
                row.write(copy);
            }
            // SAFETY: the loop wrote the first `q.len()` rows (`q.len() == dof <= MAX_DOF`),
            // and `MaybeUninit<T>` has the layout of `T`.
            unsafe { &*(std::ptr::from_ref(&lanes[..q.len()]) as *const [[f64; LANES]]) }
        };
        let m = self.margin;
        let mut collide = bad;
        // Pruned self pairs are proved apart only within the limits: the scalar checker
        // decides a lane outside them.
        let mut uncertain = self.outside_limits(q) & full;
        // World centres per lane of every group and cluster, written as the chain is walked
        // (all of them, before any test reads one), so left uninitialised: zeroing these
        // arrays per query cost 7 % of the planning time. The spheres are placed later, group
        // by group, when a test first needs them.
        let mut group_centres = [const { MaybeUninit::<[Lane; 3]>::uninit() }; MAX_SHAPES];
        let mut cluster_centres = [const { MaybeUninit::<[Lane; 3]>::uninit() }; MAX_SHAPES];
        let mut spheres = Placement::new();
        let mut dead = dead_lanes(full & !collide);
        let mut walk = ChainWalk::<FMA>::new(&self.joints, &self.tool, q);
        for (ci, c) in self.clusters.iter().enumerate() {
            let body = self.groups[c.first].body;
            let frame = walk.advance_to(body);
            spheres.frames[body].write(*frame);
            if !c.is_single() {
                cluster_centres[ci].write(frame.apply::<FMA>(&c.centre));
            }
            for gi in c.first..c.end {
                group_centres[gi].write(frame.apply::<FMA>(&self.groups[gi].centre));
            }
        }
        // SAFETY: every group, and every cluster of several groups, was placed by the loop
        // above (a single group's cluster is the group).
        let group_centre = |g: usize| unsafe { group_centres[g].assume_init_ref() };
        let cluster_centre = |ci: usize| {
            let c = &self.clusters[ci];
            if c.is_single() {
                group_centre(c.first)
            } else {
                unsafe { cluster_centres[ci].assume_init_ref() }
            }
        };
        // The groups of cluster `$c`, deepest first, against obstacle `$o`, which the
        // cluster's enclosing sphere may touch, with `$o.$d2` its squared distance: a macro so
        // that the sphere obstacles get a loop of their own with no dispatch on the kind
        // (keeping the cluster's centre in registers), and the other kinds another.
        macro_rules! test_groups {
            ($c:expr, $o:expr, $d2:ident) => {
                let (c, o) = ($c, $o);
                for gi in (c.first..c.end).rev() {
                    let g = &self.groups[gi];
                    let reach = g.radius + o.inflate + m;
                    if !c.is_single()
                        && !any_below(&o.$d2::<FMA>(group_centre(gi)), &dead, reach * reach)
                    {
                        continue;
                    }
                    let live = full & !collide;
                    spheres.place::<FMA>(self, gi);
                    let mut hits = Hits::default();
                    for s in g.start..g.end {
                        let (lo, hi) =
                            band(self.inner[s] + o.inflate, self.radii[s] + o.inflate, m);
                        hits.add(&o.$d2::<FMA>(spheres.centre(s)), lo, hi);
                    }
                    merge::<FMA>(&hits, live, full, &mut collide, &mut uncertain, &mut dead);
                    if early && collide & full != 0 {
                        return collide & full;
                    }
                }
            };
        }
        for (ci, c) in self.clusters.iter().enumerate().rev() {
            let cc = cluster_centre(ci);
            let (spheres_near, others) = (c.near_start..c.near_spheres, c.near_spheres..c.near_end);
            let near =
                |r: std::ops::Range<usize>| self.near[r.clone()].iter().zip(&self.near_reach2[r]);
            for (o, &reach2) in near(spheres_near) {
                if any_below(&o.centre_distance_squared::<FMA>(cc), &dead, reach2) {
                    test_groups!(c, o, centre_distance_squared);
                }
            }
            for (o, &reach2) in near(others) {
                if any_below(&o.distance_squared::<FMA>(cc), &dead, reach2) {
                    test_groups!(c, o, distance_squared);
                }
            }
        }
        for sc in &self.self_clusters {
            if full & !collide == 0 {
                break;
            }
            let (ca, cb) = (&self.clusters[sc.a], &self.clusters[sc.b]);
            let reach = ca.radius + cb.radius + m;
            let d2 = distance_squared::<FMA>(cluster_centre(sc.a), cluster_centre(sc.b));
            if !any_below(&d2, &dead, reach * reach) {
                continue;
            }
            for sg in &self.self_groups[sc.start..sc.end] {
                let live = full & !collide;
                if live == 0 {
                    break;
                }
                if let Some((j, lo, hi)) = sg.gate {
                    let mut inside = [0u32; LANES];
                    for l in 0..LANES {
                        inside[l] = u32::from(q[j][l] >= lo && q[j][l] <= hi);
                    }
                    if inside.iter().fold(0, |a, &b| a | b) == 0 {
                        continue;
                    }
                }
                let (ga, gb) = (&self.groups[sg.a], &self.groups[sg.b]);
                let reach = ga.radius + gb.radius + m;
                if !sc.singles
                    && !any_below(
                        &distance_squared::<FMA>(group_centre(sg.a), group_centre(sg.b)),
                        &dead,
                        reach * reach,
                    )
                {
                    continue;
                }
                let mut hits = Hits::default();
                spheres.place::<FMA>(self, sg.a);
                // Each sphere of one run against the other run's enclosing sphere first.
                for (i, &keep) in (ga.start..ga.end).zip(&sg.keep) {
                    if keep == 0 {
                        continue;
                    }
                    let (ri, ii) = (self.radii[i], self.inner[i]);
                    let reach = ri + gb.radius + m;
                    let d2 = distance_squared::<FMA>(spheres.centre(i), group_centre(sg.b));
                    if !any_below(&d2, &dead, reach * reach) {
                        continue;
                    }
                    spheres.place::<FMA>(self, sg.b);
                    for (bit, j) in (gb.start..gb.end).enumerate() {
                        if keep & (1 << bit) == 0 {
                            continue;
                        }
                        let (lo, hi) = band(ii + self.inner[j], ri + self.radii[j], m);
                        hits.add(
                            &distance_squared::<FMA>(spheres.centre(i), spheres.centre(j)),
                            lo,
                            hi,
                        );
                    }
                }
                merge::<FMA>(&hits, live, full, &mut collide, &mut uncertain, &mut dead);
                if early && collide & full != 0 {
                    return collide & full;
                }
            }
        }
        // The f64 checker decides the lanes whose only contacts are uncertain.
        let mut undecided = uncertain & full & !collide;
        let mut state = [0.0; MAX_DOF];
        while undecided != 0 {
            let l = undecided.trailing_zeros() as usize;
            undecided &= undecided - 1;
            for (s, row) in state.iter_mut().zip(q) {
                *s = row[l];
            }
            if !self.scalar.is_free(&state[..self.dof()]) {
                collide |= 1 << l;
                if early {
                    break;
                }
            }
        }
        collide & full
    }
}

impl SphereCollision {
    /// The lanes outside the joint limits, when pairs were pruned (else none).
    #[inline(always)]
    fn outside_limits(&self, q: &[[f64; LANES]]) -> u32 {
        let Some(limits) = &self.limits else {
            return 0;
        };
        let mut out = [0u64; LANES];
        for (row, limit) in q.iter().zip(limits) {
            for (o, &x) in out.iter_mut().zip(row) {
                *o |= u64::from(!limit.contains(x));
            }
        }
        flag_bits(&out)
    }
}

/// Bit `l` set where `flags[l]` (0 or 1) is 1. The flags of a query are nearly always all
/// clear, which a packed OR tells at once; the shifted mask is compiled lane by lane.
#[inline(always)]
fn flag_bits(flags: &[u64; LANES]) -> u32 {
    if flags.iter().fold(0, |a, &f| a | f) == 0 {
        return 0;
    }
    (0..LANES).fold(0, |m, l| m | (flags[l] as u32) << l)
}

/// The world sphere centres of one query, placed a group at a time when a test first needs
/// them: most groups are cleared by their enclosing sphere, and their spheres never are.
struct Placement {
    /// The lane frame of each body that has a group (written by the chain walk, before any
    /// sphere is placed).
    frames: [MaybeUninit<LaneFrame>; MAX_DOF + 2],
    /// Written for the groups whose bit is set in `placed`.
    centres: [MaybeUninit<[Lane; 3]>; MAX_SHAPES],
    placed: u128,
}

// Every group has a bit of `placed`.
const _: () = assert!(MAX_SHAPES <= 128);

impl Placement {
    #[inline(always)]
    fn new() -> Self {
        Self {
            frames: [const { MaybeUninit::uninit() }; MAX_DOF + 2],
            centres: [const { MaybeUninit::uninit() }; MAX_SHAPES],
            placed: 0,
        }
    }

    /// Places the spheres of group `gi` of `cc` unless they are placed; the frame of its body
    /// must have been written.
    #[inline(always)]
    fn place<const FMA: bool>(&mut self, cc: &SphereCollision, gi: usize) {
        let bit = 1u128 << gi;
        if self.placed & bit != 0 {
            return;
        }
        self.placed |= bit;
        let g = &cc.groups[gi];
        // SAFETY: the chain walk writes the frame of every body with a group before any
        // test, and so before any call of `place`.
        let frame = unsafe { self.frames[g.body].assume_init_ref() };
        for s in g.start..g.end {
            self.centres[s].write(frame.apply::<FMA>(&cc.centres[s]));
        }
    }

    /// The centre of sphere `s`, whose group has been placed.
    #[inline(always)]
    fn centre(&self, s: usize) -> &[Lane; 3] {
        // SAFETY: callers place a sphere's group before reading it (debug-checked).
        debug_assert!(self.placed != 0);
        unsafe { self.centres[s].assume_init_ref() }
    }
}

/// The self-collision tests of a robot's grouped spheres: which group pairs, which sphere
/// pairs in each ([`prune::can_touch`]) and their gates ([`prune::gate`]).
#[derive(Debug)]
struct SelfPlan {
    groups: Vec<SelfGroup>,
    clusters: Vec<SelfCluster>,
    rule_pairs: usize,
    tested_pairs: usize,
}

/// Most robots whose [`SelfPlan`] is remembered.
const SELF_PLAN_CACHE: usize = 8;

/// The [`SelfPlan`] of a robot, proved once per process and robot: the proofs take about
/// 1 ms for the Panda and depend on the robot alone (chain, limits, spheres, pair rule), while
/// a checker is built for every problem. Keyed by the exact bits of everything they read.
fn self_plan(
    robot: &Robot,
    local: &[LocalSphere],
    original: &[usize],
    groups: &[Group],
    clusters: &[Cluster],
) -> std::sync::Arc<SelfPlan> {
    use std::sync::{Arc, Mutex};
    static CACHE: Mutex<Vec<(Vec<u64>, Arc<SelfPlan>)>> = Mutex::new(Vec::new());
    let key = self_plan_key(robot, local, original, groups, clusters);
    let cached = |cache: &[(Vec<u64>, Arc<SelfPlan>)]| {
        cache
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, p)| Arc::clone(p))
    };
    if let Some(p) = cached(&CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
        return p;
    }
    let plan = Arc::new(prove_self_plan(robot, local, original, groups, clusters));
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if cache.len() == SELF_PLAN_CACHE {
        cache.remove(0);
    }
    cache.push((key, Arc::clone(&plan)));
    plan
}

/// The exact inputs of [`prove_self_plan`], as bits.
fn self_plan_key(
    robot: &Robot,
    local: &[LocalSphere],
    original: &[usize],
    groups: &[Group],
    clusters: &[Cluster],
) -> Vec<u64> {
    let mut key: Vec<u64> = Vec::new();
    let frame = |key: &mut Vec<u64>, f: &crate::frame::Frame| {
        key.extend(f.r.iter().chain(f.p.iter()).map(|x| x.to_bits()));
    };
    let chain = &robot.chain;
    for (j, l) in chain.joints.iter().zip(chain.limits()) {
        frame(&mut key, &j.pre);
        key.extend([
            u64::from(j.motion == crate::chain::Motion::Revolute),
            l.lo.to_bits(),
            l.hi.to_bits(),
        ]);
    }
    frame(&mut key, &chain.tool);
    for s in local {
        key.extend([s.body as u64, u64::from(s.attached), s.radius.to_bits()]);
        key.extend(s.centre.iter().map(|x| x.to_bits()));
    }
    key.extend(original.iter().map(|&i| i as u64));
    for g in groups {
        key.extend([
            g.body as u64,
            u64::from(g.attached),
            g.start as u64,
            g.end as u64,
        ]);
    }
    key.extend(clusters.iter().flat_map(|c| [c.first as u64, c.end as u64]));
    let bodies = chain.dof() + 2;
    for a in 0..bodies {
        key.extend((a + 1..bodies).map(|b| u64::from(checks_body_pair(robot, a, b))));
    }
    key
}

/// Proves the [`SelfPlan`] (see [`self_plan`]).
fn prove_self_plan(
    robot: &Robot,
    local: &[LocalSphere],
    original: &[usize],
    groups: &[Group],
    clusters: &[Cluster],
) -> SelfPlan {
    let margin = SPHERE_F32_MARGIN as f32;
    let (mut self_groups, mut self_clusters) = (Vec::new(), Vec::new());
    let (mut rule_pairs, mut tested_pairs) = (0, 0);
    for (ca, a) in clusters.iter().enumerate() {
        for (cb, b) in clusters.iter().enumerate().skip(ca + 1) {
            let (ga, gb) = (&groups[a.first], &groups[b.first]);
            if ga.attached || gb.attached || !checks_body_pair(robot, ga.body, gb.body) {
                continue;
            }
            let start = self_groups.len();
            for i in a.first..a.end {
                for j in b.first..b.end {
                    let (gi, gj) = (&groups[i], &groups[j]);
                    let mut keep = [0u8; GROUP_SIZE];
                    let mut kept: Vec<prune::PointPair> = Vec::new();
                    for (si, k) in (gi.start..gi.end).zip(&mut keep) {
                        for (bit, sj) in (gj.start..gj.end).enumerate() {
                            let (x, y) = (&local[original[si]], &local[original[sj]]);
                            // Beyond this the kernel's f32 test never flags the pair (its
                            // centres are within a tenth of the margin of the exact ones).
                            let reach = x.radius
                                + y.radius
                                + 2.0 * f64::from(margin)
                                + f64::from(CULL_SLACK);
                            let touch = can_touch(
                                &robot.chain,
                                gi.body,
                                &x.centre,
                                gj.body,
                                &y.centre,
                                reach,
                            );
                            *k |= u8::from(touch) << bit;
                            if touch {
                                kept.push((x.centre, y.centre, reach));
                            }
                            rule_pairs += 1;
                            tested_pairs += usize::from(touch);
                        }
                    }
                    if keep.iter().any(|&k| k != 0) {
                        let gate = prune::gate(&robot.chain, gi.body, gj.body, &kept);
                        self_groups.push(SelfGroup {
                            a: i,
                            b: j,
                            keep,
                            gate,
                        });
                    }
                }
            }
            if self_groups.len() == start {
                continue;
            }
            self_clusters.push(SelfCluster {
                a: ca,
                b: cb,
                start,
                end: self_groups.len(),
                singles: a.is_single() && b.is_single(),
            });
        }
    }
    SelfPlan {
        groups: self_groups,
        clusters: self_clusters,
        rule_pairs,
        tested_pairs,
    }
}

/// The sphere enclosing the cover spheres `members` of `local` (all of one body): centred at
/// the mean of their centres, reaching each one's far side.
fn enclosing(local: &[LocalSphere], members: &[usize]) -> (Vector3<f64>, f64) {
    let mean: Vector3<f64> = members
        .iter()
        .map(|&i| local[i].centre)
        .sum::<Vector3<f64>>()
        / members.len() as f64;
    let radius = members
        .iter()
        .map(|&i| (local[i].centre - mean).norm() + local[i].radius)
        .fold(0.0, f64::max);
    (mean, radius)
}

/// Whether the robot's base (body 0, which no joint moves) touches an obstacle, as the scalar
/// checker decides it for any configuration.
///
/// # Errors
/// As [`ArmCollision::new`].
fn base_blocked(robot: &Robot, obstacles: &[Obstacle]) -> Result<bool> {
    let mut base = robot.clone();
    base.shapes.retain(|s| s.body == 0);
    if base.shapes.is_empty() || obstacles.is_empty() {
        return Ok(false);
    }
    let q = vec![0.0; robot.chain.dof()];
    Ok(!ArmCollision::new(&base, obstacles, &[])?.is_free(&q))
}

/// The instruction sets the kernel is compiled for, best last (see
/// [`SphereCollision::colliding`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Isa {
    Baseline,
    Avx2Fma,
    Avx512,
}

impl Isa {
    /// The best copy the running CPU can run (detected once per checker).
    fn detect() -> Self {
        #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
        {
            use std::is_x86_feature_detected as has;
            if !(has!("avx2") && has!("fma")) {
                return Self::Baseline;
            }
            if has!("avx512f") && has!("avx512vl") && has!("avx512bw") && has!("avx512dq") {
                return Self::Avx512;
            }
            Self::Avx2Fma
        }
        #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
        {
            Self::Baseline
        }
    }
}

/// The first `active` lanes.
#[inline]
fn active_mask(active: usize) -> u32 {
    if active >= LANES {
        (1u32 << LANES) - 1
    } else {
        (1u32 << active) - 1
    }
}

/// Adds a run of tests' `hits` among the `live` lanes to the query's verdict: certain contacts
/// collide (and their lanes stop counting in culling tests, `dead`), possible ones are left to
/// the scalar checker. `AVX`: called from a copy of the kernel built with AVX2 (its `FMA`).
#[inline(always)]
fn merge<const AVX: bool>(
    hits: &Hits,
    live: u32,
    full: u32,
    collide: &mut u32,
    uncertain: &mut u32,
    dead: &mut Lane,
) {
    let (certain, maybe) = hits.masks::<AVX>(live);
    if certain != 0 {
        *collide |= certain;
        *dead = dead_lanes(full & !*collide);
    }
    *uncertain |= maybe;
}

/// 0 for each lane in `live`, +∞ for the others (added to distances, it hides dead lanes
/// from [`any_below`]).
#[inline]
fn dead_lanes(live: u32) -> Lane {
    std::array::from_fn(|l| {
        if live & (1 << l) != 0 {
            0.0
        } else {
            f32::INFINITY
        }
    })
}

/// Whether some live lane has `d2 < t`: an OR of 0/1 lanes, which LLVM reduces with a packed
/// compare and a mask test (a floating-point `min` reduction it does not reassociate, and a
/// shifted bit mask it does not vectorise at the baseline target).
#[inline(always)]
fn any_below(d2: &Lane, dead: &Lane, t: f32) -> bool {
    let mut below = [0u32; LANES];
    for l in 0..LANES {
        below[l] = u32::from(d2[l] + dead[l] < t);
    }
    below.iter().fold(0, |a, &b| a | b) != 0
}

/// `|a − b|²` per lane.
#[inline(always)]
fn distance_squared<const FMA: bool>(a: &[Lane; 3], b: &[Lane; 3]) -> Lane {
    let mut out = splat(0.0);
    for k in 0..3 {
        for l in 0..LANES {
            let d = a[k][l] - b[k][l];
            out[l] = madd::<FMA>(d, d, out[l]);
        }
    }
    out
}

#[cfg(test)]
mod cover_tests;
#[cfg(test)]
mod tests;
