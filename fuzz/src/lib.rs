//! Helpers shared by the fuzz targets in `fuzz_targets/`: splitting raw inputs, checking error
//! messages, and the numeric checks several targets make.
//!
//! Every target asserts invariants of the result, not only the absence of a panic; a failed
//! assertion is a crash that libFuzzer saves under `fuzz/artifacts/<target>/`.

use std::fmt::Display;

/// Splits a raw input at its first NUL byte: the part before, and the part after (if any).
/// Targets that read two files (a demonstration CSV and its sidecar) take them this way, so
/// plain text seeds stay readable.
pub fn split_nul(data: &[u8]) -> (&[u8], Option<&[u8]>) {
    match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    }
}

/// An error must say something: its message is one non-empty line or more, and formatting it
/// must not panic.
pub fn check_message(e: &impl Display) {
    let message = e.to_string();
    assert!(!message.trim().is_empty(), "an error with an empty message");
}

/// Whether every value is finite.
pub fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// A number drawn the way bad data looks: mostly ordinary values on a coarse grid (so that
/// duplicates and exact ties happen), plus the raw bits of any `f64` (NaN, ±∞, subnormals,
/// huge values) and a list of edge cases. Targets that need well-formed values filter them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

/// The edge cases [`Num`] draws from.
const SPECIAL: [f64; 14] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MIN_POSITIVE,
    f64::EPSILON,
    1e-300,
    1e300,
    f64::MAX,
    f64::MIN,
    5e-324,
];

impl<'a> arbitrary::Arbitrary<'a> for Num {
    fn arbitrary(u: &mut arbitrary::Unstructured<'a>) -> arbitrary::Result<Self> {
        Ok(Num(match u.int_in_range(0u8..=7)? {
            // A grid of 1/16 in [-8, 8): ordinary data, with ties.
            0..=4 => f64::from(i8::arbitrary(u)?) / 16.0,
            5 => f64::from_bits(u64::arbitrary(u)?),
            6 => SPECIAL[usize::from(u.int_in_range(0u8..=13)?)],
            // A wide but finite range of magnitudes: 10^-12 … 10^12 with a sign.
            _ => {
                let e = f64::from(u.int_in_range(-12i8..=12)?);
                let m = f64::from(u.int_in_range(1u8..=99)?) / 10.0;
                if bool::arbitrary(u)? {
                    -m * 10f64.powf(e)
                } else {
                    m * 10f64.powf(e)
                }
            }
        }))
    }

    fn size_hint(_depth: usize) -> (usize, Option<usize>) {
        (2, Some(9))
    }
}

/// The values of a slice of [`Num`]s.
pub fn nums(v: &[Num]) -> Vec<f64> {
    v.iter().map(|n| n.0).collect()
}

/// The eigenvalues (ascending) of a matrix's symmetric part, computed on the matrix scaled to a
/// largest entry of 1 (entries near `f64::MAX` must not overflow inside the solver); `None` if
/// an entry or a scaled-back eigenvalue is not finite.
pub fn sym_eigenvalues(m: &nalgebra::DMatrix<f64>) -> Option<Vec<f64>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if scale == 0.0 {
        return Some(vec![0.0; m.nrows()]);
    }
    let unit = m / scale;
    let sym = (&unit + unit.transpose()) * 0.5;
    let mut ev: Vec<f64> = sym
        .symmetric_eigenvalues()
        .iter()
        .map(|l| l * scale)
        .collect();
    ev.sort_by(f64::total_cmp);
    ev.iter().all(|l| l.is_finite()).then_some(ev)
}
