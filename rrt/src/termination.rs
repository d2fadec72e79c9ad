//! When a planner must stop: a time limit, an iteration budget, a cancel flag, or combinations.

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A stopping rule, asked once per planner iteration.
///
/// `started` is when the solve began; `iterations` counts completed iterations. Rules are
/// combined with [`TerminationExt::or`] (stop when either says so) and [`TerminationExt::and`].
pub trait Termination {
    /// Whether the planner must stop now.
    fn should_stop(&self, started: Instant, iterations: u64) -> bool;
}

/// Stop after a wall-clock duration.
///
/// The clock is read on the first call and then every [`TimeLimit::CLOCK_STRIDE`]th call:
/// reading it costs about as much as a cheap planner iteration, and the overshoot is a few
/// iterations (microseconds). The call counter is a `Cell`, so a `TimeLimit` is not `Sync`; it
/// may be reused for several solves (one at a time).
#[derive(Debug, Clone)]
pub struct TimeLimit {
    limit: Duration,
    calls: Cell<u32>,
    /// The start of the solve this limit expired for.
    expired_for: Cell<Option<Instant>>,
}

impl TimeLimit {
    /// Calls between clock reads.
    pub const CLOCK_STRIDE: u32 = 16;

    /// A limit of `limit`.
    pub fn new(limit: Duration) -> Self {
        Self {
            limit,
            calls: Cell::new(0),
            expired_for: Cell::new(None),
        }
    }

    /// A limit in seconds (negative or NaN: zero; huge: effectively none).
    pub fn seconds(s: f64) -> Self {
        Self::new(Duration::try_from_secs_f64(s.max(0.0)).unwrap_or(Duration::MAX))
    }

    /// The limit.
    pub fn limit(&self) -> Duration {
        self.limit
    }
}

impl Termination for TimeLimit {
    #[inline]
    fn should_stop(&self, started: Instant, iterations: u64) -> bool {
        if self.expired_for.get() == Some(started) {
            return true;
        }
        let c = if iterations == 0 { 0 } else { self.calls.get() };
        self.calls.set(c.wrapping_add(1));
        if c.is_multiple_of(Self::CLOCK_STRIDE) && started.elapsed() >= self.limit {
            self.expired_for.set(Some(started));
            return true;
        }
        false
    }
}

/// Stop after a number of iterations: deterministic budgets for tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IterationLimit(pub u64);

impl Termination for IterationLimit {
    #[inline]
    fn should_stop(&self, _started: Instant, iterations: u64) -> bool {
        iterations >= self.0
    }
}

/// Stop when another thread sets the flag.
#[derive(Debug, Clone, Default)]
pub struct CancelFlag(pub Arc<AtomicBool>);

impl CancelFlag {
    /// A fresh, unset flag.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks every planner watching this flag to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

impl Termination for CancelFlag {
    #[inline]
    fn should_stop(&self, _started: Instant, _iterations: u64) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Stop when either rule says so.
#[derive(Debug, Clone)]
pub struct Either<A, B>(pub A, pub B);

impl<A: Termination, B: Termination> Termination for Either<A, B> {
    #[inline]
    fn should_stop(&self, started: Instant, iterations: u64) -> bool {
        self.0.should_stop(started, iterations) || self.1.should_stop(started, iterations)
    }
}

/// Stop when both rules say so.
#[derive(Debug, Clone)]
pub struct Both<A, B>(pub A, pub B);

impl<A: Termination, B: Termination> Termination for Both<A, B> {
    #[inline]
    fn should_stop(&self, started: Instant, iterations: u64) -> bool {
        self.0.should_stop(started, iterations) && self.1.should_stop(started, iterations)
    }
}

impl<T: Termination + ?Sized> Termination for &T {
    #[inline]
    fn should_stop(&self, started: Instant, iterations: u64) -> bool {
        (**self).should_stop(started, iterations)
    }
}

/// Combinators for every [`Termination`].
pub trait TerminationExt: Termination + Sized {
    /// Stop when `self` or `other` says so.
    ///
    /// ```
    /// use splice_rrt::{IterationLimit, TimeLimit, Termination, TerminationExt};
    /// let t = TimeLimit::seconds(10.0).or(IterationLimit(5));
    /// assert!(t.should_stop(std::time::Instant::now(), 5));
    /// assert!(!t.should_stop(std::time::Instant::now(), 4));
    /// ```
    fn or<B: Termination>(self, other: B) -> Either<Self, B> {
        Either(self, other)
    }

    /// Stop only when both say so.
    fn and<B: Termination>(self, other: B) -> Both<Self, B> {
        Both(self, other)
    }
}

impl<T: Termination> TerminationExt for T {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations() {
        let now = Instant::now();
        let flag = CancelFlag::new();
        let t = IterationLimit(3).or(flag.clone());
        assert!(!t.should_stop(now, 1));
        flag.cancel();
        assert!(t.should_stop(now, 1));
        let both = IterationLimit(3).and(TimeLimit::new(Duration::ZERO));
        assert!(!both.should_stop(now, 2));
        assert!(both.should_stop(now, 3));
        assert!(TimeLimit::seconds(f64::NAN).should_stop(now, 0));
        // Reusable: an expired limit does not stop a later solve.
        let t = TimeLimit::new(Duration::from_millis(20));
        let old = Instant::now() - Duration::from_secs(1);
        assert!(t.should_stop(old, 0));
        assert!(!t.should_stop(Instant::now(), 0));
        assert!(!TimeLimit::seconds(1e300).should_stop(now, 0));
    }
}
