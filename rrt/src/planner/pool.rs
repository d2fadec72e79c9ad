//! Helper threads that live as long as their owner: started once, parked between jobs, joined
//! on drop.
//!
//! The parallel planner races once per solve, and the splicer solves many short segments:
//! starting and joining a thread per race cost tens of microseconds each time, as much as a
//! whole easy solve. Parked threads are woken instead (a futex wake, a few microseconds).
//!
//! A job borrows the caller's data (the problem, the workers' trees) for the length of one
//! [`Pool::scope`] call, as with [`std::thread::scope`]; the pool's threads outlive it, so the
//! job's lifetime is erased when it is handed over. That is sound because `scope` returns (or
//! unwinds) only after every job it handed over has finished: the caller's own work runs under
//! `catch_unwind`, and the wait for the helpers comes before any result or panic is passed on.
//!
//! A helper that picks up a job on the CPU its caller handed it over from steps off that CPU
//! ([`placement`]), and the caller spins rather than sleeps on the locks it shares with the
//! helpers: a helper and its caller that shared a CPU stayed there, one core idle.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::placement;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A job as the helper threads store it.
type Job = Box<dyn FnOnce() + Send + 'static>;

/// A job borrowing data that lives for `'a`.
pub(crate) type ScopedJob<'a> = Box<dyn FnOnce() + Send + 'a>;

/// What one helper and the caller share.
#[derive(Default)]
struct Shared {
    state: Mutex<State>,
    /// Signals a new job or the order to quit.
    wake: Condvar,
    /// Signals that the job has finished.
    done: Condvar,
    /// A job was handed over and has not finished (mirrors `state.busy`, read without the lock
    /// while the caller spins briefly before it sleeps).
    busy: AtomicBool,
    /// The CPU the caller ran on when it handed the last job over ([`usize::MAX`]: unknown):
    /// the helper steps off it ([`placement`]).
    caller_cpu: AtomicUsize,
}

#[derive(Default)]
struct State {
    job: Option<Job>,
    busy: bool,
    quit: bool,
    /// The helper waits on `wake` (a hand-over must notify it; one that lingers sees the job
    /// by itself).
    sleeping: bool,
    panic: Option<Box<dyn Any + Send>>,
}

/// Locks, ignoring poisoning: no code panics while holding these locks (jobs run outside them).
fn lock(m: &Mutex<State>) -> MutexGuard<'_, State> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Locks for the caller, spinning instead of sleeping while a helper holds the lock (it does
/// for a few instructions: taking a job, or marking one done). A caller that slept on the lock
/// was woken later, sometimes onto the helper's CPU: with `lock` on these calls, the 5-D
/// narrow problem's race took 0.19–0.27 ms over 14 processes (median of 100 seeds), and a
/// caller that spins, 0.19–0.21. Yields now and then, in case the holder shares its CPU.
fn lock_spinning(m: &Mutex<State>) -> MutexGuard<'_, State> {
    let mut spins = 0u32;
    loop {
        match m.try_lock() {
            Ok(guard) => return guard,
            Err(std::sync::TryLockError::Poisoned(poisoned)) => return poisoned.into_inner(),
            Err(std::sync::TryLockError::WouldBlock) => {
                spins = spins.wrapping_add(1);
                if spins.is_multiple_of(64) {
                    std::thread::yield_now();
                } else {
                    std::hint::spin_loop();
                }
            }
        }
    }
}

/// How long the caller spins on a helper's `busy` flag before it sleeps on the condition
/// variable. A losing worker stops within an iteration, or (the race by iteration count) once
/// it has caught up with the winner's count, which takes about as long as its start lagged:
/// tens of microseconds. A sleep costs more than that: on the 2-core VM of the project's
/// machines, a caller woken from the condition variable returned 40–150 µs after the helper
/// had finished, and the race by iteration count lost 1.2–1.4× to one worker on 4–5-D
/// problems solved soon after the solo stretch.
const DONE_SPIN: Duration = Duration::from_micros(300);

/// How long a helper spins (yielding now and then) for its next job after finishing one (or
/// after a wake whose job was taken back), before it sleeps. Handing a job to a sleeping thread
/// cost the caller 11–40 µs on the project's 2-core VM (the wake-up of an idle virtual CPU),
/// against half a microsecond for a lingering helper: solves of the 4-D narrow problem that
/// worker 0 finished soon after the hand-over took 1.3–1.5× one worker's time. The splicer and
/// the benchmarks solve one problem after another, so a helper is usually handed the next job
/// within this; one that is not sleeps. The price is a core spinning this long after a race,
/// which on that VM can slow the caller's core while it lasts (a busy second core slowed the
/// first by 0–50 %, varying from minute to minute).
const LINGER: Duration = Duration::from_micros(200);

/// Spins until `ready()` or `budget` has passed (the clock read every 64 spins); whether it
/// became ready. Every 64 spins it also yields: the scheduler may have put the spinner on the
/// core of the thread it waits for (a woken thread often starts on its waker's core), and a
/// spin that does not yield then holds that thread off its core. Alone on a core, a yield
/// returns at once.
fn spin_until(ready: impl Fn() -> bool, budget: Duration) -> bool {
    let start = Instant::now();
    loop {
        for _ in 0..64 {
            if ready() {
                return true;
            }
            std::hint::spin_loop();
        }
        if start.elapsed() >= budget {
            return ready();
        }
        std::thread::yield_now();
    }
}

struct Helper {
    shared: Arc<Shared>,
    handle: Option<JoinHandle<()>>,
}

/// Parked helper threads (see the [module documentation](self)).
#[derive(Default)]
pub(crate) struct Pool {
    helpers: Vec<Helper>,
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pool")
            .field("threads", &self.helpers.len())
            .finish()
    }
}

fn helper_loop(shared: &Shared) {
    let mut linger = false;
    loop {
        let job = {
            let mut st = lock(&shared.state);
            loop {
                if let Some(job) = st.job.take() {
                    break job;
                }
                if st.quit {
                    return;
                }
                if std::mem::take(&mut linger) {
                    drop(st);
                    spin_until(|| shared.busy.load(Ordering::Acquire), LINGER);
                    st = lock(&shared.state);
                    continue;
                }
                st.sleeping = true;
                st = shared
                    .wake
                    .wait(st)
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                st.sleeping = false;
                // Woken: the caller is handing jobs over, or took back one this thread had not
                // started yet; either way the next may come soon.
                linger = true;
            }
        };
        linger = true;
        // Not on the caller's CPU, where the two would share one core for as long as both
        // keep busy ([`placement`]).
        placement::step_off(shared.caller_cpu.load(Ordering::Relaxed));
        let result = catch_unwind(AssertUnwindSafe(job));
        let mut st = lock(&shared.state);
        if let Err(payload) = result {
            st.panic = Some(payload);
        }
        st.busy = false;
        shared.busy.store(false, Ordering::Release);
        shared.done.notify_all();
    }
}

impl Pool {
    /// Threads started so far.
    #[cfg(test)]
    pub(crate) fn started(&self) -> usize {
        self.helpers.len()
    }

    /// Whether the first `n` threads are started and awake (running a job, or spinning for the
    /// next one after a job): a job handed to them starts within a microsecond, where waking a
    /// sleeping thread costs the caller 20–40 µs on the project's 2-core VM.
    pub(crate) fn awake(&self, n: usize) -> bool {
        self.helpers.len() >= n
            && self.helpers[..n]
                .iter()
                .all(|h| !lock_spinning(&h.shared.state).sleeping)
    }

    /// Starts threads until there are `n` (or the system refuses one); returns how many there
    /// are. Threads already started are kept.
    pub(crate) fn reserve(&mut self, n: usize) -> usize {
        while self.helpers.len() < n {
            let shared = Arc::new(Shared::default());
            let theirs = Arc::clone(&shared);
            let spawned = std::thread::Builder::new()
                .name(format!("splice-rrt-{}", self.helpers.len() + 1))
                .spawn(move || helper_loop(&theirs));
            match spawned {
                Ok(handle) => self.helpers.push(Helper {
                    shared,
                    handle: Some(handle),
                }),
                Err(_) => break,
            }
        }
        self.helpers.len()
    }

    /// Runs `jobs[i]` on helper thread `i` and `main` on the caller's thread, and returns
    /// `main`'s result once every job has finished. Jobs beyond the started threads run on the
    /// caller's thread after `main`. If `revoke_unstarted` says so of `main`'s result, a job
    /// that its thread has not started by the time `main` returns is dropped unrun (the race's
    /// other workers, whose work is moot once `main` has decided: no waiting for a thread that
    /// is still waiting for a core).
    ///
    /// # Panics
    /// Re-raises a panic of `main` or of a job, after every job has finished. `main` and the
    /// jobs should make each other stop when one of them panics (the planner's workers do),
    /// or the wait lasts until they stop by themselves.
    pub(crate) fn scope<'a, R>(
        &mut self,
        jobs: Vec<ScopedJob<'a>>,
        revoke_unstarted: impl FnOnce(&R) -> bool,
        main: impl FnOnce() -> R,
    ) -> R {
        let mut jobs = jobs.into_iter();
        let mut handed = 0;
        let caller_cpu = placement::current_cpu();
        for (helper, job) in self.helpers.iter().zip(jobs.by_ref()) {
            // SAFETY: the job borrows data that lives for 'a, which outlives this call; the
            // call does not return or unwind before the helper has finished the job (the waits
            // below come before anything is passed on, and `main` cannot unwind past them: it
            // runs under `catch_unwind`).
            let job: Job = unsafe { std::mem::transmute::<ScopedJob<'a>, Job>(job) };
            helper
                .shared
                .caller_cpu
                .store(caller_cpu, Ordering::Relaxed);
            let mut st = lock_spinning(&helper.shared.state);
            st.job = Some(job);
            st.busy = true;
            helper.shared.busy.store(true, Ordering::Release);
            if st.sleeping {
                helper.shared.wake.notify_one();
            }
            handed += 1;
        }
        let result = catch_unwind(AssertUnwindSafe(main));
        // A panic of `main` revokes nothing: the panic is passed on after the jobs are done.
        let revoke_unstarted = result.as_ref().is_ok_and(revoke_unstarted);
        // Jobs without a thread (the system refused to start one): run here, in turn.
        let mut panic = None;
        for job in jobs {
            if let Err(payload) = catch_unwind(AssertUnwindSafe(job)) {
                panic.get_or_insert(payload);
            }
        }
        for helper in &self.helpers[..handed] {
            let shared = &helper.shared;
            if revoke_unstarted {
                // A job its thread has not picked up yet (still waiting for a core, on a loaded
                // machine) is taken back rather than waited for: `main` is done, and the job's
                // worker would only start to find the race over.
                let mut st = lock_spinning(&shared.state);
                if st.job.take().is_some() {
                    st.busy = false;
                    shared.busy.store(false, Ordering::Release);
                    continue;
                }
            }
            spin_until(|| !shared.busy.load(Ordering::Acquire), DONE_SPIN);
            let mut st = lock_spinning(&shared.state);
            while st.busy {
                st = shared
                    .done
                    .wait(st)
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
            }
            if let Some(payload) = st.panic.take() {
                panic.get_or_insert(payload);
            }
        }
        match result {
            Err(payload) => resume_unwind(payload),
            Ok(r) => match panic {
                Some(payload) => resume_unwind(payload),
                None => r,
            },
        }
    }
}

impl Drop for Pool {
    /// Tells every thread to quit and joins it (no job is running: [`Pool::scope`] waits for
    /// its jobs).
    fn drop(&mut self) {
        for helper in &self.helpers {
            lock(&helper.shared.state).quit = true;
            helper.shared.wake.notify_one();
        }
        for helper in &mut self.helpers {
            if let Some(handle) = helper.handle.take() {
                // A helper never panics outside a job (jobs run under `catch_unwind`).
                let _ = handle.join();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    #[test]
    fn jobs_borrow_the_callers_data_and_threads_are_reused() {
        let mut pool = Pool::default();
        assert_eq!(pool.reserve(3), 3);
        let ids: Vec<std::thread::ThreadId> = (0..5)
            .flat_map(|round| {
                let mut out = vec![None; 3];
                let counter = AtomicUsize::new(0);
                let jobs: Vec<ScopedJob<'_>> = out
                    .iter_mut()
                    .enumerate()
                    .map(|(i, slot)| {
                        let counter = &counter;
                        Box::new(move || {
                            counter.fetch_add(i + round, Ordering::Relaxed);
                            *slot = Some(std::thread::current().id());
                        }) as ScopedJob<'_>
                    })
                    .collect();
                let r = pool.scope(jobs, |_| false, || 7);
                assert_eq!(r, 7);
                assert_eq!(counter.load(Ordering::Relaxed), 3 + 3 * round);
                out.into_iter().map(Option::unwrap).collect::<Vec<_>>()
            })
            .collect();
        // Each helper ran its job of every round on the same thread: nothing was restarted.
        for (i, id) in ids.iter().enumerate() {
            assert_eq!(*id, ids[i % 3]);
        }
        assert_ne!(ids[0], ids[1]);
        assert_ne!(ids[0], std::thread::current().id());
        assert_eq!(pool.reserve(2), 3);
    }

    #[test]
    fn more_jobs_than_threads_run_on_the_caller() {
        let mut pool = Pool::default();
        let mut hits = [0usize; 2];
        let (a, b) = hits.split_at_mut(1);
        let jobs: Vec<ScopedJob<'_>> = vec![Box::new(|| a[0] += 1), Box::new(|| b[0] += 2)];
        pool.scope(jobs, |_| true, || ());
        assert_eq!(hits, [1, 2]);
    }

    #[test]
    fn started_jobs_are_waited_for_and_revoked_ones_never_run() {
        let mut pool = Pool::default();
        pool.reserve(1);
        for _ in 0..50 {
            let started = AtomicBool::new(false);
            let mut done = false;
            let jobs: Vec<ScopedJob<'_>> = vec![Box::new(|| {
                started.store(true, Ordering::Release);
                std::thread::sleep(std::time::Duration::from_millis(1));
                done = true;
            })];
            // `main` returns once the job has started: it must be waited for.
            pool.scope(
                jobs,
                |_| true,
                || {
                    while !started.load(Ordering::Acquire) {
                        std::hint::spin_loop();
                    }
                },
            );
            assert!(done);
        }
        // `main` returns at once: the job runs to its end or not at all, never after `scope`.
        let runs = AtomicUsize::new(0);
        for _ in 0..50 {
            let jobs: Vec<ScopedJob<'_>> = vec![Box::new(|| {
                runs.fetch_add(1, Ordering::Relaxed);
            })];
            pool.scope(jobs, |_| true, || ());
        }
        let seen = runs.load(Ordering::Relaxed);
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert_eq!(runs.load(Ordering::Relaxed), seen);
        assert!(seen <= 50);
    }

    #[test]
    fn dropping_the_pool_joins_its_threads() {
        let mut pool = Pool::default();
        pool.reserve(3);
        let weak: Vec<std::sync::Weak<Shared>> = pool
            .helpers
            .iter()
            .map(|h| Arc::downgrade(&h.shared))
            .collect();
        drop(pool);
        // Each thread held a reference until it returned; join waited for that.
        assert!(weak.iter().all(|w| w.upgrade().is_none()));
    }

    #[test]
    fn a_panicking_job_is_passed_on_after_the_others_finish() {
        let mut pool = Pool::default();
        pool.reserve(2);
        let finished = AtomicUsize::new(0);
        let jobs: Vec<ScopedJob<'_>> = vec![
            Box::new(|| panic!("job 0")),
            Box::new(|| {
                std::thread::sleep(std::time::Duration::from_millis(20));
                finished.fetch_add(1, Ordering::Relaxed);
            }),
        ];
        let r = catch_unwind(AssertUnwindSafe(|| pool.scope(jobs, |_| false, || ())));
        assert!(r.is_err());
        assert_eq!(finished.load(Ordering::Relaxed), 1);
        // The pool still works.
        let mut x = 0;
        pool.scope(vec![Box::new(|| x += 1)], |_| false, || ());
        assert_eq!(x, 1);
    }
}
