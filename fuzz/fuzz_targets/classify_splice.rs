//! Classify-and-splice: `splice_hybrid::classify::SegmentClassifier::classify_variances` on
//! arbitrary variance series (up to 64 steps, 1–3 channels, any value, any threshold,
//! hysteresis and minimum lengths), then every cut re-planned as a detour between its kept
//! neighbours, re-timed to the cut's steps (`splice_hybrid::splice::retime::retime`) and
//! spliced in with `splice_rrt::Path::splice`, as the splicer does.
//!
//! Invariants:
//! - the classifier is `Ok` or an error with a message (parameters and variances that are NaN
//!   or negative are errors);
//! - an `Ok` classification's segments are non-empty, ordered, alternate in kind and partition
//!   `0..T` exactly; `low` and `ratio` have one entry per step;
//! - the re-timed detour has one state per time, starts and ends exactly (bit for bit) at its
//!   planned path's ends; after splicing, the trajectory still has T states, the kept states are
//!   untouched, and each junction is continuous: the states at both ends of a cut equal those of
//!   the kept neighbours they join, bit for bit.
#![no_main]

use std::ops::Range;

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use splice_fuzz::{Num, check_message};
use splice_hybrid::classify::{ClassifyParams, SegmentClassifier, SegmentKind, Signal, Threshold};
use splice_hybrid::splice::retime::retime;
use splice_rrt::Path;

#[derive(Debug, Arbitrary)]
struct Input {
    channels: u8,
    relative: bool,
    threshold: Num,
    hysteresis: Num,
    min_kept: u8,
    min_cut: u8,
    /// Per step: variances, then the mean (a joint configuration).
    steps: Vec<([Num; 3], [i8; 3])>,
    /// How far each detour bends away from the straight line between the cut's ends.
    detour: [i8; 3],
    detour_states: u8,
}

/// A planned path from `a` to `b`: the ends exactly, with `k` bent states in between.
fn detour(a: &[f64], b: &[f64], k: usize, bend: &[f64]) -> Path {
    let mut p = Path::new(a.len());
    p.push(a);
    for i in 1..=k {
        let u = i as f64 / (k + 1) as f64;
        let s: Vec<f64> = a
            .iter()
            .zip(b)
            .zip(bend)
            .map(|((x, y), d)| x + u * (y - x) + d * u * (1.0 - u))
            .collect();
        p.push(&s);
    }
    p.push(b);
    p
}

fuzz_target!(|input: Input| {
    if input.steps.len() > 64 {
        return;
    }
    let c = 1 + usize::from(input.channels % 3);
    let t = input.steps.len();
    let var: Vec<Vec<f64>> = input
        .steps
        .iter()
        .map(|(v, _)| v[..c].iter().map(|n| n.0).collect())
        .collect();
    let mean: Vec<Vec<f64>> = input
        .steps
        .iter()
        .map(|(_, m)| m[..c].iter().map(|&x| f64::from(x) / 32.0).collect())
        .collect();
    let threshold = if input.relative {
        Threshold::Relative(input.threshold.0)
    } else {
        Threshold::StdDev(input.threshold.0)
    };
    let params = ClassifyParams {
        signal: Signal::Joint,
        threshold,
        hysteresis: input.hysteresis.0,
        min_kept: usize::from(input.min_kept % 8),
        min_cut: usize::from(input.min_cut % 8),
    };
    let classifier = match SegmentClassifier::new(params) {
        Ok(c) => c,
        Err(e) => return check_message(&e),
    };
    let cl = match classifier.classify_variances(&var, &mean) {
        Ok(cl) => cl,
        Err(e) => return check_message(&e),
    };
    assert_eq!(cl.low.len(), t);
    assert_eq!(cl.ratio.len(), t);
    let mut next = 0;
    for (i, s) in cl.segments.iter().enumerate() {
        assert_eq!(
            s.steps.start,
            next,
            "segment {i} does not start where {} ended",
            i.wrapping_sub(1)
        );
        assert!(s.steps.end > s.steps.start, "empty segment {i}");
        if i > 0 {
            assert_ne!(
                s.kind,
                cl.segments[i - 1].kind,
                "segments {} and {i} of one kind",
                i - 1
            );
        }
        next = s.steps.end;
    }
    assert_eq!(next, t, "the segments do not cover 0..{t}");

    // Splice a detour into every cut, between the kept states on either side of it (a cut at
    // either end of the trajectory keeps its own end state: the splicer cannot move the start).
    let original = Path::from_states(c, mean.iter().map(Vec::as_slice));
    let mut spliced = original.clone();
    let bend: Vec<f64> = input.detour[..c]
        .iter()
        .map(|&x| f64::from(x) / 16.0)
        .collect();
    let cuts: Vec<Range<usize>> = cl
        .segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Cut)
        .map(|s| s.steps.clone())
        .collect();
    for cut in &cuts {
        let a = cut.start.saturating_sub(1);
        let b = cut.end.min(t - 1);
        if a >= b {
            continue;
        }
        let plan = detour(
            original.state(a),
            original.state(b),
            usize::from(input.detour_states % 6),
            &bend,
        );
        let times: Vec<f64> = (a..=b).map(|k| k as f64 * 0.1).collect();
        let timed = retime(&plan, &times);
        assert_eq!(timed.len(), times.len());
        assert_eq!(timed.state(0), plan.state(0), "re-timed start moved");
        assert_eq!(
            timed.state(timed.len() - 1),
            plan.state(plan.len() - 1),
            "re-timed end moved"
        );
        assert!(timed.as_flat().iter().all(|x| x.is_finite()));
        spliced = spliced
            .splice(a..=b, &timed)
            .expect("a detour with the cut's own ends splices");
        assert_eq!(spliced.len(), t);
        assert_eq!(
            spliced.state(a),
            original.state(a),
            "junction at step {a} moved"
        );
        assert_eq!(
            spliced.state(b),
            original.state(b),
            "junction at step {b} moved"
        );
    }
    for s in cl.segments.iter().filter(|s| s.kind == SegmentKind::Kept) {
        for k in s.steps.clone() {
            assert_eq!(spliced.state(k), original.state(k), "kept step {k} changed");
        }
    }
});
