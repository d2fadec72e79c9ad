//! When a planner must stop: a time limit, an iteration budget, a cancel flag, or combinations.

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::defaults;

/// A stopping rule, asked once per planner iteration and, inside long checks, every
/// [`defaults::CHECKS_PER_STOP_QUERY`] state checks (see [`Watch`]).
///
/// `started` is when the solve began; `iterations` counts completed iterations (inside an
/// iteration, the same count as before it, so an [`IterationLimit`] never interrupts one).
/// Rules are combined with [`TerminationExt::or`] (stop when either says so) and
/// [`TerminationExt::and`].
///
/// A planner returns within the rule's budget plus [`defaults::TIME_LIMIT_MARGIN`], whatever
/// the resolution or the number of workers, as long as one state check is short (microseconds):
/// the margin covers a stride of state checks, ending the workers, and building the answer.
pub trait Termination {
    /// Whether the planner must stop now.
    fn should_stop(&self, started: Instant, iterations: u64) -> bool;

    /// Whether a check inside an iteration must stop now: asked by a [`Watch`] every
    /// [`defaults::CHECKS_PER_STOP_QUERY`] state checks, so it may cost more than
    /// [`should_stop`](Self::should_stop) (a [`TimeLimit`] reads the clock on every such
    /// question, not every 16th: with many workers sharing a core, 16 strides of work could
    /// take a while). The default is `should_stop`; combinators forward it.
    fn should_interrupt(&self, started: Instant, iterations: u64) -> bool {
        self.should_stop(started, iterations)
    }
}

/// Stop after a wall-clock duration.
///
/// The clock is read on the first call of a solve and then every [`TimeLimit::CLOCK_STRIDE`]th
/// call: reading it costs about as much as a cheap planner iteration, and the overshoot is a few
/// iterations (microseconds). Inside checks ([`Termination::should_interrupt`], every
/// [`defaults::CHECKS_PER_STOP_QUERY`] state checks) it reads the clock on every call. The call counter
/// is a `Cell`, so a `TimeLimit` is not `Sync`; it may be reused for several solves (one at a
/// time): a call with a new `started` starts counting afresh.
#[derive(Debug, Clone)]
pub struct TimeLimit {
    limit: Duration,
    calls: Cell<u32>,
    /// The solve being timed, and whether its limit has expired.
    solve: Cell<Option<(Instant, bool)>>,
}

impl TimeLimit {
    /// Calls between clock reads.
    pub const CLOCK_STRIDE: u32 = 16;

    /// A limit of `limit`.
    pub fn new(limit: Duration) -> Self {
        Self {
            limit,
            calls: Cell::new(0),
            solve: Cell::new(None),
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

    /// [`Termination::should_stop`] with the clock passed in, so that the logic is testable
    /// without waiting: `elapsed` is called only on the calls that read the clock.
    /// `stride`: calls between clock reads ([`CLOCK_STRIDE`](Self::CLOCK_STRIDE), or 1 inside
    /// checks).
    #[inline]
    fn stop_after(
        &self,
        started: Instant,
        stride: u32,
        elapsed: impl FnOnce() -> Duration,
    ) -> bool {
        let c = match self.solve.get() {
            Some((s, expired)) if s == started => {
                if expired {
                    return true;
                }
                self.calls.get()
            }
            _ => 0,
        };
        self.calls.set(c.wrapping_add(1));
        let expired = c.is_multiple_of(stride) && elapsed() >= self.limit;
        self.solve.set(Some((started, expired)));
        expired
    }
}

impl Termination for TimeLimit {
    #[inline]
    fn should_stop(&self, started: Instant, _iterations: u64) -> bool {
        self.stop_after(started, Self::CLOCK_STRIDE, || started.elapsed())
    }

    #[inline]
    fn should_interrupt(&self, started: Instant, _iterations: u64) -> bool {
        self.stop_after(started, 1, || started.elapsed())
    }
}

/// A termination rule watched by the checks of one planner iteration (or one simplification
/// step): it is asked every [`defaults::CHECKS_PER_STOP_QUERY`] state checks and, once it says
/// stop, the watch *fires* and every further check fails at once. A long motion check therefore
/// ends within a stride of the rule's decision, and an interrupted check never passes, so an
/// interrupted solve never reports success (see [`Problem::check_motion_watched`]).
///
/// [`Problem::check_motion_watched`]: crate::Problem::check_motion_watched
#[derive(Debug)]
pub struct Watch<'a, T: ?Sized> {
    stop: &'a T,
    started: Instant,
    iterations: u64,
    /// State checks until the rule is asked again.
    countdown: Cell<u32>,
    fired: Cell<bool>,
}

impl<'a, T: Termination + ?Sized> Watch<'a, T> {
    /// Watches `stop` for the solve begun at `started`, after `iterations` completed iterations.
    pub fn new(stop: &'a T, started: Instant, iterations: u64) -> Self {
        Self {
            stop,
            started,
            iterations,
            countdown: Cell::new(defaults::CHECKS_PER_STOP_QUERY),
            fired: Cell::new(false),
        }
    }

    /// Counts one state check; `true` if the check must not be made (the rule said stop, now
    /// or earlier).
    #[inline]
    pub fn tick(&self) -> bool {
        self.tick_n(1)
    }

    /// Counts `n` state checks made together (a batch); `true` if they must not be made. The
    /// rule is asked once when the count crosses a stride, as `n` ticks would ask it.
    #[inline]
    pub fn tick_n(&self, n: u32) -> bool {
        if self.fired.get() {
            return true;
        }
        let left = self.countdown.get().saturating_sub(n);
        if left > 0 {
            self.countdown.set(left);
            return false;
        }
        self.countdown.set(defaults::CHECKS_PER_STOP_QUERY);
        let stop = self.stop.should_interrupt(self.started, self.iterations);
        self.fired.set(stop);
        stop
    }

    /// Whether the rule said stop during a check: the checks since then failed for that reason,
    /// not because a state was invalid.
    pub fn fired(&self) -> bool {
        self.fired.get()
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

    #[inline]
    fn should_interrupt(&self, started: Instant, iterations: u64) -> bool {
        self.0.should_interrupt(started, iterations) || self.1.should_interrupt(started, iterations)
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

    #[inline]
    fn should_interrupt(&self, started: Instant, iterations: u64) -> bool {
        self.0.should_interrupt(started, iterations) && self.1.should_interrupt(started, iterations)
    }
}

impl<T: Termination + ?Sized> Termination for &T {
    #[inline]
    fn should_stop(&self, started: Instant, iterations: u64) -> bool {
        (**self).should_stop(started, iterations)
    }

    #[inline]
    fn should_interrupt(&self, started: Instant, iterations: u64) -> bool {
        (**self).should_interrupt(started, iterations)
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
        // Reusable: an expired limit does not stop a later solve. The clock is passed in, so
        // this does not depend on how fast the machine is.
        let t = TimeLimit::new(Duration::from_millis(20));
        let (old, new) = (Instant::now(), Instant::now() + Duration::from_secs(1));
        assert!(t.stop_after(old, TimeLimit::CLOCK_STRIDE, || Duration::from_millis(20)));
        assert!(t.stop_after(old, TimeLimit::CLOCK_STRIDE, || unreachable!(
            "expired: no clock read"
        )));
        assert!(!t.stop_after(new, TimeLimit::CLOCK_STRIDE, || Duration::from_millis(19)));
        // Between clock reads the answer stays "go on"; the 16th call after a read reads again.
        for _ in 1..TimeLimit::CLOCK_STRIDE {
            assert!(!t.stop_after(new, TimeLimit::CLOCK_STRIDE, || unreachable!(
                "not a clock-read call"
            )));
        }
        assert!(t.stop_after(new, TimeLimit::CLOCK_STRIDE, || Duration::from_secs(1)));
        // Inside checks the clock is read on every question.
        let t = TimeLimit::new(Duration::from_millis(20));
        assert!(!t.stop_after(new, 1, || Duration::ZERO));
        assert!(t.stop_after(new, 1, || Duration::from_millis(20)));
        assert!(!TimeLimit::seconds(1e300).should_stop(now, 0));
    }

    #[test]
    fn a_watch_asks_every_stride_and_then_stays_fired() {
        let asked = Cell::new(0u32);
        let stop_at_second_query = |_: Instant, _: u64| {
            asked.set(asked.get() + 1);
            asked.get() >= 2
        };
        struct F<'a>(&'a dyn Fn(Instant, u64) -> bool);
        impl Termination for F<'_> {
            fn should_stop(&self, s: Instant, i: u64) -> bool {
                (self.0)(s, i)
            }
        }
        let rule = F(&stop_at_second_query);
        let w = Watch::new(&rule, Instant::now(), 0);
        let stride = defaults::CHECKS_PER_STOP_QUERY as usize;
        let ticks: Vec<bool> = (0..3 * stride).map(|_| w.tick()).collect();
        assert!(ticks[..2 * stride - 1].iter().all(|t| !t));
        assert!(ticks[2 * stride - 1..].iter().all(|t| *t));
        assert!(w.fired());
        assert_eq!(asked.get(), 2, "asked once per stride, never after firing");
        // Counted 8 at a time (a batch), the rule is asked when a stride is crossed.
        asked.set(0);
        let w = Watch::new(&rule, Instant::now(), 0);
        let batches: Vec<bool> = (0..3 * stride / 8).map(|_| w.tick_n(8)).collect();
        let crossings = |n: usize| (8 * n).div_ceil(stride);
        let first_stop = batches.iter().position(|&b| b).unwrap();
        assert_eq!(
            crossings(first_stop + 1),
            2,
            "stopped at the second crossing"
        );
        assert!(batches[first_stop..].iter().all(|&b| b) && asked.get() == 2);
    }
}
