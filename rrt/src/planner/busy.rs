//! Whether the machine has a core to spare for a race.
//!
//! A race of k workers costs k times the CPU time of one search and pays only if the other
//! workers run on cores that would otherwise idle. On a machine whose cores are all taken,
//! especially under per-session fair shares (Linux's autogroup), the workers only split the CPU
//! time the process gets, and the race is slower than one worker: on the shared 2-core machine
//! at a load of 8–9, a forced race of two took 2–4× one worker's median on the 6-D generated
//! narrow problems. Linux reports that state directly: `/proc/pressure/cpu`'s
//! `some avg10` is the share of the last 10 s in which a runnable task waited for a core.

use std::time::{Duration, Instant};

/// How often the pressure file is read at most (a read costs some microseconds).
const REFRESH: Duration = Duration::from_millis(100);

/// `some avg10` of a `/proc/pressure/cpu` text, in percent.
fn some_avg10(text: &str) -> Option<f64> {
    let line = text.lines().find(|l| l.starts_with("some "))?;
    let field = line
        .split_whitespace()
        .find_map(|f| f.strip_prefix("avg10="))?;
    field.parse().ok().filter(|x: &f64| x.is_finite())
}

/// The CPU pressure, re-read at most every [`REFRESH`].
#[derive(Debug, Clone, Default)]
pub(crate) struct CpuPressure {
    /// When it was last read, and whether it was at or above the threshold then.
    last: Option<(Instant, bool)>,
}

impl CpuPressure {
    /// Whether runnable tasks waited for a core at least `threshold` percent of the last 10 s.
    /// Unknown (no pressure file: another OS, or an old kernel): not busy, so the race runs.
    pub(crate) fn is_busy(&mut self, threshold: f64) -> bool {
        let now = Instant::now();
        match self.last {
            Some((t, busy)) if now.duration_since(t) < REFRESH => busy,
            _ => {
                let busy = std::fs::read_to_string("/proc/pressure/cpu")
                    .ok()
                    .and_then(|t| some_avg10(&t))
                    .is_some_and(|p| p >= threshold);
                self.last = Some((now, busy));
                busy
            }
        }
    }
}

#[cfg(test)]
impl CpuPressure {
    /// A reading of "busy" taken now (tests of the planner's busy path).
    pub(crate) fn busy_now() -> Self {
        Self {
            last: Some((Instant::now(), true)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_some_avg10_and_nothing_else() {
        let text = "some avg10=99.24 avg60=98.96 avg300=99.05 total=15569552476\n\
                    full avg10=0.00 avg60=0.00 avg300=0.00 total=0\n";
        assert_eq!(some_avg10(text), Some(99.24));
        assert_eq!(some_avg10("full avg10=3.00 avg60=0.00\n"), None);
        assert_eq!(some_avg10("some avg60=1.0\n"), None);
        assert_eq!(some_avg10("some avg10=NaN avg60=1.0\n"), None);
        assert_eq!(some_avg10(""), None);
    }

    #[test]
    fn a_reading_is_kept_for_a_while() {
        let mut p = CpuPressure::default();
        let first = p.is_busy(50.0);
        // Within REFRESH the cached answer is given even for another threshold.
        assert_eq!(p.is_busy(if first { 100.1 } else { -1.0 }), first);
    }
}
