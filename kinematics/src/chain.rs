//! [`SerialChain`]: an immutable serial chain with precomputed constant transforms.
//!
//! Internally every actuated joint moves about (or along) the local z axis of an *internal
//! joint frame*: an arbitrary URDF axis `a` is handled by folding a constant rotation `A`
//! (with `A·z = a`) into the transform before the joint and `Aᵀ` into the one after it. So one
//! joint costs one 3×3 product plus a cheap z rotation, and the Jacobian columns are read off the
//! internal frames' z axes.

use nalgebra::{Isometry3, Matrix3, Matrix3xX, Matrix6xX, Translation3, UnitQuaternion, Vector3};

use crate::Pose;
use crate::defaults::MAX_DOF;
use crate::error::{KinError, Result};
use crate::frame::{Frame, rotation_z_to};
use crate::joint::{DhConvention, DhRow, Joint, JointKind, JointLimit};
use crate::kinematics::Kinematics;

/// Entries within this of 0 or ±1 make a rotation a signed permutation (cos(π/2) ≈ 6e-17).
const PERM_TOL: f64 = 1e-15;

/// Motion of an actuated joint about/along the internal z axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Motion {
    Revolute,
    Prismatic,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointData {
    /// From the previous internal frame (after its motion) to this joint's internal frame at q = 0.
    pub(crate) pre: Frame,
    pub(crate) motion: Motion,
    /// From this internal frame to the reported link frame.
    pub(crate) link: Frame,
    pub(crate) link_identity: bool,
    /// `pre`'s rotation as a signed permutation, when it is one (the usual case for URDF rpy in
    /// multiples of π/2 and DH twists of 0, ±π/2, π): composition then needs no multiplications.
    pub(crate) pre_perm: Option<[(usize, f64); 3]>,
}

/// An immutable serial chain of revolute and prismatic joints.
///
/// Build it from URDF-style [`Joint`]s ([`SerialChain::from_joints`]), from a DH table
/// ([`SerialChain::from_dh`]) or from a URDF file ([`crate::urdf`]). It implements
/// [`Kinematics`]; every method takes `&self`, so one chain serves many threads.
///
/// Frames: the *link frame* of joint i is the frame of its child link (URDF) or DH frame i; the
/// tool frame is the chain's end. All poses are in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain {
    pub(crate) joints: Vec<JointData>,
    pub(crate) tool: Frame,
    limits: Vec<JointLimit>,
    joint_names: Vec<String>,
    link_names: Vec<String>,
}

fn check_frame(iso: &Isometry3<f64>, index: usize) -> Result<()> {
    let finite = iso.translation.vector.iter().all(|x| x.is_finite())
        && iso.rotation.coords.iter().all(|x| x.is_finite());
    if finite {
        Ok(())
    } else {
        Err(KinError::InvalidModel {
            what: "joint origin",
            index,
            reason: "not finite",
        })
    }
}

impl SerialChain {
    /// Builds a chain from URDF-style joints in order from the base, followed by a constant
    /// `tool` transform from the last link frame.
    ///
    /// Fixed joints are folded into their neighbours (their child links are not reported as
    /// separate frames).
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for a non-finite origin or axis, a zero axis or invalid limits
    /// (NaN or lo > hi); [`KinError::TooManyJoints`] beyond [`MAX_DOF`].
    pub fn from_joints(
        base_name: &str,
        joints: &[Joint],
        tool: Isometry3<f64>,
        tool_name: &str,
    ) -> Result<Self> {
        let mut out = Vec::new();
        let mut limits = Vec::new();
        let mut joint_names = Vec::new();
        let mut link_names = vec![base_name.to_owned()];
        // Constant transform accumulated since the last actuated joint's internal frame.
        let mut acc = Frame::IDENTITY;
        for (i, j) in joints.iter().enumerate() {
            check_frame(&j.origin, i)?;
            acc = acc.mul(&Frame::from_iso(&j.origin));
            if j.kind == JointKind::Fixed {
                continue;
            }
            let a = j.axis.into_inner();
            if !a.iter().all(|x| x.is_finite()) || (a.norm() - 1.0).abs() > 1e-6 {
                return Err(KinError::InvalidModel {
                    what: "joint axis",
                    index: i,
                    reason: "not a finite unit vector",
                });
            }
            if !j.limit.is_valid() {
                return Err(KinError::InvalidModel {
                    what: "joint limit",
                    index: i,
                    reason: "NaN or lower bound above upper bound",
                });
            }
            let rot = rotation_z_to(&a);
            let align = Frame {
                r: rot,
                p: Vector3::zeros(),
            };
            let pre = acc.mul(&align);
            let link = align.inverse();
            out.push(JointData {
                pre_perm: pre.as_signed_permutation(PERM_TOL),
                pre,
                motion: if j.kind == JointKind::Revolute {
                    Motion::Revolute
                } else {
                    Motion::Prismatic
                },
                link_identity: link.is_identity(1e-15),
                link,
            });
            acc = link;
            limits.push(j.limit);
            joint_names.push(j.name.clone());
            link_names.push(j.child_link.clone());
        }
        check_frame(&tool, joints.len())?;
        let tool = acc.mul(&Frame::from_iso(&tool));
        link_names.push(tool_name.to_owned());
        Self::finish(out, tool, limits, joint_names, link_names)
    }

    /// Builds a chain from a DH table, followed by a constant `tool` transform from the last DH
    /// frame (for the modified convention: from the last joint's frame).
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for non-finite parameters or invalid limits;
    /// [`KinError::TooManyJoints`] beyond [`MAX_DOF`].
    pub fn from_dh(rows: &[DhRow], convention: DhConvention, tool: Isometry3<f64>) -> Result<Self> {
        let mut joints = Vec::new();
        let mut limits = Vec::new();
        let mut joint_names = Vec::new();
        let mut link_names = vec!["base".to_owned()];
        let mut acc = Frame::IDENTITY;
        let rx = |alpha: f64| Frame::from_iso(&Isometry3::rotation(Vector3::x() * alpha));
        let rz = |theta: f64| Frame::from_iso(&Isometry3::rotation(Vector3::z() * theta));
        let tx = |a: f64| Frame::from_iso(&Isometry3::translation(a, 0.0, 0.0));
        let tz = |d: f64| Frame::from_iso(&Isometry3::translation(0.0, 0.0, d));
        for (i, row) in rows.iter().enumerate() {
            if ![row.a, row.d, row.alpha, row.theta_offset]
                .iter()
                .all(|x| x.is_finite())
            {
                return Err(KinError::InvalidModel {
                    what: "DH parameter",
                    index: i,
                    reason: "not finite",
                });
            }
            if !row.limit.is_valid() {
                return Err(KinError::InvalidModel {
                    what: "joint limit",
                    index: i,
                    reason: "NaN or lower bound above upper bound",
                });
            }
            // (pre-motion constant, motion, post-motion constant up to the reported frame)
            let (pre, motion, post) = match (convention, row.kind) {
                (DhConvention::Standard, JointKind::Revolute) => (
                    rz(row.theta_offset),
                    Some(Motion::Revolute),
                    tz(row.d).mul(&tx(row.a)).mul(&rx(row.alpha)),
                ),
                (DhConvention::Standard, JointKind::Prismatic) => (
                    rz(row.theta_offset).mul(&tz(row.d)),
                    Some(Motion::Prismatic),
                    tx(row.a).mul(&rx(row.alpha)),
                ),
                (DhConvention::Standard, JointKind::Fixed) => (
                    rz(row.theta_offset)
                        .mul(&tz(row.d))
                        .mul(&tx(row.a))
                        .mul(&rx(row.alpha)),
                    None,
                    Frame::IDENTITY,
                ),
                (DhConvention::Modified, JointKind::Revolute) => (
                    rx(row.alpha).mul(&tx(row.a)).mul(&rz(row.theta_offset)),
                    Some(Motion::Revolute),
                    tz(row.d),
                ),
                (DhConvention::Modified, JointKind::Prismatic) => (
                    rx(row.alpha)
                        .mul(&tx(row.a))
                        .mul(&rz(row.theta_offset))
                        .mul(&tz(row.d)),
                    Some(Motion::Prismatic),
                    Frame::IDENTITY,
                ),
                (DhConvention::Modified, JointKind::Fixed) => (
                    rx(row.alpha)
                        .mul(&tx(row.a))
                        .mul(&rz(row.theta_offset))
                        .mul(&tz(row.d)),
                    None,
                    Frame::IDENTITY,
                ),
            };
            acc = acc.mul(&pre);
            let Some(motion) = motion else { continue };
            joints.push(JointData {
                pre_perm: acc.as_signed_permutation(PERM_TOL),
                pre: acc,
                motion,
                link_identity: post.is_identity(0.0),
                link: post,
            });
            acc = post;
            limits.push(row.limit);
            joint_names.push(format!("joint{}", joints.len()));
            link_names.push(format!("link{}", joints.len()));
        }
        check_frame(&tool, rows.len())?;
        let tool = acc.mul(&Frame::from_iso(&tool));
        link_names.push("tool".to_owned());
        Self::finish(joints, tool, limits, joint_names, link_names)
    }

    fn finish(
        joints: Vec<JointData>,
        tool: Frame,
        limits: Vec<JointLimit>,
        joint_names: Vec<String>,
        link_names: Vec<String>,
    ) -> Result<Self> {
        if joints.len() > MAX_DOF {
            return Err(KinError::TooManyJoints {
                dof: joints.len(),
                max: MAX_DOF,
            });
        }
        Ok(Self {
            joints,
            tool,
            limits,
            joint_names,
            link_names,
        })
    }

    /// Renames the joints and links (e.g. to the names of a robot's URDF).
    ///
    /// # Errors
    /// [`KinError::ShapeMismatch`] when the lengths are not `dof` and `dof + 2`.
    pub fn with_names(mut self, joint_names: Vec<String>, link_names: Vec<String>) -> Result<Self> {
        if joint_names.len() != self.dof() {
            return Err(KinError::ShapeMismatch {
                what: "joint names",
                expected: self.dof(),
                got: joint_names.len(),
            });
        }
        if link_names.len() != self.dof() + 2 {
            return Err(KinError::ShapeMismatch {
                what: "link names",
                expected: self.dof() + 2,
                got: link_names.len(),
            });
        }
        self.joint_names = joint_names;
        self.link_names = link_names;
        Ok(self)
    }

    /// The same chain with other joint limits.
    ///
    /// # Errors
    /// [`KinError::ShapeMismatch`] for a wrong count, [`KinError::InvalidModel`] for an invalid limit.
    pub fn with_limits(mut self, limits: &[JointLimit]) -> Result<Self> {
        if limits.len() != self.dof() {
            return Err(KinError::ShapeMismatch {
                what: "limits",
                expected: self.dof(),
                got: limits.len(),
            });
        }
        if let Some(index) = limits.iter().position(|l| !l.is_valid()) {
            return Err(KinError::InvalidModel {
                what: "joint limit",
                index,
                reason: "NaN or lower bound above upper bound",
            });
        }
        self.limits = limits.to_vec();
        Ok(self)
    }

    /// Joint names, one per degree of freedom.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Link names: the base, the child link of each joint, then the tool frame (`dof + 2`).
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// Checks length and finiteness of `q`.
    #[inline]
    pub(crate) fn validate(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.joints.len() {
            return Err(KinError::DofMismatch {
                expected: self.joints.len(),
                got: q.len(),
            });
        }
        for (index, &value) in q.iter().enumerate() {
            if !value.is_finite() {
                return Err(KinError::NonFinite { index, value });
            }
        }
        Ok(())
    }

    /// Walks the chain, calling `f(i, internal_frame_i)` after each joint's motion; returns the
    /// tool frame. `q` must already be validated.
    #[inline(always)]
    pub(crate) fn walk<F: FnMut(usize, &Frame)>(&self, q: &[f64], mut f: F) -> Frame {
        let mut cur = Frame::IDENTITY;
        for (i, (j, &qi)) in self.joints.iter().zip(q).enumerate() {
            cur = match (j.motion, &j.pre_perm) {
                (Motion::Revolute, Some(perm)) => {
                    let (s, c) = crate::trig::sin_cos(qi);
                    cur.mul_perm_rot_z(perm, &j.pre.p, c, s)
                }
                (Motion::Revolute, None) => {
                    let (s, c) = crate::trig::sin_cos(qi);
                    cur.mul(&j.pre).rot_z(c, s)
                }
                (Motion::Prismatic, Some(perm)) => cur.mul_perm(perm, &j.pre.p).trans_z(qi),
                (Motion::Prismatic, None) => cur.mul(&j.pre).trans_z(qi),
            };
            f(i, &cur);
        }
        cur.mul(&self.tool)
    }

    /// Tool frame (fast form).
    #[inline]
    pub(crate) fn tool_frame(&self, q: &[f64]) -> Frame {
        self.walk(q, |_, _| {})
    }

    /// Internal frames of all bodies: `out[0]` = base, `out[1..=dof]` = internal joint frames,
    /// `out[dof + 1]` = tool. `q` must be validated and `out.len() >= dof + 2`.
    #[inline]
    pub(crate) fn body_frames(&self, q: &[f64], out: &mut [Frame]) {
        out[0] = Frame::IDENTITY;
        let n = self.joints.len();
        let tool = self.walk(q, |i, f| out[i + 1] = *f);
        out[n + 1] = tool;
    }

    /// Offset from internal body frame `body` (as in [`Self::body_frames`]) to its reported
    /// link frame.
    pub(crate) fn body_offset(&self, body: usize) -> Frame {
        if body == 0 || body > self.joints.len() {
            Frame::IDENTITY
        } else {
            self.joints[body - 1].link
        }
    }
}

impl Kinematics for SerialChain {
    fn dof(&self) -> usize {
        self.joints.len()
    }

    fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    fn forward(&self, q: &[f64]) -> Result<Pose> {
        self.validate(q)?;
        Ok(self.tool_frame(q).to_iso())
    }

    fn frames_into(&self, q: &[f64], out: &mut [Pose]) -> Result<()> {
        self.validate(q)?;
        let n = self.joints.len();
        if out.len() != n + 1 {
            return Err(KinError::BufferSize {
                what: "frames",
                expected: n + 1,
                got: out.len(),
            });
        }
        let tool = self.walk(q, |i, f| {
            let j = &self.joints[i];
            out[i] = if j.link_identity { *f } else { f.mul(&j.link) }.to_iso();
        });
        out[n] = tool.to_iso();
        Ok(())
    }

    fn jacobian_into(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Result<Pose> {
        let tool = self.linear_columns(q, out.ncols(), "jacobian columns", |i, lin, ang| {
            let mut col = out.column_mut(i);
            col[0] = lin.x;
            col[1] = lin.y;
            col[2] = lin.z;
            col[3] = ang.x;
            col[4] = ang.y;
            col[5] = ang.z;
        })?;
        Ok(tool.to_iso())
    }

    fn position_jacobian_into(&self, q: &[f64], out: &mut Matrix3xX<f64>) -> Result<Pose> {
        let tool =
            self.linear_columns(q, out.ncols(), "position jacobian columns", |i, lin, _| {
                out.set_column(i, &lin);
            })?;
        Ok(tool.to_iso())
    }
}

impl SerialChain {
    /// The geometric Jacobian's columns: for each joint its linear part (`z × (p_tool − o)` for
    /// a revolute joint, `z` for a prismatic one) and angular part (`z`, or zero), handed to
    /// `write` with the joint index; returns the tool frame. Checks `q` and the buffer width.
    #[inline]
    fn linear_columns(
        &self,
        q: &[f64],
        columns: usize,
        what: &'static str,
        mut write: impl FnMut(usize, Vector3<f64>, Vector3<f64>),
    ) -> Result<Frame> {
        self.validate(q)?;
        let n = self.joints.len();
        if columns != n {
            return Err(KinError::BufferSize {
                what,
                expected: n,
                got: columns,
            });
        }
        let mut z = [Vector3::zeros(); MAX_DOF];
        let mut o = [Vector3::zeros(); MAX_DOF];
        let tool = self.walk(q, |i, f| {
            z[i] = f.r.column(2).into_owned();
            o[i] = f.p;
        });
        for (i, j) in self.joints.iter().enumerate() {
            match j.motion {
                Motion::Revolute => write(i, z[i].cross(&(tool.p - o[i])), z[i]),
                Motion::Prismatic => write(i, z[i], Vector3::zeros()),
            }
        }
        Ok(tool)
    }
}

/// `Isometry3` from a translation and URDF roll-pitch-yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
pub fn pose_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Rotation matrix of a pose (handy for tests and checks).
pub fn rotation_matrix(pose: &Pose) -> Matrix3<f64> {
    pose.rotation.to_rotation_matrix().into_inner()
}
