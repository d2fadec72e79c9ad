//! Batches of states for checkers that test several states at once (SIMD lanes): the
//! [`StateBatch`] a motion validator fills, and the one-by-one fallback every checker gets.
//!
//! [`ValidityChecker::all_valid`] takes a batch; its default asks [`ValidityChecker::is_valid`]
//! state by state, so every checker, closure or wrapper accepts batches, and a checker that can
//! do better (the robot's vectorised sphere checker) overrides it. Wrappers (the planners'
//! watch, the constraint) forward batches, so a vectorised checker stays vectorised behind them.

use crate::validity::ValidityChecker;

/// States per batch: 8, the lanes of the vectorised sphere checker (one AVX register of `f32`,
/// two SSE registers).
pub const BATCH_LANES: usize = 8;

/// Largest state dimension a batch holds; motion validators fall back to one state at a time
/// above it.
pub const MAX_BATCH_DIM: usize = 16;

/// Up to [`BATCH_LANES`] states of one dimension, stored coordinate by coordinate (structure of
/// arrays): `lanes()[j][l]` is coordinate `j` of state `l`. Lanes past [`len`](Self::len) hold
/// copies of state 0 (never garbage), so a checker may compute all lanes and ignore those.
#[derive(Debug, Clone, PartialEq)]
pub struct StateBatch {
    dim: usize,
    len: usize,
    soa: [[f64; BATCH_LANES]; MAX_BATCH_DIM],
}

impl StateBatch {
    /// An empty batch of `dim`-dimensional states; `None` unless `1 <= dim <= MAX_BATCH_DIM`.
    #[inline]
    pub fn new(dim: usize) -> Option<Self> {
        if !(1..=MAX_BATCH_DIM).contains(&dim) {
            return None;
        }
        Some(Self {
            dim,
            len: 0,
            soa: [[0.0; BATCH_LANES]; MAX_BATCH_DIM],
        })
    }

    /// Empties the batch.
    #[inline]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Appends a state (its first `dim` coordinates); `false` when the batch is full.
    #[inline]
    pub fn push(&mut self, q: &[f64]) -> bool {
        if self.len == BATCH_LANES {
            return false;
        }
        let l = self.len;
        for (row, &x) in self.soa[..self.dim].iter_mut().zip(q) {
            if l == 0 {
                *row = [x; BATCH_LANES];
            } else {
                row[l] = x;
            }
        }
        self.len += 1;
        true
    }

    /// Appends up to `count` states (as many as there is room for) given coordinate by
    /// coordinate: `fill(j)` returns coordinate `j` for all lanes, of which the new states'
    /// lanes (`len()..len() + count`) are kept; a fixed width vectorises, where copying a
    /// run of lanes is a `memcpy` call. Returns how many were appended; as with
    /// [`push`](Self::push), the lanes past the batch's length repeat state 0.
    #[inline]
    pub fn push_lanes(
        &mut self,
        count: usize,
        mut fill: impl FnMut(usize) -> [f64; BATCH_LANES],
    ) -> usize {
        let start = self.len;
        let count = count.min(BATCH_LANES - start);
        if count == 0 {
            return 0;
        }
        let end = start + count;
        let new: [bool; BATCH_LANES] = std::array::from_fn(|l| l >= start && l < end);
        for (j, row) in self.soa[..self.dim].iter_mut().enumerate() {
            let v = fill(j);
            for l in 0..BATCH_LANES {
                row[l] = match (new[l], start == 0) {
                    (true, _) => v[l],
                    (false, true) => v[0],
                    (false, false) => row[l],
                };
            }
        }
        self.len = end;
        count
    }

    /// States in the batch.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the batch holds no state.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether the batch holds [`BATCH_LANES`] states.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.len == BATCH_LANES
    }

    /// The state dimension.
    #[inline]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The coordinates, one row of lanes per dimension (`dim` rows).
    #[inline]
    pub fn lanes(&self) -> &[[f64; BATCH_LANES]] {
        &self.soa[..self.dim]
    }

    /// Writes state `l` into `out[..dim]`.
    #[inline]
    pub fn state_into(&self, l: usize, out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(self.lanes()) {
            *o = row[l];
        }
    }
}

/// Whether every state of `batch` is valid, asking `checker` one state at a time and stopping
/// at the first invalid one (the default of [`ValidityChecker::all_valid`]).
#[inline]
pub fn each_valid<V: ValidityChecker + ?Sized>(checker: &V, batch: &StateBatch) -> bool {
    let mut q = [0.0; MAX_BATCH_DIM];
    let q = &mut q[..batch.dim()];
    (0..batch.len()).all(|l| {
        batch.state_into(l, q);
        checker.is_valid(q)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp, reason = "copies of exact values")]
    fn push_fills_lanes_and_pads_with_state_zero() {
        let mut b = StateBatch::new(2).unwrap();
        assert!(b.is_empty() && StateBatch::new(0).is_none());
        assert!(StateBatch::new(MAX_BATCH_DIM + 1).is_none());
        assert!(b.push(&[1.0, 2.0]) && b.push(&[3.0, 4.0]));
        assert_eq!(b.lanes()[0], [1.0, 3.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
        assert_eq!(b.lanes()[1][..3], [2.0, 4.0, 2.0]);
        let mut out = [0.0; 2];
        b.state_into(1, &mut out);
        assert_eq!(out, [3.0, 4.0]);
        for i in 2..BATCH_LANES {
            assert!(b.push(&[i as f64, 0.0]));
        }
        assert!(b.is_full() && !b.push(&[9.0, 9.0]));
        let below = |q: &[f64]| q[0] < 7.0;
        assert!(!each_valid(&below, &b));
        b.clear();
        assert!(b.push(&[1.0, 2.0]) && each_valid(&below, &b));
    }

    #[test]
    #[allow(clippy::float_cmp, reason = "copies of exact values")]
    fn push_lanes_appends_in_place_and_pads_as_push_does() {
        let mut b = StateBatch::new(2).unwrap();
        // Into an empty batch: the lanes past the new states repeat the first one.
        assert_eq!(b.push_lanes(3, |j| [10.0 * j as f64 + 1.0; 8]), 3);
        let filled = |j: usize| std::array::from_fn(|l| 100.0 * j as f64 + l as f64);
        let mut c = StateBatch::new(2).unwrap();
        assert_eq!(c.push_lanes(3, filled), 3);
        assert_eq!(c.lanes()[0], [0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(c.lanes()[1][..4], [100.0, 101.0, 102.0, 100.0]);
        // After a push: the new states' own lanes kept, the padding (state 0) too.
        b.clear();
        assert!(b.push(&[7.0, 8.0]));
        assert_eq!(b.push_lanes(2, filled), 2);
        assert_eq!(b.len(), 3);
        assert_eq!(b.lanes()[0], [7.0, 1.0, 2.0, 7.0, 7.0, 7.0, 7.0, 7.0]);
        // No more than there is room for.
        assert_eq!(b.push_lanes(9, filled), BATCH_LANES - 3);
        assert!(b.is_full() && b.push_lanes(1, filled) == 0);
    }
}
