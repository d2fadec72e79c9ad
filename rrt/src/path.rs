//! Paths: sequences of states in one flat buffer.

use std::ops::{Bound, RangeBounds};

use crate::Endpoint;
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

/// Why [`Path::slice`], [`Path::split_at`], [`Path::join`] or [`Path::splice`] refused.
///
/// Kept apart from [`PlanError`](crate::PlanError): these are mistakes in index arithmetic or
/// in pairing paths, not in a planning request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PathError {
    /// The range (half-open, `start..end`) is not inside the path's `0..len` states.
    #[error("states {start}..{end} are not inside a path of {len} states")]
    OutOfRange {
        /// First state of the range.
        start: usize,
        /// One past its last state.
        end: usize,
        /// The path's number of states.
        len: usize,
    },
    /// The range holds no state: a sub-path, a cut or a split needs at least one.
    #[error("the range {start}..{end} holds no state")]
    EmptyRange {
        /// First state of the range.
        start: usize,
        /// One past its last state (≤ `start`).
        end: usize,
    },
    /// The other path's states have another dimension.
    #[error("the other path has dimension {got}, expected {expected}")]
    DimensionMismatch {
        /// This path's dimension.
        expected: usize,
        /// The other path's dimension.
        got: usize,
    },
    /// An end state of the other path is not (bitwise) the state it must meet.
    #[error("the {end} of the other path is not the state it must meet exactly")]
    EndpointMismatch {
        /// Which end of the other path differs ([`Endpoint::Start`]: its first state).
        end: Endpoint,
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

    /// The sub-path of the states in `range` (`a..b` or `a..=b`; at least one state).
    ///
    /// # Errors
    /// [`PathError::EmptyRange`] or [`PathError::OutOfRange`].
    pub fn slice(&self, range: impl RangeBounds<usize>) -> Result<Path, PathError> {
        let (start, end) = self.resolve(range)?;
        Ok(Self {
            dim: self.dim,
            data: self.data[start * self.dim..end * self.dim].to_vec(),
        })
    }

    /// The path split at state `i` into states `0..=i` and `i..`: both halves hold state `i`,
    /// so each is a path on its own (its ends are states of the original) and
    /// [`join`](Self::join) restores the original.
    ///
    /// # Errors
    /// [`PathError::OutOfRange`] unless `i < len()`.
    pub fn split_at(&self, i: usize) -> Result<(Path, Path), PathError> {
        let len = self.len();
        if i >= len {
            return Err(PathError::OutOfRange {
                start: i,
                end: i + 1,
                len,
            });
        }
        Ok((self.slice(..=i)?, self.slice(i..)?))
    }

    /// This path followed by `next`, which must start at this path's last state exactly: the
    /// shared state appears once (the inverse of [`split_at`](Self::split_at)).
    ///
    /// # Errors
    /// [`PathError::DimensionMismatch`]; [`PathError::EmptyRange`] if either path is empty
    /// (there is no state to meet); [`PathError::EndpointMismatch`] with [`Endpoint::Start`] if
    /// `next` does not start where this path ends.
    pub fn join(&self, next: &Path) -> Result<Path, PathError> {
        self.check_partner(next)?;
        let n = self.len();
        if !same(next.state(0), self.state(n - 1)) {
            return Err(PathError::EndpointMismatch {
                end: Endpoint::Start,
            });
        }
        let mut data = Vec::with_capacity(self.data.len() + next.data.len() - self.dim);
        data.extend_from_slice(&self.data);
        data.extend_from_slice(&next.data[self.dim..]);
        Ok(Self {
            dim: self.dim,
            data,
        })
    }

    /// The path with the states of `range` replaced by `replacement`, whose first and last
    /// states must be (bitwise) the first and last states of `range`.
    ///
    /// The convention is the splicer's: it keeps boundary states `a` and `b`, cuts out the
    /// states `a + 1..b` between them and plans a path from state `a` to state `b`;
    /// `path.splice(a..=b, &planned)` puts it in. The boundary states are part of the range
    /// because the planned path carries them too, so nothing is duplicated and nothing is lost:
    /// the result has `len() - (b - a + 1) + replacement.len()` states and the original's first
    /// and last states. Exact equality rather than a tolerance, because the planners return
    /// their problem's start and goal bit for bit, and a path whose ends moved would not be the
    /// path that was checked.
    ///
    /// # Errors
    /// [`PathError::EmptyRange`] or [`PathError::OutOfRange`] for `range`;
    /// [`PathError::DimensionMismatch`]; [`PathError::EndpointMismatch`] naming the end of
    /// `replacement` that differs (an empty replacement: [`PathError::EmptyRange`]).
    pub fn splice(
        &self,
        range: impl RangeBounds<usize>,
        replacement: &Path,
    ) -> Result<Path, PathError> {
        let (start, end) = self.resolve(range)?;
        self.check_partner(replacement)?;
        if !same(replacement.state(0), self.state(start)) {
            return Err(PathError::EndpointMismatch {
                end: Endpoint::Start,
            });
        }
        if !same(
            replacement.state(replacement.len() - 1),
            self.state(end - 1),
        ) {
            return Err(PathError::EndpointMismatch {
                end: Endpoint::Goal,
            });
        }
        let d = self.dim;
        let mut data =
            Vec::with_capacity(self.data.len() - (end - start) * d + replacement.data.len());
        data.extend_from_slice(&self.data[..start * d]);
        data.extend_from_slice(&replacement.data);
        data.extend_from_slice(&self.data[end * d..]);
        Ok(Self { dim: d, data })
    }

    /// `range` as a non-empty half-open `start..end` inside `0..len()`.
    fn resolve(&self, range: impl RangeBounds<usize>) -> Result<(usize, usize), PathError> {
        let len = self.len();
        let start = match range.start_bound() {
            Bound::Included(&s) => Some(s),
            Bound::Excluded(&s) => s.checked_add(1),
            Bound::Unbounded => Some(0),
        };
        let end = match range.end_bound() {
            Bound::Included(&e) => e.checked_add(1),
            Bound::Excluded(&e) => Some(e),
            Bound::Unbounded => Some(len),
        };
        // An overflowing bound (`usize::MAX..=usize::MAX`) is out of range of any path.
        let (Some(start), Some(end)) = (start, end) else {
            return Err(PathError::OutOfRange {
                start: start.unwrap_or(usize::MAX),
                end: end.unwrap_or(usize::MAX),
                len,
            });
        };
        if end > len {
            return Err(PathError::OutOfRange { start, end, len });
        }
        if start >= end {
            return Err(PathError::EmptyRange { start, end });
        }
        Ok((start, end))
    }

    /// Both paths have this dimension and at least one state.
    fn check_partner(&self, other: &Path) -> Result<(), PathError> {
        if other.dim != self.dim {
            return Err(PathError::DimensionMismatch {
                expected: self.dim,
                got: other.dim,
            });
        }
        for p in [self, other] {
            if p.is_empty() {
                return Err(PathError::EmptyRange { start: 0, end: 0 });
            }
        }
        Ok(())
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
