//! Named constants of the hybrid layer, each with the reason for its value.

/// Upright constraint: the Newton projection stops when ‖f(q)‖ is below this fraction of the
/// tilt tolerance. ‖f‖ is the sine of the tilt, so a projected state sits well inside the
/// band that edges are checked against (`edge_tolerance` = the tolerance itself): interpolated
/// states between two projected ones drift off the constraint a little, and a tenth of the band
/// leaves them room without making the projection iterate towards machine precision.
pub const PROJECTION_TOLERANCE_FRACTION: f64 = 0.1;

/// Upright constraint: the world x axis seeds the basis orthogonal to "up" unless `|up · x|`
/// is at least this large (then y seeds it). Any value well below 1 keeps the cross product
/// `up × seed` far from zero, so the basis is accurate; 0.9 means the seed is at least 25°
/// from "up".
pub const BASIS_SEED_MAX_COSINE: f64 = 0.9;

/// Affine subspace: the least-squares residual below which a configuration counts as lying on
/// the subspace. Configurations that came from the subspace carry only rounding error (about
/// 1e-15 per joint); 1e-9 accepts those and refuses anything a person would call off it.
pub const ON_SUBSPACE_TOLERANCE: f64 = 1e-9;
