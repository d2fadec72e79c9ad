//! The skill's frames placed in a new scene: each object's rotation A' and position o', and the
//! frame's step estimate moved into world coordinates, N(A'μ + o', A'ΣA'ᵀ) (method notes §2.1,
//! §2.6).

use nalgebra::{DMatrix, DVector};
use splice_kinematics::Scene;

use crate::error::ReproduceError;
use crate::estimates::{StepEstimate, StepModel};
use crate::product::Gaussian;

/// One frame of the model whose object the scene has.
#[derive(Debug, Clone)]
pub(crate) struct Placed {
    /// Index of the frame in the model.
    pub(crate) frame: usize,
    /// The object's name.
    pub(crate) object: String,
    /// A' (d × d): the object's rotation, identity when it has none.
    pub(crate) rotation: DMatrix<f64>,
    /// o' (d): the object's position.
    pub(crate) origin: DVector<f64>,
}

impl Placed {
    /// The frame's estimate in world coordinates: N(A'μ + o', A'ΣA'ᵀ), Σ the total covariance.
    pub(crate) fn world(&self, e: &StepEstimate) -> Gaussian {
        let a = &self.rotation;
        let mean = a * DVector::from_column_slice(&e.mean) + &self.origin;
        let cov = a * e.total_cov() * a.transpose();
        Gaussian::new(mean, (&cov + cov.transpose()) * 0.5)
    }
}

impl Placed {
    /// A world point seen in the frame's coordinates: A'ᵀ(x − o').
    pub(crate) fn local(&self, x: &DVector<f64>) -> Vec<f64> {
        (self.rotation.transpose() * (x - &self.origin))
            .iter()
            .copied()
            .collect()
    }
}

/// Each model frame's step-0 value for a start at world position `x0` (`None` for frames the
/// scene lacks), in the model's frame order.
pub(crate) fn start_values(
    model: &StepModel,
    placed: &[Placed],
    x0: &DVector<f64>,
) -> Vec<Option<Vec<f64>>> {
    let mut out = vec![None; model.frames().len()];
    for p in placed {
        out[p.frame] = Some(p.local(x0));
    }
    out
}

/// The model's frames whose object the scene has, and the names of those it lacks (in the
/// model's order). Scene objects the model does not know are ignored.
///
/// # Errors
/// [`ReproduceError::ObjectDimension`] for an object whose position has a different dimension
/// than the frames, [`ReproduceError::BadObject`] for a non-finite position or a bad orientation.
pub(crate) fn place(
    model: &StepModel,
    scene: &Scene,
) -> Result<(Vec<Placed>, Vec<String>), ReproduceError> {
    let mut placed = Vec::new();
    let mut skipped = Vec::new();
    for (frame, f) in model.frames().iter().enumerate() {
        let Some(o) = scene.object(&f.object) else {
            skipped.push(f.object.clone());
            continue;
        };
        let dim = f.steps[0].dim();
        let bad = |reason: String| ReproduceError::BadObject {
            object: o.name.clone(),
            reason,
        };
        if o.position.len() != dim {
            return Err(ReproduceError::ObjectDimension {
                object: o.name.clone(),
                expected: dim,
                got: o.position.len(),
            });
        }
        if o.position.iter().any(|x| !x.is_finite()) {
            return Err(bad(format!("position {:?} is not finite", o.position)));
        }
        let orientation = o.orientation();
        let rotation = if orientation.is_given() {
            if dim != 3 {
                return Err(bad(format!(
                    "an orientation needs a 3-D position, got {dim}-D"
                )));
            }
            let r = orientation.rotation().map_err(bad)?.to_rotation_matrix();
            DMatrix::from_iterator(3, 3, r.matrix().iter().copied())
        } else {
            DMatrix::identity(dim, dim)
        };
        placed.push(Placed {
            frame,
            object: f.object.clone(),
            rotation,
            origin: DVector::from_column_slice(&o.position),
        });
    }
    Ok((placed, skipped))
}
