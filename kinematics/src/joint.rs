//! Joint descriptions: the input from which a [`crate::SerialChain`] is built.

use nalgebra::{Isometry3, Unit, Vector3};

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (rad).
    Revolute,
    /// Translation along the axis (m).
    Prismatic,
    /// No motion: folded into the neighbouring constant transforms when the chain is built.
    Fixed,
}

/// Position limits of one joint (rad or m). Infinite bounds mean "unlimited" (URDF `continuous`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl JointLimit {
    /// A limit `[lo, hi]`.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi }
    }

    /// No limit at all.
    pub const UNLIMITED: JointLimit = JointLimit {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// Whether `x` lies inside `[lo, hi]` (false for NaN). Both compares are made (`&`), so
    /// a loop over many values vectorises.
    #[inline]
    pub fn contains(&self, x: f64) -> bool {
        (x >= self.lo) & (x <= self.hi)
    }

    /// `x` clamped into the limit (NaN stays NaN).
    pub fn clamp(&self, x: f64) -> f64 {
        x.max(self.lo).min(self.hi)
    }

    /// Whether both bounds are finite (needed for random restarts).
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    pub(crate) fn is_valid(&self) -> bool {
        !self.lo.is_nan() && !self.hi.is_nan() && self.lo <= self.hi
    }
}

/// One joint in URDF form: `T_parent_child(q) = origin · motion(axis, q)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name (reported in errors and by the CLI).
    pub name: String,
    /// Revolute, prismatic or fixed.
    pub kind: JointKind,
    /// Constant transform from the parent link frame to the joint frame at q = 0.
    pub origin: Isometry3<f64>,
    /// Axis of motion in the joint frame (ignored for fixed joints).
    pub axis: Unit<Vector3<f64>>,
    /// Position limits (ignored for fixed joints).
    pub limit: JointLimit,
    /// Name of the child link (the link this joint moves).
    pub child_link: String,
}

impl Joint {
    /// A revolute joint about the local z axis.
    pub fn revolute(name: &str, origin: Isometry3<f64>, limit: JointLimit) -> Self {
        Self {
            name: name.to_owned(),
            kind: JointKind::Revolute,
            origin,
            axis: Vector3::z_axis(),
            limit,
            child_link: format!("{name}_link"),
        }
    }

    /// A prismatic joint along the local z axis.
    pub fn prismatic(name: &str, origin: Isometry3<f64>, limit: JointLimit) -> Self {
        Self {
            kind: JointKind::Prismatic,
            ..Self::revolute(name, origin, limit)
        }
    }

    /// A fixed joint.
    pub fn fixed(name: &str, origin: Isometry3<f64>) -> Self {
        Self {
            kind: JointKind::Fixed,
            ..Self::revolute(name, origin, JointLimit::UNLIMITED)
        }
    }

    /// The same joint with another axis.
    pub fn with_axis(mut self, axis: Unit<Vector3<f64>>) -> Self {
        self.axis = axis;
        self
    }

    /// The same joint with another child-link name.
    pub fn with_child_link(mut self, name: &str) -> Self {
        self.child_link = name.to_owned();
        self
    }
}

/// Denavit–Hartenberg convention of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal): `T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`.
    Standard,
    /// Modified (proximal, Craig): `T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`; the row of
    /// joint i holds `a_{i−1}` and `α_{i−1}`.
    Modified,
}

/// One row of a DH table. For a revolute joint θ = q + `theta_offset`; for a prismatic joint
/// d = q + `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length a (m).
    pub a: f64,
    /// Link offset d (m).
    pub d: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Constant added to the joint variable of a revolute joint (rad).
    pub theta_offset: f64,
    /// Revolute or prismatic (a `Fixed` row is a constant transform with θ = `theta_offset`).
    pub kind: JointKind,
    /// Joint limits.
    pub limit: JointLimit,
}

impl DhRow {
    /// A revolute row.
    pub const fn revolute(
        a: f64,
        d: f64,
        alpha: f64,
        theta_offset: f64,
        limit: JointLimit,
    ) -> Self {
        Self {
            a,
            d,
            alpha,
            theta_offset,
            kind: JointKind::Revolute,
            limit,
        }
    }
}
