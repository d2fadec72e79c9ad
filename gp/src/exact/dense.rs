//! The dense fit: the likelihood by Cholesky on the (possibly reduced) system, maximised by
//! the optimiser from the start and the seeded restarts.

use faer::MatRef;

use super::gp::{ExactGp, Factor};
use super::params::{GpParams, Reduction};
use crate::data::{check_result, validate_noise};
use crate::error::{GpError, Result};
use crate::grouped::GroupedData;
use crate::kernel::{Kernel, Points};
use crate::lml::System;
use crate::model::{FitReport, Noise};
use crate::optimize::optimize_with_restarts;

impl<K: Kernel> GpParams<K> {
    /// The dense fit of validated data with absolute parameters (see [`crate::FitSpec`] for
    /// [`GpParams`]).
    ///
    /// Inside the optimiser a failed Cholesky scores −LML = +inf (a bad step, not an abort).
    ///
    /// # References
    /// Rasmussen & Williams, GPML Alg. 2.1 and eq. 5.9.
    pub(super) fn fit_dense(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<ExactGp<K>> {
        let n = y.len();
        let mut sigma2 = match &self.noise {
            Noise::Homoscedastic { variance, bounds } => {
                if !variance.is_finite() || *variance <= 0.0 {
                    return Err(GpError::InvalidNoise {
                        index: 0,
                        value: *variance,
                    });
                }
                bounds.validate("noise_variance")?;
                *variance
            }
            Noise::Fixed(v) => {
                validate_noise(v, n)?;
                f64::NAN
            }
        };
        let prior_mean = self.prior_mean.resolve(y)?;
        let yc: Vec<f64> = y.iter().map(|v| v - prior_mean).collect();
        let system = self.build_system(x, &yc)?;
        if system.points.len() > crate::defaults::MAX_DENSE_POINTS {
            return Err(GpError::TooManyPoints {
                points: system.points.len(),
                max: crate::defaults::MAX_DENSE_POINTS,
            });
        }
        let mut kernel = self.kernel.clone();
        let nk = kernel.n_free();
        let noise_free = self.noise.is_free();
        let mut theta = kernel.theta();
        let mut bounds = kernel.bounds_log();
        if let Noise::Homoscedastic { bounds: b, .. } = &self.noise
            && let Some(bl) = b.log()
        {
            theta.push(sigma2.ln());
            bounds.push(bl);
        }
        let mut optimization = None;
        if self.optimize && !theta.is_empty() {
            let objective = |th: &[f64]| -> (f64, Vec<f64>) {
                let bad = (f64::INFINITY, vec![0.0; th.len()]);
                let mut k = kernel.clone();
                if k.set_theta(&th[..nk]).is_err() {
                    return bad;
                }
                let s2 = if noise_free { th[nk].exp() } else { sigma2 };
                match system.evaluate(&k, s2, true, noise_free, None) {
                    Ok(e) if e.lml.is_finite() => (-e.lml, e.grad.iter().map(|g| -g).collect()),
                    _ => bad,
                }
            };
            let report = optimize_with_restarts(
                &objective,
                &theta,
                &bounds,
                self.restarts,
                self.seed,
                &self.optimizer,
            )?;
            theta.clone_from(&report.best().theta);
            optimization = Some(report);
        }
        kernel.set_theta(&theta[..nk])?;
        if noise_free {
            sigma2 = theta[nk].exp();
        }
        let eval = system.evaluate(&kernel, sigma2, true, noise_free, Some(&self.jitter))?;
        check_result(&[eval.lml], "log marginal likelihood")?;
        let natural: Vec<f64> = theta.iter().map(|t| t.exp()).collect();
        check_result(&natural, "hyperparameter (theta order)")?;
        let noise = match &self.noise {
            Noise::Homoscedastic { bounds, .. } => Noise::Homoscedastic {
                variance: sigma2,
                bounds: *bounds,
            },
            Noise::Fixed(v) => Noise::Fixed(v.clone()),
        };
        let report = FitReport {
            jitter: eval.jitter,
            reduced: system.grouped.is_some(),
            n_points: n,
            n_distinct: system.points.len(),
            optimization,
        };
        Ok(ExactGp {
            kernel,
            noise,
            prior_mean,
            factor: Factor::Dense {
                l: eval.llt.L().to_owned(),
                alpha: eval.alpha,
            },
            lml: eval.lml,
            grad: eval.grad,
            report,
            system,
            jitter: self.jitter,
        })
    }

    pub(super) fn build_system(&self, x: MatRef<'_, f64>, yc: &[f64]) -> Result<System> {
        let white = self.kernel.has_white_noise();
        if self.reduction == Reduction::On && white {
            return Err(GpError::ReductionUnsupported {
                reason: "the kernel has a white-noise term; use Noise instead",
            });
        }
        let homoscedastic = matches!(self.noise, Noise::Homoscedastic { .. });
        let weights = match &self.noise {
            Noise::Fixed(v) => Some(v.as_slice()),
            Noise::Homoscedastic { .. } => None,
        };
        if self.reduction != Reduction::Off && !white {
            let g = GroupedData::from_inputs(x, yc, weights)?;
            if self.reduction == Reduction::On || g.has_repeats() {
                let noise_diag = g.group_noise();
                return Ok(System {
                    points: Points::new(g.inputs()),
                    r: g.means().to_vec(),
                    noise_diag,
                    homoscedastic,
                    grouped: Some(g),
                });
            }
        }
        Ok(self.full_system(x, yc))
    }

    /// The system on all N points, ungrouped.
    pub(super) fn full_system(&self, x: MatRef<'_, f64>, yc: &[f64]) -> System {
        let noise_diag = match &self.noise {
            Noise::Fixed(v) => v.clone(),
            Noise::Homoscedastic { .. } => vec![1.0; yc.len()],
        };
        System {
            points: Points::new(x),
            r: yc.to_vec(),
            noise_diag,
            homoscedastic: matches!(self.noise, Noise::Homoscedastic { .. }),
            grouped: None,
        }
    }
}
