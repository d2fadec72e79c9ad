//! A rigid transform stored as a rotation matrix and a translation: the fast internal form
//! (composition is 36 multiply-adds, no quaternion normalisation). Converted to
//! [`crate::Pose`] only at the API boundary.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Rotation matrix + translation. `x_parent = r * x_child + p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub(crate) r: Matrix3<f64>,
    pub(crate) p: Vector3<f64>,
}

impl Frame {
    pub(crate) const IDENTITY: Frame = Frame {
        r: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };

    #[inline(always)]
    pub(crate) fn mul(&self, o: &Frame) -> Frame {
        Frame {
            r: self.r * o.r,
            p: self.r * o.p + self.p,
        }
    }

    /// `self * P` for a rotation `P` that is a signed permutation (column j of `P` is
    /// `sign_j · e_{idx_j}`), plus the translation `t`: no multiplications for the rotation.
    #[inline(always)]
    pub(crate) fn mul_perm(&self, perm: &[(usize, f64); 3], t: &Vector3<f64>) -> Frame {
        let col = |j: usize| self.r.column(perm[j].0) * perm[j].1;
        Frame {
            r: Matrix3::from_columns(&[col(0), col(1), col(2)]),
            p: self.r * t + self.p,
        }
    }

    /// If the rotation is a signed permutation (up to `tol`), its columns as (index, sign).
    pub(crate) fn as_signed_permutation(&self, tol: f64) -> Option<[(usize, f64); 3]> {
        let mut out = [(0usize, 1.0f64); 3];
        for (j, o) in out.iter_mut().enumerate() {
            let c = self.r.column(j);
            let (i, v) = c
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
            if (v.abs() - 1.0).abs() > tol
                || c.iter().enumerate().any(|(k, x)| k != i && x.abs() > tol)
            {
                return None;
            }
            *o = (i, v.signum());
        }
        Some(out)
    }

    /// `self * Rz(angle)` given cos and sin.
    #[inline(always)]
    pub(crate) fn rot_z(&self, c: f64, s: f64) -> Frame {
        let c0 = self.r.column(0).into_owned();
        let c1 = self.r.column(1).into_owned();
        let n0 = c0 * c + c1 * s;
        let n1 = c1 * c - c0 * s;
        Frame {
            r: Matrix3::from_columns(&[n0, n1, self.r.column(2).into_owned()]),
            p: self.p,
        }
    }

    /// `self * Tz(d)`.
    #[inline(always)]
    pub(crate) fn trans_z(&self, d: f64) -> Frame {
        Frame {
            r: self.r,
            p: self.p + self.r.column(2) * d,
        }
    }

    pub(crate) fn inverse(&self) -> Frame {
        let rt = self.r.transpose();
        Frame {
            r: rt,
            p: -(rt * self.p),
        }
    }

    pub(crate) fn from_iso(iso: &Isometry3<f64>) -> Frame {
        Frame {
            r: iso.rotation.to_rotation_matrix().into_inner(),
            p: iso.translation.vector,
        }
    }

    #[inline]
    pub(crate) fn to_iso(self) -> Isometry3<f64> {
        let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.r));
        Isometry3::from_parts(Translation3::from(self.p), rot)
    }

    pub(crate) fn is_identity(&self, tol: f64) -> bool {
        (self.r - Matrix3::identity()).abs().max() <= tol && self.p.abs().max() <= tol
    }
}

/// Rotation taking +z to the unit vector `a` (the smallest such rotation; any one would do).
pub(crate) fn rotation_z_to(a: &Vector3<f64>) -> Matrix3<f64> {
    let z = Vector3::z();
    match Rotation3::rotation_between(&z, a) {
        Some(r) => r.into_inner(),
        // a = −z: rotate by π about x.
        None => Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn iso_round_trip_and_compose() {
        let a = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.3, 0.5, -0.7));
        let b = Isometry3::new(Vector3::new(-0.4, 0.2, 0.9), Vector3::new(-1.1, 0.2, 0.4));
        let f = Frame::from_iso(&a).mul(&Frame::from_iso(&b));
        let ab = a * b;
        assert_relative_eq!(
            f.to_iso().to_homogeneous(),
            ab.to_homogeneous(),
            epsilon = 1e-14
        );
        let i = f.mul(&f.inverse());
        assert!(i.is_identity(1e-14));
    }

    #[test]
    fn rot_z_and_trans_z_match_general_compose() {
        let a = Frame::from_iso(&Isometry3::new(
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(0.3, 0.5, -0.7),
        ));
        let q: f64 = 0.77;
        let rz = Frame::from_iso(&Isometry3::rotation(Vector3::z() * q));
        assert_relative_eq!(a.rot_z(q.cos(), q.sin()).r, a.mul(&rz).r, epsilon = 1e-15);
        let tz = Frame::from_iso(&Isometry3::translation(0.0, 0.0, q));
        assert_relative_eq!(a.trans_z(q).p, a.mul(&tz).p, epsilon = 1e-15);
    }

    #[test]
    fn rotation_z_to_maps_z() {
        for a in [
            Vector3::z(),
            -Vector3::z(),
            Vector3::x(),
            Vector3::new(0.3, -0.4, 0.5).normalize(),
        ] {
            assert_relative_eq!(rotation_z_to(&a) * Vector3::z(), a, epsilon = 1e-15);
        }
    }
}
