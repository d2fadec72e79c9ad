//! A fitted channel model that also names its hyperparameters, so the skill can record them:
//! the boxed [`Regressor`] of [`splice_gp::FitSpec::erased`] hides them.

use faer::MatRef;
use serde::{Deserialize, Serialize};
use splice_gp::{ExactGp, FitSpec, Kernel, LengthScaleKernel, PaperKernel, Regressor};
use splice_hetero_gp::{HeteroError, HeteroGp};

/// One fitted hyperparameter, for the record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NamedValue {
    /// Its name (`constant_value`, `length_scale`, `noise_variance`; the heteroscedastic model
    /// prefixes `mean.` for the mean GP, on standardised targets, and `noise.` for the log-noise
    /// GP, and adds `y_scale`, the standardisation).
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// A fitted model that names its hyperparameters.
pub(crate) trait Fitted: Regressor + Send + Sync {
    fn hyperparameters(&self) -> Vec<NamedValue>;
}

fn exact<K: Kernel>(gp: &ExactGp<K>, prefix: &str) -> Vec<NamedValue> {
    let mut out: Vec<NamedValue> = gp
        .kernel()
        .hyperparameters()
        .into_iter()
        .flat_map(|h| {
            let many = h.values.len() > 1;
            h.values
                .into_iter()
                .enumerate()
                .map(move |(i, value)| NamedValue {
                    name: if many {
                        format!("{prefix}{}.{i}", h.name)
                    } else {
                        format!("{prefix}{}", h.name)
                    },
                    value,
                })
        })
        .collect();
    if let Some(value) = gp.noise_variance() {
        out.push(NamedValue {
            name: format!("{prefix}noise_variance"),
            value,
        });
    }
    out
}

impl<K: Kernel + 'static> Fitted for ExactGp<K> {
    fn hyperparameters(&self) -> Vec<NamedValue> {
        exact(self, "")
    }
}

impl<B: LengthScaleKernel + 'static> Fitted for HeteroGp<B>
where
    HeteroGp<B>: Send + Sync,
    PaperKernel<B>: Kernel,
{
    fn hyperparameters(&self) -> Vec<NamedValue> {
        let mut out = exact(self.mean_gp(), "mean.");
        out.extend(exact(self.noise_gp(), "noise."));
        out.push(NamedValue {
            name: "y_scale".into(),
            value: self.y_scale(),
        });
        out
    }
}

/// A spec whose model is boxed as [`Fitted`] and whose error is a [`HeteroError`].
pub(crate) struct Recorded<S>(pub(crate) S);

impl<S> FitSpec for Recorded<S>
where
    S: FitSpec,
    S::Model: Fitted + 'static,
    HeteroError: From<S::Error>,
{
    type Model = Box<dyn Fitted>;
    type Error = HeteroError;

    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<Self::Model, HeteroError> {
        Ok(Box::new(self.0.fit(x, y)?))
    }
}
