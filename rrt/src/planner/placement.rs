//! Keeps a helper thread off its caller's CPU.
//!
//! A helper thread is started on its caller's CPU more often than not, and then both spin or
//! search without ever sleeping, so the scheduler's balancer, which leaves recently running
//! ("cache-hot") threads where they are, never moves either: on the project's 2-core VM, 2 of
//! 12 processes kept a helper on the caller's CPU for their whole life (every race of 94), and
//! their race took 2.3× the time of the others (the 5-D narrow problem, 100 seeds), with the
//! other CPU idle. A helper that finds itself on its caller's CPU when it picks up a job steps
//! off: it narrows its allowed CPUs to exclude that one, which migrates it at once, and then
//! restores them, so no affinity is left behind. Linux only; elsewhere nothing is done.

/// The CPU the calling thread runs on, if the system says ([`usize::MAX`] otherwise).
#[cfg(target_os = "linux")]
pub(crate) fn current_cpu() -> usize {
    // SAFETY: `sched_getcpu` takes no arguments and only reads the calling thread's state.
    let cpu = unsafe { libc::sched_getcpu() };
    usize::try_from(cpu).unwrap_or(usize::MAX)
}

/// The CPU the calling thread runs on, if the system says ([`usize::MAX`] otherwise).
#[cfg(not(target_os = "linux"))]
pub(crate) fn current_cpu() -> usize {
    usize::MAX
}

/// Moves the calling thread off `cpu` if it runs there and another CPU is allowed to it,
/// leaving its allowed CPUs as they were. Whether it moved.
#[cfg(target_os = "linux")]
pub(crate) fn step_off(cpu: usize) -> bool {
    let size = std::mem::size_of::<libc::cpu_set_t>();
    if cpu == usize::MAX || cpu >= 8 * size || current_cpu() != cpu {
        return false;
    }
    // SAFETY: `set` and `allowed` are plain bit sets of the size passed with them; the calls
    // concern the calling thread only (pid 0).
    unsafe {
        let mut allowed: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, size, &mut allowed) != 0 {
            return false;
        }
        let mut set = allowed;
        libc::CPU_CLR(cpu, &mut set);
        if libc::CPU_COUNT(&set) == 0 || libc::sched_setaffinity(0, size, &set) != 0 {
            return false;
        }
        // Restoring the caller's CPU to the set moves nothing: the thread stays where it now
        // runs, and the scheduler may place it anywhere again later.
        libc::sched_setaffinity(0, size, &allowed);
    }
    current_cpu() != cpu
}

/// Moves the calling thread off `cpu` (not on this system: never).
#[cfg(not(target_os = "linux"))]
pub(crate) fn step_off(_cpu: usize) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many CPUs the calling thread may run on.
    #[cfg(target_os = "linux")]
    fn allowed_cpus() -> i32 {
        // SAFETY: as in `step_off`.
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) != 0 {
                return 0;
            }
            libc::CPU_COUNT(&set)
        }
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_thread_steps_off_its_cpu_and_keeps_its_allowed_cpus() {
        let before = allowed_cpus();
        let here = current_cpu();
        assert_ne!(here, usize::MAX, "Linux reports the current CPU");
        let moved = step_off(here);
        // With one CPU allowed there is nowhere to go; with more the thread moves.
        assert_eq!(moved, before > 1);
        if moved {
            assert_ne!(current_cpu(), here);
        }
        assert_eq!(allowed_cpus(), before, "the allowed CPUs are restored");
        // Off a CPU it is not on, or an unknown one, nothing happens.
        assert!(!step_off(usize::MAX));
    }

    #[cfg(not(target_os = "linux"))]
    #[test]
    fn elsewhere_a_thread_stays() {
        assert!(!step_off(current_cpu()));
    }
}
