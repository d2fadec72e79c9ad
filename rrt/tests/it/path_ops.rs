//! `Path::slice`, `split_at`, `join` and `splice`: their laws (proptest) and their errors.

use proptest::prelude::*;
use splice_rrt::{Endpoint, Path, PathError, RealVectorSpace};

/// A path of 1–12 states in 1–4 dimensions.
fn path_strategy() -> impl Strategy<Value = Path> {
    (1usize..5, 1usize..13).prop_flat_map(|(d, n)| {
        prop::collection::vec(-10.0f64..10.0, d * n).prop_map(move |v| Path::from_flat(d, v))
    })
}

/// A path and a non-empty range `a..=b` of its states.
fn path_and_range() -> impl Strategy<Value = (Path, usize, usize)> {
    path_strategy().prop_flat_map(|p| {
        let n = p.len();
        (0..n)
            .prop_flat_map(move |a| (Just(a), a..n))
            .prop_map(move |(a, b)| (p.clone(), a, b))
    })
}

fn space(d: usize) -> RealVectorSpace {
    RealVectorSpace::new(vec![-10.0; d], vec![10.0; d]).unwrap()
}

proptest! {
    #[test]
    fn split_then_join_is_the_original(p in path_strategy(), i in any::<prop::sample::Index>()) {
        let i = i.index(p.len());
        let (head, tail) = p.split_at(i).unwrap();
        prop_assert_eq!(head.len(), i + 1);
        prop_assert_eq!(tail.len(), p.len() - i);
        prop_assert_eq!(head.state(i), tail.state(0));
        prop_assert_eq!(head.join(&tail).unwrap(), p);
    }

    #[test]
    fn length_is_additive_over_split_at(p in path_strategy(), i in any::<prop::sample::Index>()) {
        let i = i.index(p.len());
        let s = space(p.dimension());
        let (head, tail) = p.split_at(i).unwrap();
        let whole = p.length(&s);
        prop_assert!((head.length(&s) + tail.length(&s) - whole).abs() <= 1e-12 * (1.0 + whole));
    }

    #[test]
    fn splicing_in_the_original_slice_is_the_identity((p, a, b) in path_and_range()) {
        let cut = p.slice(a..=b).unwrap();
        prop_assert_eq!(cut.len(), b - a + 1);
        prop_assert_eq!(p.splice(a..=b, &cut).unwrap(), p.clone());
        // Half-open and inclusive ranges name the same states.
        prop_assert_eq!(p.slice(a..b + 1).unwrap(), cut);
    }

    #[test]
    fn splicing_keeps_the_endpoints_and_adds_up_the_states(
        (p, a, b) in path_and_range(),
        middle in prop::collection::vec(-10.0f64..10.0, 0..24),
    ) {
        let d = p.dimension();
        // A replacement from state a to state b through some other states.
        let mut r = Path::new(d);
        r.push(p.state(a));
        for s in middle.chunks_exact(d) {
            r.push(s);
        }
        r.push(p.state(b));
        let out = p.splice(a..=b, &r).unwrap();
        prop_assert_eq!(out.state(0), p.state(0));
        prop_assert_eq!(out.state(out.len() - 1), p.state(p.len() - 1));
        prop_assert_eq!(out.len(), p.len() - (b - a + 1) + r.len());
        // The kept states before and after the cut are untouched, the replacement sits between.
        prop_assert_eq!(out.slice(..a + 1).unwrap(), p.slice(..a + 1).unwrap());
        prop_assert_eq!(out.slice(a..a + r.len()).unwrap(), r.clone());
        prop_assert_eq!(out.slice(a + r.len() - 1..).unwrap(), p.slice(b..).unwrap());
    }

    #[test]
    fn a_slice_of_a_slice_is_a_slice((p, a, b) in path_and_range(), i in any::<prop::sample::Index>(), j in any::<prop::sample::Index>()) {
        let outer = p.slice(a..=b).unwrap();
        let (i, j) = (i.index(outer.len()), j.index(outer.len()));
        let (i, j) = (i.min(j), i.max(j));
        prop_assert_eq!(outer.slice(i..=j).unwrap(), p.slice(a + i..=a + j).unwrap());
    }
}

fn line(n: usize) -> Path {
    let v: Vec<f64> = (0..n).flat_map(|i| [i as f64, 0.0]).collect();
    Path::from_flat(2, v)
}

#[test]
fn ranges_outside_the_path_or_empty_are_errors() {
    let p = line(4);
    assert_eq!(
        p.slice(2..5),
        Err(PathError::OutOfRange {
            start: 2,
            end: 5,
            len: 4
        })
    );
    assert_eq!(
        p.slice(3..=4),
        Err(PathError::OutOfRange {
            start: 3,
            end: 5,
            len: 4
        })
    );
    assert_eq!(
        p.slice(2..2),
        Err(PathError::EmptyRange { start: 2, end: 2 })
    );
    #[allow(clippy::reversed_empty_ranges)]
    let backwards = p.slice(3..1);
    assert_eq!(backwards, Err(PathError::EmptyRange { start: 3, end: 1 }));
    assert!(matches!(
        p.slice(usize::MAX..=usize::MAX),
        Err(PathError::OutOfRange { .. })
    ));
    assert_eq!(p.slice(..).unwrap(), p);
    assert_eq!(
        p.split_at(4),
        Err(PathError::OutOfRange {
            start: 4,
            end: 5,
            len: 4
        })
    );
    assert!(matches!(
        Path::new(2).split_at(0),
        Err(PathError::OutOfRange { len: 0, .. })
    ));
    let r = p.slice(1..=2).unwrap();
    assert_eq!(
        p.splice(1..1, &r),
        Err(PathError::EmptyRange { start: 1, end: 1 })
    );
    assert!(matches!(
        p.splice(1..=4, &r),
        Err(PathError::OutOfRange { .. })
    ));
}

#[test]
fn a_replacement_must_meet_the_cut_exactly() {
    let p = line(5);
    // From state 1 to state 3 through a detour.
    let r = Path::from_states(2, [&[1.0, 0.0][..], &[2.0, 1.0], &[3.0, 0.0]]);
    let out = p.splice(1..=3, &r).unwrap();
    assert_eq!(
        out.to_vecs(),
        vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![2.0, 1.0],
            vec![3.0, 0.0],
            vec![4.0, 0.0]
        ]
    );
    // A replacement starting one ulp off, or at -0.0 for 0.0, does not meet state 1.
    let off = Path::from_states(2, [&[1.0 + f64::EPSILON, 0.0][..], &[3.0, 0.0]]);
    assert_eq!(
        p.splice(1..=3, &off),
        Err(PathError::EndpointMismatch {
            end: Endpoint::Start
        })
    );
    let signed = Path::from_states(2, [&[1.0, -0.0][..], &[3.0, 0.0]]);
    assert_eq!(
        p.splice(1..=3, &signed),
        Err(PathError::EndpointMismatch {
            end: Endpoint::Start
        })
    );
    // Ending at state 4 instead of state 3.
    let long = Path::from_states(2, [&[1.0, 0.0][..], &[4.0, 0.0]]);
    assert_eq!(
        p.splice(1..=3, &long),
        Err(PathError::EndpointMismatch {
            end: Endpoint::Goal
        })
    );
    assert_eq!(
        p.splice(1..=3, &Path::from_flat(3, vec![1.0, 0.0, 0.0])),
        Err(PathError::DimensionMismatch {
            expected: 2,
            got: 3
        })
    );
    assert_eq!(
        p.splice(1..=3, &Path::new(2)),
        Err(PathError::EmptyRange { start: 0, end: 0 })
    );
    // A one-state cut takes a one-state replacement (start == goal: the trivial plan).
    assert_eq!(p.splice(2..=2, &p.slice(2..=2).unwrap()).unwrap(), p);
}

#[test]
fn join_needs_a_shared_state() {
    let p = line(3);
    let q = Path::from_states(2, [&[5.0, 0.0][..], &[6.0, 0.0]]);
    assert_eq!(
        p.join(&q),
        Err(PathError::EndpointMismatch {
            end: Endpoint::Start
        })
    );
    assert_eq!(
        p.join(&Path::new(2)),
        Err(PathError::EmptyRange { start: 0, end: 0 })
    );
}
