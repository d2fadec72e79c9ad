//! Acceptance on the LfD workload: the learned noise separates constraint from free motion.

use splice_gp::FitSpec;
use splice_gp::{LengthScaleKernel, Matern52, SquaredExponential};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

use crate::common::{column, lfd, lfd_windows};

const T: usize = 100;
const CUP: [usize; 3] = [5, 6, 7];
const TRASH: [usize; 3] = [8, 9, 10];

fn noise_on_grid<B: LengthScaleKernel>(
    params: &HeteroParams<B>,
    c: usize,
) -> (Vec<f64>, HeteroGp<B>) {
    let (t, ch) = lfd();
    let model: HeteroGp<B> = params.fit(column(&t).as_ref(), &ch[c]).unwrap();
    assert_eq!(
        model.mean_gp().report().n_distinct,
        T,
        "the T-point reduction must be used"
    );
    let grid: Vec<f64> = t[..T].to_vec();
    (model.noise_variance(column(&grid).as_ref()).unwrap(), model)
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn check<B: LengthScaleKernel>(params: &HeteroParams<B>) {
    let ((g0, g1), (e0, e1)) = lfd_windows();
    let e1 = e1.min(T - 1);
    for c in CUP {
        let (r, m) = noise_on_grid::<B>(params, c);
        let (inside, start) = (mean(&r[g0..=g1]), r[0]);
        eprintln!(
            "cup c{c}: r(0) {start:.3e}, r(20..40) {inside:.3e}, ratio {:.1}, em it {} conv {}",
            start / inside,
            m.em().iterations,
            m.em().converged
        );
        assert!(
            start >= 10.0 * inside,
            "channel {c}: start {start:e}, window {inside:e}"
        );
    }
    for c in TRASH {
        let (r, m) = noise_on_grid::<B>(params, c);
        let (inside, mid) = (mean(&r[e0..=e1]), r[50]);
        eprintln!(
            "trash c{c}: r(50) {mid:.3e}, r(85..) {inside:.3e}, ratio {:.1}, em it {} conv {}",
            mid / inside,
            m.em().iterations,
            m.em().converged
        );
        assert!(
            mid >= 10.0 * inside,
            "channel {c}: step 50 {mid:e}, window {inside:e}"
        );
    }
}

/// The default picks the replicate estimator on this grid (4 demonstrations at every step).
#[test]
fn default_noise_is_ten_times_smaller_inside_the_constraint_windows() {
    check::<SquaredExponential>(&HeteroParams::default());
    let (t, ch) = lfd();
    let model: HeteroGp = HeteroParams::default()
        .fit(column(&t).as_ref(), &ch[5])
        .unwrap();
    assert_eq!(model.em().estimator, Estimator::Replicates);
}

/// Kersting's EM loop (bias-corrected closed form) separates the windows too.
#[test]
fn closed_form_em_also_separates_the_windows() {
    check::<SquaredExponential>(&HeteroParams::default().estimator(Estimator::ClosedForm));
}

/// With Matérn-5/2 kernels every GP of the loop runs in state-space form (O(T)).
#[test]
fn matern52_state_space_fits_separate_the_windows() {
    check::<Matern52>(&HeteroParams::default());
    check::<Matern52>(&HeteroParams::default().estimator(Estimator::ClosedForm));
    let (t, ch) = lfd();
    let model: HeteroGp<Matern52> = HeteroParams::default()
        .fit(column(&t).as_ref(), &ch[9])
        .unwrap();
    assert!(model.mean_gp().is_state_space() && model.noise_gp().is_state_space());
}
