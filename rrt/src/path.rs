//! Paths: sequences of states in one flat buffer.

use crate::constraint::Constraint;
use crate::motion::{CheckStats, DiscreteMotionValidator, MotionValidator};
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::validity::ValidityChecker;

/// A piecewise-linear path: states of one dimension stored back to back.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Path {
    dim: usize,
    data: Vec<f64>,
}

/// Why a path failed [`Path::check`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathDefect {
    /// The path has no states.
    Empty,
    /// The first state is not the start.
    WrongStart,
    /// The last state is not the goal.
    WrongGoal,
    /// A state is invalid (out of bounds, in collision or off the constraint).
    InvalidState {
        /// Its index.
        index: usize,
    },
    /// The motion from state `edge` to state `edge + 1` is invalid.
    InvalidEdge {
        /// The index of the edge's first state.
        edge: usize,
    },
}

impl Path {
    /// An empty path of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            data: Vec::new(),
        }
    }

    /// A path from a flat buffer of states (`data.len()` must be a multiple of `dim`; a partial
    /// trailing state is dropped).
    pub fn from_flat(dim: usize, mut data: Vec<f64>) -> Self {
        match data.len().checked_div(dim) {
            Some(n) => data.truncate(n * dim),
            None => data.clear(),
        }
        Self { dim, data }
    }

    /// A path through the given states (each must have length `dim`; others are skipped).
    pub fn from_states<'a>(dim: usize, states: impl IntoIterator<Item = &'a [f64]>) -> Self {
        let mut p = Self::new(dim);
        for s in states {
            if s.len() == dim {
                p.push(s);
            }
        }
        p
    }

    /// The dimension of the states.
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// The number of states.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Whether the path has no states.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// State `i`.
    ///
    /// # Panics
    /// If `i >= len()`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.data[i * self.dim..(i + 1) * self.dim]
    }

    /// The states in order.
    pub fn states(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        self.data.chunks_exact(self.dim.max(1))
    }

    /// The flat buffer.
    pub fn as_flat(&self) -> &[f64] {
        &self.data
    }

    /// Appends a state (ignored unless its length is the dimension).
    pub fn push(&mut self, s: &[f64]) {
        if s.len() == self.dim {
            self.data.extend_from_slice(s);
        }
    }

    /// Reverses the order of the states.
    pub fn reverse(&mut self) {
        let n = self.len();
        for i in 0..n / 2 {
            for k in 0..self.dim {
                self.data.swap(i * self.dim + k, (n - 1 - i) * self.dim + k);
            }
        }
    }

    /// The states as nested vectors (for printing and JSON).
    pub fn to_vecs(&self) -> Vec<Vec<f64>> {
        self.states().map(<[f64]>::to_vec).collect()
    }

    /// The sum of the edge lengths.
    pub fn length<S: StateSpace>(&self, space: &S) -> f64 {
        // A fold from +0.0: `sum` of no edges (a one-state path) would give -0.0.
        self.states()
            .zip(self.states().skip(1))
            .fold(0.0, |l, (a, b)| l + space.distance(a, b))
    }

    /// Re-checks the path against the problem: starts at the start and ends at the goal exactly,
    /// every state valid, every edge valid under the problem's motion validator.
    ///
    /// # Errors
    /// The first [`PathDefect`] found.
    pub fn check<S, V, C, M>(&self, problem: &Problem<S, V, C, M>) -> Result<(), PathDefect>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        self.check_with(problem, problem.motion_validator())
    }

    /// As [`check`](Self::check), with the edges checked by a discrete validator whose longest
    /// segment is `max_step` (e.g. 10× finer than the problem's, for acceptance tests).
    ///
    /// # Errors
    /// The first [`PathDefect`] found ([`PathDefect::InvalidEdge`] also for a bad `max_step`).
    pub fn check_at_resolution<S, V, C, M>(
        &self,
        problem: &Problem<S, V, C, M>,
        max_step: f64,
    ) -> Result<(), PathDefect>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let mv = DiscreteMotionValidator::with_max_step(max_step)
            .map_err(|_| PathDefect::InvalidEdge { edge: 0 })?;
        self.check_with(problem, &mv)
    }

    fn check_with<S, V, C, M, M2>(
        &self,
        problem: &Problem<S, V, C, M>,
        mv: &M2,
    ) -> Result<(), PathDefect>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        M2: MotionValidator<S>,
    {
        if self.is_empty() || self.dim != problem.dimension() {
            return Err(PathDefect::Empty);
        }
        if !same(self.state(0), problem.start()) {
            return Err(PathDefect::WrongStart);
        }
        if !same(self.state(self.len() - 1), problem.goal()) {
            return Err(PathDefect::WrongGoal);
        }
        self.check_states_and_edges(problem, mv)
    }

    /// Checks states and edges only (not the endpoints).
    pub(crate) fn check_states_and_edges<S, V, C, M, M2>(
        &self,
        problem: &Problem<S, V, C, M>,
        mv: &M2,
    ) -> Result<(), PathDefect>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        M2: MotionValidator<S>,
    {
        let mut stats = CheckStats::default();
        let mut scratch = vec![0.0; self.dim];
        let checker = problem.constrained_checker();
        for (index, s) in self.states().enumerate() {
            if !problem.is_valid(s, &mut stats) {
                return Err(PathDefect::InvalidState { index });
            }
        }
        for (edge, (a, b)) in self.states().zip(self.states().skip(1)).enumerate() {
            if !mv.check_motion(problem.space(), &checker, a, b, &mut scratch, &mut stats) {
                return Err(PathDefect::InvalidEdge { edge });
            }
        }
        Ok(())
    }

    /// Mutable access to the flat buffer for the simplifier.
    pub(crate) fn data_mut(&mut self) -> &mut Vec<f64> {
        &mut self.data
    }
}

/// Bitwise equality of states (endpoints must be exact).
fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;

    #[test]
    fn length_reverse_and_check() {
        let space = RealVectorSpace::new(vec![-2.0, -2.0], vec![2.0, 2.0]).unwrap();
        let mut p = Path::from_states(2, [&[0.0, 0.0][..], &[1.0, 0.0], &[1.0, 1.0]]);
        assert_eq!(p.len(), 3);
        assert!((p.length(&space) - 2.0).abs() < 1e-12);
        let wall = |q: &[f64]| !(q[0] > 0.4 && q[0] < 0.6 && q[1] < 0.5);
        let prob = Problem::new(space.clone(), wall, vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        assert_eq!(p.check(&prob), Err(PathDefect::InvalidEdge { edge: 0 }));
        let free = Problem::new(space, |_: &[f64]| true, vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        assert_eq!(p.check(&free), Ok(()));
        p.reverse();
        assert_eq!(p.state(0), &[1.0, 1.0]);
        assert_eq!(p.check(&free), Err(PathDefect::WrongStart));
    }
}
