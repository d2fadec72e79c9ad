//! Named constants of the crate (OMPL's `magic` idea): change them here, nowhere else.

/// Number of time steps every demonstration is resampled to before learning. The paper and the
/// LASA comparison protocol both use 100 steps on a normalised time axis s ∈ [0, 1].
pub const RESAMPLE_STEPS: usize = 100;

/// Relative asymmetry a covariance or precision matrix may have before it is rejected:
/// `|Aᵢⱼ − Aⱼᵢ| ≤ SYMMETRY_TOLERANCE · maxₖₗ |Aₖₗ|`. Round-off of products such as `J Σ Jᵀ` stays far
/// below it; a matrix typed in with a wrong entry does not. Accepted matrices are symmetrised.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Relative tolerance of the positive-semidefinite test of an information-form factor's precision:
/// the smallest eigenvalue must be ≥ `−PSD_TOLERANCE · max |λ|`. `Jᵀ Σ⁻¹ J` of a rank-deficient `J`
/// has exact zero eigenvalues that round-off turns into ±1e-16 · max |λ|.
pub const PSD_TOLERANCE: f64 = 1e-10;

/// Longest sequence dynamic time warping works on directly. Longer demonstrations are first
/// linearly resampled to this many samples, which bounds the O(N·M) direction table to
/// `DTW_MAX_SAMPLES²` bytes (4 MB) whatever the recording rate.
pub const DTW_MAX_SAMPLES: usize = 2000;

/// Per-channel standard deviation below which a channel counts as constant when z-scoring for
/// DTW; such a channel is only centred (divided by 1), so it adds nothing to the alignment cost.
pub const DTW_MIN_STD: f64 = 1e-12;
