//! Small numeric helpers shared by every module (crate-private).

use num_traits::Float;

/// Converts an `f64` literal to the working float type.
///
/// For `f32` and `f64` the conversion cannot fail. A custom `Float` type that
/// cannot represent the literal gets NaN rather than a panic: validating
/// constructors reject it, and a preset built from it yields NaN forces,
/// which no metric accepts.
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

/// An angle wrapped into (−π, π], in rad.
pub(crate) fn wrap_signed<T: Float + num_traits::FloatConst>(x: T) -> T {
    let two_pi = T::PI() + T::PI();
    let y = x - two_pi * (x / two_pi).round();
    if y <= -T::PI() { y + two_pi } else { y }
}

/// An angle wrapped into [0, 2π), in rad.
pub(crate) fn wrap_positive<T: Float + num_traits::FloatConst>(x: T) -> T {
    let two_pi = T::PI() + T::PI();
    let y = x - two_pi * (x / two_pi).floor();
    if y >= two_pi { y - two_pi } else { y }
}
