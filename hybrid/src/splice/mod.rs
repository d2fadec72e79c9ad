//! The hybrid splicer (the paper's sec. 2.4): keep what the demonstrations agree on, re-plan the
//! rest around the scene's obstacles, splice.
//!
//! [`Splicer::splice`] takes a reproduced [`Policy`], classifies its steps
//! ([`crate::classify`]), and for every cut segment plans with the given
//! [`Replanner`] from the configuration at the cut's start to the one at its end:
//!
//! - **Anchors.** A cut `a..b` is planned from step `a − 1` (the last step of the kept segment
//!   before it) to step `b` (the first of the kept segment after it); at the trajectory's ends
//!   from step 0 or to step T − 1. The anchors keep their values, bit for bit, so the first and
//!   last steps of the trajectory never move; the steps between them are re-timed samples of
//!   the planned path ([`retime`]) and are marked [`Source::Planned`].
//! - **Obstacles.** Everything [`world`] lists; after the grasp (the end of the first kept
//!   segment, where an object's frame is the tightest: [`Carry::Auto`]) that object is
//!   attached to the tool.
//! - **Orientation.** Where the kept segment before a cut held the tool's pitch and roll (the
//!   tilt's standard deviation at its last step, propagated from the fused joint covariance
//!   through the tilt Jacobian, below [`TiltParams::held_std_dev`]), the cut is planned under
//!   [`crate::arm::upright_constraint`] about the tilt there, with [`TiltParams::tolerance`] (widened, and
//!   reported, when the cut's end is itself tilted further; when only the end needs it, the
//!   cut is planned in two pieces split at the latest GP step that fits without it, and only
//!   the second gets the widening, [`HeldTilt::widened_from`]). A cut that ends tilted past
//!   [`TiltParams::max_tolerance`] (the demonstrations start turning the cup inside it) is
//!   split where the GP path leaves the tolerance: held up to there, free after
//!   ([`TiltDecision::HeldUntil`]).
//! - **Re-plan what.** [`Replan::All`] re-plans every cut (the paper); [`Replan::Colliding`] only
//!   cuts whose GP path collides, and keeps the others as they were.
//! - **Infeasible is an answer.** A cut whose anchor collides, a kept segment that collides, or
//!   no path within the budget gives [`Outcome::Infeasible`] naming the segment, the reason and
//!   which part touches which obstacle; the reproduction then has no trajectory.
//!
//! Everything is deterministic: cut `i` is planned with seed `seed + i` (and `+ 1000·attempt`
//! on a retry), whatever happened to the other cuts.

pub mod retime;
pub mod world;

use std::ops::Range;
use std::time::{Duration, Instant};

use nalgebra::{DMatrix, Matrix2};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::reproduce::{Policy, PolicyKind};
use splice_rrt::{
    Constraint, DiscreteMotionValidator, EqualityFunction, IterationLimit, Path, Problem,
    RealVectorSpace, Replanner, Simplifier, SimplifyParams, StateBatch, ValidityChecker,
};

use crate::arm::{ArmChecker, Checking, RobotMotion, TiltFunction, Upright};
use crate::classify::{Classification, SegmentClassifier, SegmentKind};
use crate::defaults;
use crate::error::{HybridError, Result};
pub use world::Touch;
use world::{Borrowed, World, touch};

/// Which cuts are re-planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Replan {
    /// Every cut (the paper).
    #[default]
    All,
    /// Only cuts whose GP path collides (faster, closer to the demonstrations).
    Colliding,
}

/// Which object is carried after the grasp.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Carry {
    /// The object whose frame is the tightest (largest precision) at the last step of the first
    /// kept segment (the grasp dwell), attached from the grasp's start in that segment on (the
    /// first step where the frame's precision reaches
    /// [`defaults::GRASP_PRECISION_FRACTION`] of its peak there).
    #[default]
    Auto,
    /// This object, attached as `Auto` attaches, in the first kept segment at whose end its
    /// frame is the tightest.
    Object(String),
    /// Nothing is carried.
    Nothing,
}

/// When the tool's pitch and roll are handed to the planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltParams {
    /// Held by the demonstrations below this tilt standard deviation (rad).
    pub held_std_dev: f64,
    /// Tolerance of the handed constraint (rad).
    pub tolerance: f64,
    /// Widest tolerance handed over (rad).
    pub max_tolerance: f64,
    /// World up.
    pub up: [f64; 3],
    /// The carried object's up axis in the tool frame, as the demonstrations held it: the
    /// constraint keeps it within the tolerance of world up, so the tilt is the object's. `None`:
    /// the tool axis that points up at the cut's reference step, i.e. the GP path's orientation
    /// there, which a per-joint policy may have tilted a few hundredths of a radian from the
    /// demonstrations' (averaging joint angles is not averaging orientations).
    pub axis: Option<[f64; 3]>,
}

impl Default for TiltParams {
    fn default() -> Self {
        Self {
            held_std_dev: defaults::TILT_HELD_STD_DEV,
            tolerance: defaults::TILT_TOLERANCE,
            max_tolerance: defaults::TILT_MAX_TOLERANCE,
            up: [0.0, 0.0, 1.0],
            axis: None,
        }
    }
}

/// Settings of the [`Splicer`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpliceParams {
    /// How steps are classified.
    pub classifier: SegmentClassifier,
    /// Which cuts are re-planned.
    pub replan: Replan,
    /// Seed of cut 0 (cut i: seed + i).
    pub seed: u64,
    /// RRT-Connect iterations per cut.
    pub iterations: u64,
    /// Planning attempts per cut.
    pub attempts: usize,
    /// Largest joint-space step between checked states (rad).
    pub max_step: f64,
    /// The orientation rule.
    pub tilt: TiltParams,
    /// Which object is carried.
    pub carry: Carry,
    /// Which collision checker plans and checks ([`Checking::Auto`]: the vectorised one where
    /// it builds). Both give the same answers, so the same reproductions; only the speed
    /// differs.
    pub checking: Checking,
}

impl Default for SpliceParams {
    fn default() -> Self {
        Self {
            classifier: SegmentClassifier::default(),
            replan: Replan::All,
            seed: 0,
            iterations: defaults::PLAN_ITERATIONS,
            attempts: defaults::PLAN_ATTEMPTS,
            max_step: defaults::PLAN_MAX_STEP,
            tilt: TiltParams::default(),
            carry: Carry::Auto,
            checking: Checking::Auto,
        }
    }
}

/// Where a trajectory row comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The GP policy, unchanged.
    Kept,
    /// A re-timed planned path.
    Planned,
}

impl Source {
    /// `kept` or `planned` (the trajectory CSV's `source`).
    pub fn as_str(self) -> &'static str {
        match self {
            Source::Kept => "kept",
            Source::Planned => "planned",
        }
    }
}

/// One row of the spliced trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryStep {
    /// Time (s).
    pub t: f64,
    /// Joint angles.
    pub q: Vec<f64>,
    /// Kept or planned.
    pub source: Source,
}

/// The orientation constraint a cut was planned under.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldTilt {
    /// The reference configuration (the last step of the kept segment before the cut).
    pub reference_step: usize,
    /// The tilt's standard deviation there (rad).
    pub std_dev: f64,
    /// The tolerance handed over (rad).
    pub tolerance: f64,
    /// Whether the tolerance was widened beyond [`TiltParams::tolerance`] because the cut's
    /// end is tilted from the reference.
    pub relaxed: bool,
    /// Where the widening starts when only the cut's end needed it: the cut is planned in two
    /// pieces, up to this step with [`TiltParams::tolerance`] and from it with `tolerance`, so
    /// that the widened tolerance is spent near the tilted end only. Each piece is re-timed on
    /// its own, so the motion is at rest for an instant at this step (as at a
    /// [`TiltDecision::HeldUntil`] split). `None`: one piece.
    pub widened_from: Option<usize>,
}

/// What was decided about the tool's orientation for a cut.
#[derive(Debug, Clone, PartialEq)]
pub enum TiltDecision {
    /// Planned under the constraint.
    Held(HeldTilt),
    /// No kept segment before the cut.
    NoReference,
    /// The demonstrations did not hold it (standard deviation, rad).
    NotHeld {
        /// The tilt's standard deviation at the reference (rad).
        std_dev: f64,
    },
    /// Held, but the cut ends tilted further than the widest tolerance, and no step of the GP
    /// path splits it into a held part and a free rest.
    EndTilted {
        /// The cut end's tilt from the reference (rad).
        tilt: f64,
        /// The tilt's standard deviation at the reference (rad).
        std_dev: f64,
    },
    /// Held up to step `until`, where the GP path leaves the tolerance on its way to the cut's
    /// tilted end; planned without the constraint from there (the motion stops at `until`).
    HeldUntil {
        /// The constraint of the held part.
        held: HeldTilt,
        /// The step that splits the cut.
        until: usize,
        /// The cut end's tilt from the reference (rad).
        end_tilt: f64,
    },
}

/// A planned cut.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// The anchors: planned from this step to that one.
    pub anchors: (usize, usize),
    /// The orientation decision.
    pub tilt: TiltDecision,
    /// Waypoints of the simplified path.
    pub waypoints: usize,
    /// Its joint-space length (rad).
    pub length: f64,
    /// Attempts it took.
    pub attempts: usize,
    /// Largest velocity jump at the cut's two junctions (rad/s, max over joints): the planned
    /// motion starts and ends at rest, so this is the kept side's speed there.
    pub junction_speed_jump: f64,
    /// Whether the carried object was attached.
    pub carrying: bool,
}

/// Why a segment is infeasible.
#[derive(Debug, Clone, PartialEq)]
pub enum Infeasible {
    /// The configuration the cut starts from collides.
    StartCollides {
        /// The step.
        step: usize,
        /// Who touches what.
        touch: Touch,
    },
    /// The configuration the cut ends at collides.
    EndCollides {
        /// The step.
        step: usize,
        /// Who touches what.
        touch: Touch,
    },
    /// A kept segment's GP path collides.
    KeptCollides {
        /// The first colliding step (or the step a colliding motion starts from).
        step: usize,
        /// Who touches what.
        touch: Option<Touch>,
    },
    /// No path within the budget.
    NoPath {
        /// Iterations per attempt.
        iterations: u64,
        /// Attempts.
        attempts: usize,
    },
    /// An anchor is outside the joint limits or the planner refused the problem.
    Refused {
        /// Why.
        reason: String,
    },
}

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Infeasible::StartCollides { step, touch } => {
                write!(f, "its start configuration (step {step}) collides: {touch}")
            }
            Infeasible::EndCollides { step, touch } => {
                write!(f, "its end configuration (step {step}) collides: {touch}")
            }
            Infeasible::KeptCollides { step, touch } => match touch {
                Some(t) => write!(f, "the kept GP path collides at step {step}: {t}"),
                None => write!(
                    f,
                    "the kept GP path collides between steps {step} and {}",
                    step + 1
                ),
            },
            Infeasible::NoPath {
                iterations,
                attempts,
            } => write!(
                f,
                "no collision-free path within {iterations} iterations × {attempts} attempts"
            ),
            Infeasible::Refused { reason } => write!(f, "the planner refused it: {reason}"),
        }
    }
}

/// What happened to a segment.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Returned unchanged (a kept segment, or a cut whose GP path is free under
    /// [`Replan::Colliding`]).
    Kept,
    /// Re-planned.
    Planned(Planned),
    /// No trajectory through it.
    Infeasible(Infeasible),
}

/// One segment of the reproduction.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentReport {
    /// Its index.
    pub index: usize,
    /// Its steps.
    pub steps: Range<usize>,
    /// How the classifier saw it.
    pub kind: SegmentKind,
    /// What happened.
    pub outcome: Outcome,
}

/// Where the time went.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timings {
    /// GP reproduction (zero when the policy was given).
    pub gp: Duration,
    /// Classification.
    pub classify: Duration,
    /// Planning and simplification, with the collision checks of kept segments and anchors.
    pub plan: Duration,
    /// Re-timing and the re-timed paths' checks.
    pub retime: Duration,
}

/// A hybrid reproduction.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproduction {
    /// The spliced trajectory, one row per step; `None` when a segment is infeasible.
    pub trajectory: Option<Vec<TrajectoryStep>>,
    /// Every segment, in order.
    pub segments: Vec<SegmentReport>,
    /// The classification the segments came from.
    pub classification: Classification,
    /// The carried object and the step it is attached from.
    pub carried: Option<(String, usize)>,
    /// Where the time went.
    pub timings: Timings,
}

impl Reproduction {
    /// The first infeasible segment, if any.
    pub fn infeasible(&self) -> Option<(&SegmentReport, &Infeasible)> {
        self.segments.iter().find_map(|s| match &s.outcome {
            Outcome::Infeasible(why) => Some((s, why)),
            _ => None,
        })
    }
}

/// The hybrid splicer, generic over the planner (module docs).
#[derive(Debug, Clone)]
pub struct Splicer<P> {
    planner: P,
    params: SpliceParams,
}

impl<P: Replanner> Splicer<P> {
    /// A splicer with this planner and these settings.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] for a `max_step` or tilt parameter that is not finite
    /// and > 0, or zero iterations or attempts.
    pub fn new(planner: P, params: SpliceParams) -> Result<Self> {
        let t = &params.tilt;
        for (name, v) in [
            ("max_step", params.max_step),
            ("tilt.held_std_dev", t.held_std_dev),
            ("tilt.tolerance", t.tolerance),
            ("tilt.max_tolerance", t.max_tolerance),
            ("iterations", params.iterations as f64),
            ("attempts", params.attempts as f64),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(HybridError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(Self { planner, params })
    }

    /// The settings.
    pub fn params(&self) -> &SpliceParams {
        &self.params
    }

    /// Splices a policy reproduced with `robot` in `scene` (module docs).
    ///
    /// # Errors
    /// [`HybridError::Classify`] for a robot-free policy or one the classifier refuses;
    /// [`HybridError::DimensionMismatch`] when the policy's configurations do not have the
    /// robot's joint count; [`HybridError::Kinematics`] for a scene that does not validate.
    /// An infeasible segment is not an error ([`Reproduction::infeasible`]).
    pub fn splice(
        &mut self,
        robot: &Robot,
        scene: &Scene,
        policy: &Policy,
    ) -> Result<Reproduction> {
        let dof = robot.chain.dof();
        if policy.kind != PolicyKind::Robot {
            return Err(HybridError::Classify {
                step: 0,
                channel: 0,
                reason: "the hybrid splicer needs a robot policy (joint angles)".into(),
            });
        }
        if let Some(st) = policy.steps.iter().find(|s| s.mean.len() != dof) {
            return Err(HybridError::DimensionMismatch {
                what: "policy configuration (robot dof)",
                expected: dof,
                got: st.mean.len(),
            });
        }
        let mut timings = Timings::default();
        let started = Instant::now();
        let classification = self
            .params
            .classifier
            .classify(policy, Some(&robot.chain))?;
        timings.classify = started.elapsed();

        let started = Instant::now();
        let steps = policy.steps.len();
        let q: Vec<&[f64]> = policy.steps.iter().map(|s| s.mean.as_slice()).collect();
        let frames: Vec<String> = policy
            .steps
            .first()
            .map(|s| s.frames.iter().map(|f| f.object.clone()).collect())
            .unwrap_or_default();
        let carried = self.carried(policy, &classification);
        let world = World::checked(
            robot,
            scene,
            &frames,
            carried.as_ref().map(|(name, k)| (name.as_str(), q[*k])),
            self.params.checking,
        )?;
        let attach = carried.as_ref().map(|c| c.1);
        let mut gp = Path::new(dof);
        for s in &q {
            gp.push(s);
        }
        let mut trajectory = gp.clone();
        let mut sources = vec![Source::Kept; steps];
        let mut segments = Vec::with_capacity(classification.segments.len());
        let mut retime_time = Duration::ZERO;
        for (index, seg) in classification.segments.iter().enumerate() {
            let outcome = match seg.kind {
                SegmentKind::Kept => match self.check_kept(&world, attach, &q, seg.steps.clone()) {
                    Some(why) => Outcome::Infeasible(why),
                    None => Outcome::Kept,
                },
                SegmentKind::Cut => {
                    let from = seg.steps.start.saturating_sub(1);
                    let to = seg.steps.end.min(steps - 1);
                    let (outcome, path, rt) = self.cut(
                        robot,
                        policy,
                        &world,
                        attach,
                        &classification,
                        index,
                        from,
                        to,
                    );
                    retime_time += rt;
                    if let Some(path) = path {
                        // Bit-for-bit anchors: `Path::splice` refuses anything else.
                        match trajectory.splice(from..=to, &path) {
                            Ok(t) => {
                                trajectory = t;
                                for s in &mut sources[from + 1..to] {
                                    *s = Source::Planned;
                                }
                            }
                            Err(e) => {
                                return Err(HybridError::Classify {
                                    step: from,
                                    channel: 0,
                                    reason: format!("splicing the planned path failed: {e}"),
                                });
                            }
                        }
                    }
                    outcome
                }
            };
            segments.push(SegmentReport {
                index,
                steps: seg.steps.clone(),
                kind: seg.kind,
                outcome,
            });
        }
        timings.retime = retime_time;
        timings.plan = started.elapsed().saturating_sub(retime_time);
        let feasible = !segments
            .iter()
            .any(|s| matches!(s.outcome, Outcome::Infeasible(_)));
        let trajectory = feasible.then(|| {
            policy
                .steps
                .iter()
                .zip(trajectory.states())
                .zip(&sources)
                .map(|((st, q), &source)| TrajectoryStep {
                    t: st.time,
                    q: q.to_vec(),
                    source,
                })
                .collect()
        });
        Ok(Reproduction {
            trajectory,
            segments,
            classification,
            carried,
            timings,
        })
    }

    /// The carried object and the step it is attached from ([`Carry`]).
    fn carried(&self, policy: &Policy, cl: &Classification) -> Option<(String, usize)> {
        let wanted = match &self.params.carry {
            Carry::Nothing => return None,
            Carry::Auto => None,
            Carry::Object(name) => Some(name.as_str()),
        };
        cl.segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Kept)
            .find_map(|s| {
                let last = s.steps.end - 1;
                // The tightest frame there: the joint policy may be tighter still (a wrist
                // angle all demonstrations share), but it is no object.
                let frame = policy.steps[last]
                    .frames
                    .iter()
                    .max_by(|a, b| a.precision_trace.total_cmp(&b.precision_trace))?;
                if wanted.is_some_and(|w| w != frame.object) {
                    return None;
                }
                Some((
                    frame.object.clone(),
                    grasp_step(policy, s.steps.clone(), &frame.object),
                ))
            })
    }

    /// Checks a kept segment's states and the motions between them.
    fn check_kept(
        &self,
        world: &World,
        attach: Option<usize>,
        q: &[&[f64]],
        steps: Range<usize>,
    ) -> Option<Infeasible> {
        let motion = DiscreteMotionValidator::with_max_step(self.params.max_step).ok()?;
        let mut scratch = vec![0.0; q.first().map_or(0, |s| s.len())];
        for k in steps.clone() {
            let checker = world.at(k, attach);
            if !checker.is_valid(q[k]) {
                return Some(Infeasible::KeptCollides {
                    step: k,
                    touch: touch(checker, q[k]),
                });
            }
            if k + 1 < steps.end && !motion_free(&motion, checker, q[k], q[k + 1], &mut scratch) {
                return Some(Infeasible::KeptCollides {
                    step: k,
                    touch: None,
                });
            }
        }
        None
    }

    /// Plans one cut from step `from` to step `to`: the outcome and the re-timed path (anchors
    /// included) when it was re-planned, and the time spent re-timing.
    #[allow(clippy::too_many_arguments)]
    fn cut(
        &mut self,
        robot: &Robot,
        policy: &Policy,
        world: &World,
        attach: Option<usize>,
        cl: &Classification,
        index: usize,
        from: usize,
        to: usize,
    ) -> (Outcome, Option<Path>, Duration) {
        match self.try_cut(robot, policy, world, attach, cl, index, from, to) {
            Ok(Some((planned, path, rt))) => (Outcome::Planned(planned), Some(path), rt),
            Ok(None) => (Outcome::Kept, None, Duration::ZERO),
            Err(why) => (Outcome::Infeasible(why), None, Duration::ZERO),
        }
    }

    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn try_cut(
        &mut self,
        robot: &Robot,
        policy: &Policy,
        world: &World,
        attach: Option<usize>,
        cl: &Classification,
        index: usize,
        from: usize,
        to: usize,
    ) -> std::result::Result<Option<(Planned, Path, Duration)>, Infeasible> {
        let q = |k: usize| policy.steps[k].mean.as_slice();
        let checker = world.at(from, attach);
        let carrying = world.carrying.is_some() && attach.is_some_and(|a| from >= a);
        if let Some(touch) = touch(checker, q(from)) {
            return Err(Infeasible::StartCollides { step: from, touch });
        }
        if let Some(touch) = touch(checker, q(to)) {
            return Err(Infeasible::EndCollides { step: to, touch });
        }
        let refused = |e: &dyn std::fmt::Display| Infeasible::Refused {
            reason: e.to_string(),
        };
        let motion = DiscreteMotionValidator::with_max_step(self.params.max_step)
            .map_err(|e| refused(&e))?;
        // The planner checks the same rule in batches when the checker is vectorised.
        let rule = checker.motion_rule(motion);
        if to <= from + 1 {
            // Nothing between the anchors: the GP motion between them is all there is.
            let mut scratch = vec![0.0; q(from).len()];
            return if motion_free(&motion, checker, q(from), q(to), &mut scratch) {
                Ok(None)
            } else {
                Err(Infeasible::KeptCollides {
                    step: from,
                    touch: None,
                })
            };
        }
        if self.params.replan == Replan::Colliding {
            let mut scratch = vec![0.0; q(from).len()];
            let free = (from..to).all(|k| {
                checker.is_valid(q(k + 1))
                    && motion_free(&motion, checker, q(k), q(k + 1), &mut scratch)
            });
            if free {
                return Ok(None);
            }
        }
        let tilt = self.tilt_decision(robot, policy, cl, checker, index, from, to);
        // The pieces planned: the whole cut (two pieces when its end alone needs a widened
        // tolerance), or, when the cut ends tilted on purpose, the held part up to where the GP
        // path leaves the tolerance and the free rest.
        let (tilt, pieces) = match tilt {
            TiltDecision::Held(h) => {
                let pieces = self.held_pieces(from, to, &h);
                (TiltDecision::Held(h), pieces)
            }
            TiltDecision::EndTilted { tilt, std_dev } => {
                match self.split_point(robot, policy, checker, from, to, std_dev) {
                    Some((until, held)) => {
                        let mut pieces = self.held_pieces(from, until, &held);
                        pieces.push((until, to, None));
                        let decision = TiltDecision::HeldUntil {
                            held,
                            until,
                            end_tilt: tilt,
                        };
                        (decision, pieces)
                    }
                    None => (
                        TiltDecision::EndTilted { tilt, std_dev },
                        vec![(from, to, None)],
                    ),
                }
            }
            other => (other, vec![(from, to, None)]),
        };
        let mut path: Option<Path> = None;
        let (mut waypoints, mut length, mut attempts, mut rt) = (0, 0.0, 0, Duration::ZERO);
        for (a, b, held) in pieces {
            let times: Vec<f64> = (a..=b).map(|k| policy.steps[k].time).collect();
            let space = limits_space(robot).map_err(|e| refused(&e))?;
            let base = Problem::new(space, Borrowed(checker), q(a).to_vec(), q(b).to_vec())
                .map_err(|e| refused(&e))?
                .with_motion_validator(rule)
                .with_range_fraction(defaults::ROBOT_RANGE_AS_EXTENT_FRACTION)
                .map_err(|e| refused(&e))?;
            let piece = match held {
                Some(h) => {
                    // Projected onto the reference's orientation (on the GP path, so the
                    // anchors are on the manifold), accepted by the tilt the task measures.
                    let reference = q(h.reference_step);
                    let c = TiltFunction::new(&robot.chain, reference, self.params.tilt.up)
                        .and_then(|f| Upright::new(f, h.tolerance))
                        .and_then(|c| Ok(c.accepting(self.tilt_function(robot, reference)?)))
                        .map_err(|e| refused(&e))?;
                    let p = base.with_constraint(c).map_err(|e| refused(&e))?;
                    self.plan(&p, index, &times)?
                }
                None => self.plan(&base, index, &times)?,
            };
            waypoints += piece.1;
            length += piece.2;
            attempts = attempts.max(piece.3);
            rt += piece.4;
            path = Some(match path {
                None => piece.0,
                Some(p) => p.join(&piece.0).map_err(|e| refused(&e))?,
            });
        }
        let path = path.ok_or_else(|| refused(&"nothing was planned"))?;
        let times: Vec<f64> = (from..=to).map(|k| policy.steps[k].time).collect();
        let planned = (path, waypoints, length, attempts, rt);
        let (path, waypoints, length, attempts, rt) = planned;
        let inbound = from
            .checked_sub(1)
            .map(|p| (q(p), policy.steps[from].time - policy.steps[p].time));
        let outbound = (to + 1 < policy.steps.len())
            .then(|| (q(to + 1), policy.steps[to + 1].time - policy.steps[to].time));
        let junction_speed_jump = junction_jump(&path, &times, inbound, outbound);
        Ok(Some((
            Planned {
                anchors: (from, to),
                tilt,
                waypoints,
                length,
                attempts,
                junction_speed_jump,
                carrying,
            },
            path,
            rt,
        )))
    }

    /// Plans, simplifies and re-times one problem, retrying with new seeds when the re-timed
    /// path does not pass the problem's checks. Returns the re-timed path, the simplified
    /// path's waypoint count and length, the attempts and the re-timing time.
    #[allow(clippy::type_complexity)]
    fn plan<C: Constraint + Sync>(
        &mut self,
        problem: &Problem<RealVectorSpace, Borrowed<'_>, C, RobotMotion>,
        index: usize,
        times: &[f64],
    ) -> std::result::Result<(Path, usize, f64, usize, Duration), Infeasible> {
        let mut retime_time = Duration::ZERO;
        for attempt in 0..self.params.attempts {
            let seed = self
                .params
                .seed
                .wrapping_add(index as u64)
                .wrapping_add(1000 * attempt as u64);
            self.planner.set_seed(seed);
            let solution = self
                .planner
                .replan(problem, &IterationLimit(self.params.iterations))
                .map_err(|e| Infeasible::Refused {
                    reason: e.to_string(),
                })?;
            if !solution.is_exact() {
                continue;
            }
            let mut path = solution.path;
            Simplifier::new(SimplifyParams {
                seed,
                ..SimplifyParams::default()
            })
            .simplify(problem, &mut path);
            let started = Instant::now();
            let timed = retime::retime(&path, times);
            // The discrete checks may miss a graze between two checked states; the returned
            // motion's collisions are verified again at a finer resolution (the constraint,
            // smooth and with a margin, at the problem's).
            let ok = timed.check(problem).is_ok() && {
                let checker = problem.checker().0;
                let mut scratch = vec![0.0; timed.dimension()];
                match DiscreteMotionValidator::with_max_step(
                    self.params.max_step / defaults::VERIFY_REFINEMENT,
                ) {
                    Ok(fine) => timed
                        .states()
                        .zip(timed.states().skip(1))
                        .all(|(a, b)| motion_free(&fine, checker, a, b, &mut scratch)),
                    Err(_) => false,
                }
            };
            retime_time += started.elapsed();
            if ok {
                let length = path
                    .states()
                    .zip(path.states().skip(1))
                    .map(|(a, b)| {
                        a.iter()
                            .zip(b)
                            .map(|(x, y)| (x - y) * (x - y))
                            .sum::<f64>()
                            .sqrt()
                    })
                    .sum();
                return Ok((timed, path.len(), length, attempt + 1, retime_time));
            }
        }
        Err(Infeasible::NoPath {
            iterations: self.params.iterations,
            attempts: self.params.attempts,
        })
    }

    /// The tilt of the carried object's up axis ([`TiltParams::axis`]), or of the tool axis
    /// that points up at `q_ref`.
    fn tilt_function(&self, robot: &Robot, q_ref: &[f64]) -> Result<TiltFunction> {
        let p = &self.params.tilt;
        match p.axis {
            Some(axis) => TiltFunction::with_axis(&robot.chain, axis, p.up),
            None => TiltFunction::new(&robot.chain, q_ref, p.up),
        }
    }

    /// Whether to hand the tool's pitch and roll to the planner for the cut after segment
    /// `index − 1` (module docs).
    #[allow(clippy::too_many_arguments)]
    fn tilt_decision(
        &self,
        robot: &Robot,
        policy: &Policy,
        cl: &Classification,
        checker: &ArmChecker,
        index: usize,
        from: usize,
        to: usize,
    ) -> TiltDecision {
        let before_is_kept = index
            .checked_sub(1)
            .and_then(|i| cl.segments.get(i))
            .is_some_and(|s| s.kind == SegmentKind::Kept);
        if !before_is_kept {
            return TiltDecision::NoReference;
        }
        let p = &self.params.tilt;
        let reference = &policy.steps[from];
        let Ok(f) = self.tilt_function(robot, &reference.mean) else {
            return TiltDecision::NoReference;
        };
        let std_dev = tilt_std_dev(&f, &reference.mean, &reference.cov);
        if std_dev.is_nan() || std_dev > p.held_std_dev {
            return TiltDecision::NotHeld { std_dev };
        }
        let end_tilt = f.tilt(&policy.steps[to].mean);
        let tolerance = p
            .tolerance
            .max(end_tilt.max(f.tilt(&reference.mean)) + defaults::TILT_EDGE_MARGIN);
        if tolerance > p.max_tolerance {
            return TiltDecision::EndTilted {
                tilt: end_tilt,
                std_dev,
            };
        }
        TiltDecision::Held(HeldTilt {
            reference_step: from,
            std_dev,
            tolerance,
            relaxed: tolerance > p.tolerance,
            widened_from: self.widening_start(&f, policy, checker, from, to, tolerance),
        })
    }

    /// Where a held piece `from..=to` planned with a widened `tolerance` starts to need it, when
    /// only its end does: the latest collision-free GP step that fits without the widening.
    /// Every state of a piece may use its tolerance (simplified shortcuts bulge up to it), so a
    /// widening for the end alone applied to the whole piece let the planned cup tilt past the
    /// task's tolerance in the middle of the carry. The GP path may leave the tolerance before
    /// that step: the planner does not follow it (its states are projected onto the
    /// reference's orientation), only the split step must fit. `None` when the tolerance is not
    /// widened, when the reference itself needs it (then it is needed all along), or when no
    /// step splits the piece.
    fn widening_start(
        &self,
        f: &TiltFunction,
        policy: &Policy,
        checker: &ArmChecker,
        from: usize,
        to: usize,
        tolerance: f64,
    ) -> Option<usize> {
        let p = &self.params.tilt;
        let fits =
            |k: usize| f.tilt(&policy.steps[k].mean) + defaults::TILT_EDGE_MARGIN <= p.tolerance;
        if tolerance <= p.tolerance || !fits(from) {
            return None;
        }
        free_steps_before(checker, policy, from, to - 1, to).find(|&k| fits(k))
    }

    /// The pieces a held cut `from..=to` is planned in: one, or two when the tolerance is
    /// widened for its end only ([`HeldTilt::widened_from`]).
    fn held_pieces(&self, from: usize, to: usize, h: &HeldTilt) -> Vec<Piece> {
        match h.widened_from {
            Some(w) => {
                let strict = HeldTilt {
                    tolerance: self.params.tilt.tolerance,
                    relaxed: false,
                    widened_from: None,
                    ..h.clone()
                };
                vec![(from, w, Some(strict)), (w, to, Some(h.clone()))]
            }
            None => vec![(from, to, Some(h.clone()))],
        }
    }
}

impl<P: Replanner> Splicer<P> {
    /// Where a held cut whose end is tilted splits: the demonstrations start turning the tool
    /// where the GP path's tilt first exceeds the widest tolerance; the split is the latest
    /// collision-free step before that whose tilt needs no widening of the tolerance (else the
    /// latest within the widest tolerance, relaxed), with at least one step on each side.
    #[allow(clippy::too_many_arguments)]
    fn split_point(
        &self,
        robot: &Robot,
        policy: &Policy,
        checker: &ArmChecker,
        from: usize,
        to: usize,
        std_dev: f64,
    ) -> Option<(usize, HeldTilt)> {
        let p = &self.params.tilt;
        let f = self.tilt_function(robot, &policy.steps[from].mean).ok()?;
        let tilt_at = |k: usize| f.tilt(&policy.steps[k].mean);
        let turn = (from + 1..=to).find(|&k| tilt_at(k) > p.max_tolerance)?;
        let candidates = || free_steps_before(checker, policy, from, turn, to);
        // First choice: an end that fits the tolerance without widening it, so that the held
        // piece keeps the tolerance all along (a widened one applies to every step of it).
        let until = candidates()
            .find(|&k| tilt_at(k) + defaults::TILT_EDGE_MARGIN <= p.tolerance)
            .or_else(|| {
                candidates().find(|&k| tilt_at(k) + defaults::TILT_EDGE_MARGIN <= p.max_tolerance)
            })?;
        let tilt = f.tilt(&policy.steps[until].mean);
        let tolerance = p
            .tolerance
            .max(tilt.max(f.tilt(&policy.steps[from].mean)) + defaults::TILT_EDGE_MARGIN);
        Some((
            until,
            HeldTilt {
                reference_step: from,
                std_dev,
                tolerance,
                relaxed: tolerance > p.tolerance,
                widened_from: self.widening_start(&f, policy, checker, from, until, tolerance),
            },
        ))
    }
}

/// A piece of a cut planned on its own: its anchor steps and, when held, its constraint.
type Piece = (usize, usize, Option<HeldTilt>);

/// The steps of the cut `from..=to` before step `before` where it may be split, latest first:
/// collision-free on the GP path, with at least one step on each side.
fn free_steps_before<'a>(
    checker: &'a ArmChecker,
    policy: &'a Policy,
    from: usize,
    before: usize,
    to: usize,
) -> impl Iterator<Item = usize> + 'a {
    (from + 2..before)
        .rev()
        .filter(move |&k| k + 2 <= to && checker.is_valid(&policy.steps[k].mean))
}

/// The tilt's standard deviation at `q` (rad): the larger principal value of `F Σ Fᵀ`, with `F`
/// the tilt function's 2 × n Jacobian. NaN when it cannot be computed.
pub fn tilt_std_dev(f: &TiltFunction, q: &[f64], cov: &DMatrix<f64>) -> f64 {
    let n = q.len();
    if cov.nrows() != n || cov.ncols() != n {
        return f64::NAN;
    }
    let mut jac = vec![0.0; 2 * n];
    f.jacobian(q, &mut jac);
    let fm = DMatrix::from_row_slice(2, n, &jac);
    let c = &fm * cov * fm.transpose();
    let m = Matrix2::new(c[(0, 0)], c[(0, 1)], c[(1, 0)], c[(1, 1)]);
    let e = m.symmetric_eigenvalues();
    e.max().max(0.0).sqrt()
}

/// The joint limits as a state space.
fn limits_space(robot: &Robot) -> splice_rrt::Result<RealVectorSpace> {
    let limits = robot.chain.limits();
    RealVectorSpace::new(
        limits.iter().map(|l| l.lo).collect(),
        limits.iter().map(|l| l.hi).collect(),
    )
}

/// Whether the straight motion `a → b` is free at the validator's resolution (`b` included).
/// The states are checked in batches of [`splice_rrt::BATCH_LANES`] ([`ValidityChecker::all_valid`]: in
/// SIMD lanes with a vectorised checker, state by state without one); the answer does not
/// depend on it.
fn motion_free(
    motion: &DiscreteMotionValidator,
    checker: &ArmChecker,
    a: &[f64],
    b: &[f64],
    scratch: &mut [f64],
) -> bool {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    let n = (d / motion.max_step()).ceil().max(1.0) as usize;
    let mut batch = StateBatch::new(a.len());
    for i in 1..=n {
        let u = i as f64 / n as f64;
        for ((s, x), y) in scratch.iter_mut().zip(a).zip(b) {
            *s = x + u * (y - x);
        }
        match &mut batch {
            Some(batch) => {
                batch.push(scratch);
                if batch.is_full() || i == n {
                    if !checker.all_valid(batch) {
                        return false;
                    }
                    batch.clear();
                }
            }
            None => {
                if !checker.is_valid(scratch) {
                    return false;
                }
            }
        }
    }
    true
}

/// The largest velocity jump (rad/s, max over joints) at the two junctions of a re-timed path:
/// the kept side's finite-difference velocity against the planned side's.
fn junction_jump(
    path: &Path,
    times: &[f64],
    inbound: Option<(&[f64], f64)>,
    outbound: Option<(&[f64], f64)>,
) -> f64 {
    let n = path.len();
    if n < 2 || times.len() != n {
        return 0.0;
    }
    let v = |a: &[f64], b: &[f64], dt: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| (y - x) / dt).collect()
    };
    let jump = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let mut worst: f64 = 0.0;
    if let Some((prev, dt)) = inbound {
        let kept = v(prev, path.state(0), dt);
        let planned = v(path.state(0), path.state(1), times[1] - times[0]);
        worst = worst.max(jump(&kept, &planned));
    }
    if let Some((next, dt)) = outbound {
        let kept = v(path.state(n - 1), next, dt);
        let planned = v(
            path.state(n - 2),
            path.state(n - 1),
            times[n - 1] - times[n - 2],
        );
        worst = worst.max(jump(&kept, &planned));
    }
    worst
}

/// The step the grasp begins inside the kept segment `steps` that ends holding `object`: the
/// first step where that frame's precision reaches half its largest value in the segment. The
/// segment's end is the lift, not the grasp, and the object must already count from the grasp
/// on, so that the lift itself is checked with the object in the hand (a check from the end
/// would let an obstacle beside the object go unseen while it is lifted).
fn grasp_step(policy: &Policy, steps: Range<usize>, object: &str) -> usize {
    let precision = |k: usize| {
        policy.steps[k]
            .frames
            .iter()
            .find(|f| f.object == object)
            .map_or(0.0, |f| f.precision_trace)
    };
    let last = steps.end - 1;
    let peak = steps.clone().map(precision).fold(0.0, f64::max);
    steps
        .into_iter()
        .find(|&k| precision(k) >= defaults::GRASP_PRECISION_FRACTION * peak)
        .unwrap_or(last)
}
