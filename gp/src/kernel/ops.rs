//! Sums and products of kernels; `a + b` and `a * b` build them.

use faer::Mat;

use super::{Kernel, Points};
use crate::error::Result;
use crate::hyperparameter::{Hyperparameter, check_theta};

/// k = k1 + k2; theta is k1's followed by k2's.
#[derive(Debug, Clone, PartialEq)]
pub struct Sum<A, B> {
    /// First term.
    pub k1: A,
    /// Second term.
    pub k2: B,
}

/// k = k1 · k2 (elementwise on Gram matrices); theta is k1's followed by k2's.
#[derive(Debug, Clone, PartialEq)]
pub struct Product<A, B> {
    /// First factor.
    pub k1: A,
    /// Second factor.
    pub k2: B,
}

impl<A, B> Sum<A, B> {
    /// `k1 + k2`.
    pub fn new(k1: A, k2: B) -> Self {
        Self { k1, k2 }
    }
}

impl<A, B> Product<A, B> {
    /// `k1 * k2`.
    pub fn new(k1: A, k2: B) -> Self {
        Self { k1, k2 }
    }
}

/// Splits theta between two kernels, checking the total length first so that a failure leaves
/// both unchanged.
fn set_pair<A: Kernel, B: Kernel>(k1: &mut A, k2: &mut B, theta: &[f64]) -> Result<()> {
    let n1 = k1.n_free();
    check_theta(theta, n1 + k2.n_free())?;
    k1.set_theta(&theta[..n1])?;
    k2.set_theta(&theta[n1..])
}

fn hyper_pair<A: Kernel, B: Kernel>(k1: &A, k2: &B) -> Vec<Hyperparameter> {
    let mut h = k1.hyperparameters();
    h.extend(k2.hyperparameters());
    h
}

impl<A: Kernel, B: Kernel> Kernel for Sum<A, B> {
    fn scaled(&self, variance: f64, length: f64) -> Result<Self> {
        Ok(Self::new(
            self.k1.scaled(variance, length)?,
            self.k2.scaled(variance, length)?,
        ))
    }
    fn hyperparameters(&self) -> Vec<Hyperparameter> {
        hyper_pair(&self.k1, &self.k2)
    }
    fn set_theta(&mut self, theta: &[f64]) -> Result<()> {
        set_pair(&mut self.k1, &mut self.k2, theta)
    }
    fn check_input_dim(&self, d: usize) -> Result<()> {
        self.k1.check_input_dim(d)?;
        self.k2.check_input_dim(d)
    }
    fn eval(&self, a: &[f64], b: &[f64]) -> f64 {
        self.k1.eval(a, b) + self.k2.eval(a, b)
    }
    fn gram_points(&self, x: &Points) -> Mat<f64> {
        self.k1.gram_points(x) + self.k2.gram_points(x)
    }
    fn cross_points(&self, x: &Points, y: &Points) -> Mat<f64> {
        self.k1.cross_points(x, y) + self.k2.cross_points(x, y)
    }
    fn diag_points(&self, x: &Points) -> Vec<f64> {
        let b = self.k2.diag_points(x);
        self.k1
            .diag_points(x)
            .iter()
            .zip(&b)
            .map(|(p, q)| p + q)
            .collect()
    }
    fn gram_with_grad_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        sum_grads(
            self.k1.gram_with_grad_points(x),
            self.k2.gram_with_grad_points(x),
        )
    }
    fn gram_with_grad_lower_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        sum_grads(
            self.k1.gram_with_grad_lower_points(x),
            self.k2.gram_with_grad_lower_points(x),
        )
    }
    fn is_stationary(&self) -> bool {
        self.k1.is_stationary() && self.k2.is_stationary()
    }
    fn has_white_noise(&self) -> bool {
        self.k1.has_white_noise() || self.k2.has_white_noise()
    }
}

/// a ∘= b, column by column.
fn hadamard_in_place(a: &mut Mat<f64>, b: &Mat<f64>) {
    for j in 0..a.ncols() {
        a.col_as_slice_mut(j)
            .iter_mut()
            .zip(b.col_as_slice(j))
            .for_each(|(p, q)| *p *= q);
    }
}

/// a += b, column by column.
fn add_in_place(a: &mut Mat<f64>, b: &Mat<f64>) {
    for j in 0..a.ncols() {
        a.col_as_slice_mut(j)
            .iter_mut()
            .zip(b.col_as_slice(j))
            .for_each(|(p, q)| *p += q);
    }
}

fn hadamard(mut a: Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    hadamard_in_place(&mut a, b);
    a
}

fn sum_grads(
    (mut ka, mut ga): (Mat<f64>, Vec<Mat<f64>>),
    (kb, gb): (Mat<f64>, Vec<Mat<f64>>),
) -> (Mat<f64>, Vec<Mat<f64>>) {
    add_in_place(&mut ka, &kb);
    ga.extend(gb);
    (ka, ga)
}

/// Gram matrix and gradients of c · k from k's: d/d ln c = c·K (if c is free), c·dK for the rest;
/// the constant's entry comes first when it is the first factor.
fn scaled_grads(
    c: f64,
    c_free: bool,
    (mut k, mut g): (Mat<f64>, Vec<Mat<f64>>),
    constant_first: bool,
) -> (Mat<f64>, Vec<Mat<f64>>) {
    let scale = |m: &mut Mat<f64>| {
        for j in 0..m.ncols() {
            m.col_as_slice_mut(j).iter_mut().for_each(|v| *v *= c);
        }
    };
    scale(&mut k);
    g.iter_mut().for_each(scale);
    if c_free {
        if constant_first {
            g.insert(0, k.clone());
        } else {
            g.push(k.clone());
        }
    }
    (k, g)
}

fn product_grads(
    (mut ka, mut ga): (Mat<f64>, Vec<Mat<f64>>),
    (kb, mut gb): (Mat<f64>, Vec<Mat<f64>>),
) -> (Mat<f64>, Vec<Mat<f64>>) {
    ga.iter_mut().for_each(|g| hadamard_in_place(g, &kb));
    gb.iter_mut().for_each(|g| hadamard_in_place(g, &ka));
    hadamard_in_place(&mut ka, &kb);
    ga.extend(gb);
    (ka, ga)
}

impl<A: Kernel, B: Kernel> Kernel for Product<A, B> {
    fn scaled(&self, variance: f64, length: f64) -> Result<Self> {
        Ok(Self::new(
            self.k1.scaled(variance, length)?,
            self.k2.scaled(variance, length)?,
        ))
    }
    fn hyperparameters(&self) -> Vec<Hyperparameter> {
        hyper_pair(&self.k1, &self.k2)
    }
    fn set_theta(&mut self, theta: &[f64]) -> Result<()> {
        set_pair(&mut self.k1, &mut self.k2, theta)
    }
    fn check_input_dim(&self, d: usize) -> Result<()> {
        self.k1.check_input_dim(d)?;
        self.k2.check_input_dim(d)
    }
    fn state_space_form(&self) -> Option<super::StateSpaceForm> {
        super::StateSpaceForm::product(self.k1.state_space_form()?, self.k2.state_space_form()?)
    }
    fn eval(&self, a: &[f64], b: &[f64]) -> f64 {
        self.k1.eval(a, b) * self.k2.eval(a, b)
    }
    fn gram_points(&self, x: &Points) -> Mat<f64> {
        hadamard(self.k1.gram_points(x), &self.k2.gram_points(x))
    }
    fn cross_points(&self, x: &Points, y: &Points) -> Mat<f64> {
        hadamard(self.k1.cross_points(x, y), &self.k2.cross_points(x, y))
    }
    fn diag_points(&self, x: &Points) -> Vec<f64> {
        let b = self.k2.diag_points(x);
        self.k1
            .diag_points(x)
            .iter()
            .zip(&b)
            .map(|(p, q)| p * q)
            .collect()
    }
    fn gram_with_grad_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        product_grads(
            self.k1.gram_with_grad_points(x),
            self.k2.gram_with_grad_points(x),
        )
    }
    fn gram_with_grad_lower_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        // c · k: scale instead of two elementwise products (the paper's σ_f² · SE)
        if let Some(c) = self.k1.constant_value() {
            return scaled_grads(
                c,
                self.k1.n_free() == 1,
                self.k2.gram_with_grad_lower_points(x),
                true,
            );
        }
        if let Some(c) = self.k2.constant_value() {
            return scaled_grads(
                c,
                self.k2.n_free() == 1,
                self.k1.gram_with_grad_lower_points(x),
                false,
            );
        }
        product_grads(
            self.k1.gram_with_grad_lower_points(x),
            self.k2.gram_with_grad_lower_points(x),
        )
    }
    fn is_stationary(&self) -> bool {
        self.k1.is_stationary() && self.k2.is_stationary()
    }
    fn has_white_noise(&self) -> bool {
        self.k1.has_white_noise() || self.k2.has_white_noise()
    }
}

/// `a + b` and `a * b` for every kernel type of this crate.
macro_rules! kernel_ops {
    ($($ty:ident $(<$($g:ident),*>)?),*) => {$(
        impl<Rhs: Kernel $($(, $g: Kernel)*)?> std::ops::Add<Rhs> for super::$ty $(<$($g),*>)? {
            type Output = Sum<Self, Rhs>;
            fn add(self, rhs: Rhs) -> Self::Output {
                Sum::new(self, rhs)
            }
        }
        impl<Rhs: Kernel $($(, $g: Kernel)*)?> std::ops::Mul<Rhs> for super::$ty $(<$($g),*>)? {
            type Output = Product<Self, Rhs>;
            fn mul(self, rhs: Rhs) -> Self::Output {
                Product::new(self, rhs)
            }
        }
    )*};
}

kernel_ops!(Constant, White, SquaredExponential, Matern32, Matern52, Sum<A, B>, Product<A, B>);
