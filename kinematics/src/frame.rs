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

    /// `self * o`, written out element by element (nalgebra's generic product does not fully
    /// unroll for 3 × 3 and dominated the FK time).
    #[inline(always)]
    pub(crate) fn mul(&self, o: &Frame) -> Frame {
        let a = &self.r.data.0; // column-major: a[col][row]
        let b = &o.r.data.0;
        let mut c = [[0.0; 3]; 3];
        for j in 0..3 {
            for i in 0..3 {
                c[j][i] = a[0][i] * b[j][0] + a[1][i] * b[j][1] + a[2][i] * b[j][2];
            }
        }
        Frame {
            r: Matrix3::from_data(nalgebra::ArrayStorage(c)),
            p: self.apply(&o.p),
        }
    }

    /// `r * v + p`.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let a = &self.r.data.0;
        let (x, y, z) = (v.x, v.y, v.z);
        Vector3::new(
            a[0][0] * x + a[1][0] * y + a[2][0] * z + self.p.x,
            a[0][1] * x + a[1][1] * y + a[2][1] * z + self.p.y,
            a[0][2] * x + a[1][2] * y + a[2][2] * z + self.p.z,
        )
    }

    /// `self * P` for a rotation `P` that is a signed permutation (column j of `P` is
    /// `sign_j · e_{idx_j}`), plus the translation `t`: no multiplications for the rotation.
    #[inline(always)]
    pub(crate) fn mul_perm(&self, perm: &[(usize, f64); 3], t: &Vector3<f64>) -> Frame {
        let a = &self.r.data.0;
        let col = |j: usize| {
            let (k, s) = perm[j];
            [a[k][0] * s, a[k][1] * s, a[k][2] * s]
        };
        Frame {
            r: Matrix3::from_data(nalgebra::ArrayStorage([col(0), col(1), col(2)])),
            p: self.apply(t),
        }
    }

    /// `self * P * Rz(θ)` for a signed permutation `P` (see [`Frame::mul_perm`]) and translation
    /// `t` applied before the rotation, with the signs folded into the cos/sin coefficients so
    /// the rotation's dependency chain is one multiply and one add per element.
    #[inline(always)]
    pub(crate) fn mul_perm_rot_z(
        &self,
        perm: &[(usize, f64); 3],
        t: &Vector3<f64>,
        c: f64,
        s: f64,
    ) -> Frame {
        let a = &self.r.data.0;
        let ((k0, s0), (k1, s1), (k2, s2)) = (perm[0], perm[1], perm[2]);
        let (x0, x1, x2) = (&a[k0], &a[k1], &a[k2]);
        let (u0, v0) = (s0 * c, s1 * s);
        let (u1, v1) = (s1 * c, s0 * s);
        let n0 = [
            x0[0] * u0 + x1[0] * v0,
            x0[1] * u0 + x1[1] * v0,
            x0[2] * u0 + x1[2] * v0,
        ];
        let n1 = [
            x1[0] * u1 - x0[0] * v1,
            x1[1] * u1 - x0[1] * v1,
            x1[2] * u1 - x0[2] * v1,
        ];
        let n2 = if s2 < 0.0 {
            [-x2[0], -x2[1], -x2[2]]
        } else {
            *x2
        };
        Frame {
            r: Matrix3::from_data(nalgebra::ArrayStorage([n0, n1, n2])),
            p: self.apply(t),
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
        let a = &self.r.data.0;
        let n0 = [
            a[0][0] * c + a[1][0] * s,
            a[0][1] * c + a[1][1] * s,
            a[0][2] * c + a[1][2] * s,
        ];
        let n1 = [
            a[1][0] * c - a[0][0] * s,
            a[1][1] * c - a[0][1] * s,
            a[1][2] * c - a[0][2] * s,
        ];
        Frame {
            r: Matrix3::from_data(nalgebra::ArrayStorage([n0, n1, a[2]])),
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
