use splice_hybrid::HybridError;
use splice_hybrid::arm::AffineSubspace;

const LIMITS: [(f64, f64); 5] = [
    (-3.0, 2.9),
    (-0.13, 2.16),
    (-2.2, 2.05),
    (-2.0, 1.87),
    (-2.9, 2.8),
];

#[test]
#[allow(clippy::float_cmp)] // q5 is copied, so it must be equal bit for bit
fn katana_subspace_round_trips_and_keeps_pitch_and_roll() {
    let q_ref = [0.2, 0.5, 0.9, 0.4, -0.3];
    let s = AffineSubspace::katana_upright(&q_ref, &LIMITS).unwrap();
    assert_eq!((s.full_dimension(), s.reduced_dimension()), (5, 3));
    let r = s.to_reduced(&q_ref).unwrap();
    let mut full = [0.0; 5];
    s.to_full(&r, &mut full);
    for (a, b) in full.iter().zip(&q_ref) {
        assert!((a - b).abs() < 1e-12);
    }
    s.to_full(&[1.0, 1.2, -0.4], &mut full);
    assert!((full[1] + full[2] - full[3] - (q_ref[1] + q_ref[2] - q_ref[3])).abs() < 1e-12);
    assert_eq!(full[4], q_ref[4]);
}

#[test]
fn off_subspace_and_bad_shapes_are_errors() {
    let q_ref = [0.2, 0.5, 0.9, 0.4, -0.3];
    let s = AffineSubspace::katana_upright(&q_ref, &LIMITS).unwrap();
    assert!(matches!(
        s.to_reduced(&[0.2, 0.5, 0.9, 0.5, -0.3]),
        Err(HybridError::Upright { .. })
    ));
    assert!(matches!(
        s.to_reduced(&[0.0; 4]),
        Err(HybridError::DimensionMismatch { .. })
    ));
    let r = AffineSubspace::katana_upright(&q_ref[..4], &LIMITS);
    assert!(
        matches!(
            r,
            Err(HybridError::DimensionMismatch {
                what: "q_ref",
                expected: 5,
                got: 4
            })
        ),
        "short q_ref: {r:?}"
    );
    let r = AffineSubspace::new(vec![0.0; 2], vec![1.0; 3], vec![0.0], vec![1.0]);
    assert!(
        matches!(
            r,
            Err(HybridError::DimensionMismatch {
                expected: 2,
                got: 3,
                ..
            })
        ),
        "matrix of 3 entries for 2 x 1: {r:?}"
    );
    let r = AffineSubspace::new(vec![f64::NAN; 2], vec![1.0; 2], vec![0.0], vec![1.0]);
    assert!(
        matches!(
            r,
            Err(HybridError::Plan(splice_rrt::PlanError::NonFinite {
                index: 0,
                ..
            }))
        ),
        "NaN offset: {r:?}"
    );
    let r = AffineSubspace::new(vec![0.0; 2], vec![1.0; 2], vec![1.0], vec![0.0]);
    assert!(
        matches!(r, Err(HybridError::Plan(_))),
        "lower bound above upper: {r:?}"
    );
}
