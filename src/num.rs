//! Small numeric helpers shared by every module (crate-private).

use num_traits::Float;

/// Converts an `f64` literal to the working float type.
///
/// For `f32` and `f64` the conversion always succeeds; a custom `Float` type
/// that cannot represent the literal gets NaN, which every validating
/// constructor rejects, so the failure cannot pass silently.
#[inline(always)]
pub(crate) fn lit<T: Float>(x: f64) -> T {
    T::from(x).unwrap_or_else(T::nan)
}

/// Converts a working-precision value to `f64` for error reports.
#[inline]
pub(crate) fn report<T: Float>(x: T) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

/// π/2 in the working precision.
#[inline(always)]
pub(crate) fn half_pi<T: Float>() -> T {
    lit(core::f64::consts::FRAC_PI_2)
}
