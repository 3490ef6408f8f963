//! Whole-trial series: validation helpers and time derivatives.
//!
//! A trial is a set of equally sampled series (one sample every `sample_interval`
//! seconds). Functions that take a trial check it once, here, and name the
//! offending series and sample; the evaluation loops after that neither check
//! nor allocate.
//!
//! Velocities are time derivatives of sampled lengths (thesis 3.2.1 drives the
//! models with fascicle velocity derived from fascicle length; 4.2.2 computes
//! belly and fascicle velocities the same way).

use crate::error::{Error, Result};
use crate::num::{half_pi, lit, report};
use num_traits::Float;

/// How a derivative treats the two ends of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Boundary {
    /// The series is an open record: central differences inside, second-order
    /// one-sided differences at the first and last sample (first-order when the
    /// series has only two samples).
    #[default]
    Open,
    /// The series is exactly one period (a full crank cycle): sample `n` would
    /// equal sample `0`, so central differences wrap around. The last sample
    /// must **not** repeat the first (sample crank angles 0, Δθ, …, 360° − Δθ).
    Periodic,
}

impl Boundary {
    /// Fewest samples a derivative with this boundary needs.
    pub const fn min_samples(self) -> usize {
        match self {
            Boundary::Open => 2,
            Boundary::Periodic => 3,
        }
    }
}

/// Time derivative of an equally sampled series, returned as a new vector.
///
/// Central differences `(x[i+1] − x[i−1]) / (2 Δt)` inside; the ends follow
/// `boundary`. Units: those of `values` per second.
///
/// # Errors
/// Empty or too-short series, non-finite samples (with their index), and a
/// non-positive or non-finite `sample_interval`; a derivative beyond the
/// float's range ([`Error::NotRepresentable`]).
///
/// # Example
/// ```
/// use musculotendon::series::{derivative, Boundary};
/// // x = 2 t sampled every 0.1 s has derivative 2 everywhere.
/// let x = [0.0, 0.2, 0.4, 0.6];
/// let v = derivative(&x, 0.1, Boundary::Open)?;
/// for vi in v { assert!((vi - 2.0f64).abs() < 1e-12); }
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[must_use = "returns a newly allocated output; `derivative_into` fills a buffer you reuse"]
pub fn derivative<T: Float>(values: &[T], sample_interval: T, boundary: Boundary) -> Result<Vec<T>> {
    let mut out = vec![T::zero(); values.len()];
    derivative_into(values, sample_interval, boundary, &mut out)?;
    Ok(out)
}

/// Time derivative of an equally sampled series, written into `out`
/// (same length as `values`). See [`derivative`].
///
/// # Errors
/// As [`derivative`], plus [`Error::BufferLength`] when `out` has the wrong length.
pub fn derivative_into<T: Float>(
    values: &[T],
    sample_interval: T,
    boundary: Boundary,
    out: &mut [T],
) -> Result<()> {
    check_sample_interval(sample_interval)?;
    check_min_len("values", values, boundary.min_samples())?;
    check_finite("values", values)?;
    check_buffer("out", out, values.len())?;
    let inv_two_dt = T::one() / (lit::<T>(2.0) * sample_interval);
    for (i, o) in out.iter_mut().enumerate() {
        *o = finite_result(
            "a derivative (differences over the sample interval)",
            central_difference(values, i, inv_two_dt, boundary),
        )?;
    }
    Ok(())
}

/// Derivative at sample `i` of a series already validated for `boundary`
/// (`values.len() >= boundary.min_samples()`), with `inv_two_dt = 1 / (2 Δt)`.
///
/// This is the unchecked kernel the trial loops call per sample.
#[inline(always)]
pub(crate) fn central_difference<T: Float>(values: &[T], i: usize, inv_two_dt: T, boundary: Boundary) -> T {
    let n = values.len();
    debug_assert!(n >= boundary.min_samples() && i < n);
    if i > 0 && i + 1 < n {
        return (values[i + 1] - values[i - 1]) * inv_two_dt;
    }
    match boundary {
        Boundary::Periodic => {
            let (next, prev) = if i == 0 { (values[1], values[n - 1]) } else { (values[0], values[n - 2]) };
            (next - prev) * inv_two_dt
        }
        Boundary::Open if n == 2 => (values[1] - values[0]) * (inv_two_dt + inv_two_dt),
        Boundary::Open => {
            let three: T = lit(3.0);
            let four: T = lit(4.0);
            if i == 0 {
                (-three * values[0] + four * values[1] - values[2]) * inv_two_dt
            } else {
                (three * values[n - 1] - four * values[n - 2] + values[n - 3]) * inv_two_dt
            }
        }
    }
}

/// A clamped cubic spline through equally sampled values: C², with end
/// slopes from four-point one-sided differences, so that values are O(Δt⁴)
/// and slopes O(Δt³) accurate for smooth data. What an adaptive integrator
/// reads between the samples of a trial (crate-private).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CubicSpline<T> {
    values: Vec<T>,
    /// Second derivatives at the samples.
    second: Vec<T>,
    /// 1/h, h²/6 and h/6, for `at`.
    inverse_interval: T,
    h2_6: T,
    h_6: T,
}

impl<T: Float> CubicSpline<T> {
    /// The spline of `values` (at least one; one or two give a constant or a line).
    pub(crate) fn new(values: &[T], sample_interval: T) -> Self {
        let n = values.len();
        let h = sample_interval;
        let mut second = vec![T::zero(); n];
        if n >= 3 {
            let six: T = lit(6.0);
            // End slopes: 4-point one-sided differences (3-point for three samples).
            let (s0, s1) = if n >= 4 {
                let c = |a: f64, b: f64, c: f64, d: f64, y: [T; 4]| {
                    (lit::<T>(a) * y[0] + lit::<T>(b) * y[1] + lit::<T>(c) * y[2] + lit::<T>(d) * y[3])
                        / (six * h)
                };
                (
                    c(-11.0, 18.0, -9.0, 2.0, [values[0], values[1], values[2], values[3]]),
                    c(11.0, -18.0, 9.0, -2.0, [values[n - 1], values[n - 2], values[n - 3], values[n - 4]]),
                )
            } else {
                let two_h = h + h;
                (
                    (-lit::<T>(3.0) * values[0] + lit::<T>(4.0) * values[1] - values[2]) / two_h,
                    (lit::<T>(3.0) * values[2] - lit::<T>(4.0) * values[1] + values[0]) / two_h,
                )
            };
            // The clamped spline's tridiagonal system, by the Thomas algorithm:
            // 2M₀ + M₁ = 6/h ((y₁−y₀)/h − s₀); M_{i−1} + 4M_i + M_{i+1} = 6 δ²y_i/h²;
            // M_{n−2} + 2M_{n−1} = 6/h (s₁ − (y_{n−1}−y_{n−2})/h).
            let rhs = |i: usize| -> T {
                if i == 0 {
                    six / h * ((values[1] - values[0]) / h - s0)
                } else if i == n - 1 {
                    six / h * (s1 - (values[n - 1] - values[n - 2]) / h)
                } else {
                    six * (values[i + 1] - values[i] - values[i] + values[i - 1]) / (h * h)
                }
            };
            let diagonal = |i: usize| -> T { if i == 0 || i == n - 1 { lit(2.0) } else { lit(4.0) } };
            let mut upper = vec![T::zero(); n];
            upper[0] = T::one() / diagonal(0);
            second[0] = rhs(0) / diagonal(0);
            for i in 1..n {
                let denominator = diagonal(i) - upper[i - 1];
                upper[i] = T::one() / denominator;
                second[i] = (rhs(i) - second[i - 1]) / denominator;
            }
            for i in (0..n - 1).rev() {
                second[i] = second[i] - upper[i] * second[i + 1];
            }
        }
        let six: T = lit(6.0);
        Self {
            values: values.to_vec(),
            second,
            inverse_interval: T::one() / h,
            h2_6: h * h / six,
            h_6: h / six,
        }
    }

    /// (value, derivative) at time `t` (s) from the first sample; clamped to the
    /// first and last interval outside the record.
    #[inline]
    pub(crate) fn at(&self, t: T) -> (T, T) {
        let n = self.values.len();
        if n == 1 {
            return (self.values[0], T::zero());
        }
        let position = t * self.inverse_interval;
        // (Truncation is the floor for the non-negative position.)
        let i = position.max(T::zero()).to_usize().unwrap_or(0).min(n - 2);
        let b = position - lit(i as f64);
        let a = T::one() - b;
        let (y0, y1, m0, m1) = (self.values[i], self.values[i + 1], self.second[i], self.second[i + 1]);
        let value = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * self.h2_6;
        let three: T = lit(3.0);
        let slope = (y1 - y0) * self.inverse_interval
            + ((three * b * b - T::one()) * m1 - (three * a * a - T::one()) * m0) * self.h_6;
        (value, slope)
    }
}

/// The most samples (or grid points) the crate generates from a count a caller
/// passes: 2²⁸ (268 435 456; 2 GiB of f64, a day and a half at 2 kHz). A
/// larger count is an [`Error::InvalidInput`] before anything is allocated,
/// not an allocation that aborts the process.
pub const MAX_SAMPLES: usize = 1 << 28;

// ---------------------------------------------------------------------------
// Validation helpers (crate-wide). Each names the series and the sample.
// ---------------------------------------------------------------------------

/// A count of samples to generate: in `least ..= MAX_SAMPLES` ([`MAX_SAMPLES`]),
/// `expected` saying so in words.
pub(crate) fn check_count(
    name: &'static str,
    count: usize,
    least: usize,
    expected: &'static str,
) -> Result<()> {
    if (least..=MAX_SAMPLES).contains(&count) {
        Ok(())
    } else {
        Err(Error::InvalidInput { name, value: count as f64, expected })
    }
}

/// A sample interval: [`positive_normal`] (its reciprocal, the sample rate, finite).
pub(crate) fn check_sample_interval<T: Float>(dt: T) -> Result<()> {
    if positive_normal(dt) { Ok(()) } else { Err(Error::InvalidTimeStep { value: report(dt) }) }
}

pub(crate) fn check_nonempty<T>(series: &'static str, values: &[T]) -> Result<()> {
    if values.is_empty() { Err(Error::EmptySeries { series }) } else { Ok(()) }
}

pub(crate) fn check_min_len<T>(series: &'static str, values: &[T], needed: usize) -> Result<()> {
    check_nonempty(series, values)?;
    if values.len() < needed {
        Err(Error::SeriesTooShort { series, needed, found: values.len() })
    } else {
        Ok(())
    }
}

pub(crate) fn check_same_len<T, U>(
    series: &'static str,
    values: &[T],
    reference: &'static str,
    reference_values: &[U],
) -> Result<()> {
    if values.len() == reference_values.len() {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            series,
            reference,
            expected: reference_values.len(),
            found: values.len(),
        })
    }
}

pub(crate) fn check_buffer<T>(buffer: &'static str, out: &[T], expected: usize) -> Result<()> {
    if out.len() == expected {
        Ok(())
    } else {
        Err(Error::BufferLength { buffer, expected, found: out.len() })
    }
}

pub(crate) fn check_finite<T: Float>(series: &'static str, values: &[T]) -> Result<()> {
    // A branch-free pass (it vectorises) finds whether there is an offender;
    // only then is the first one looked for.
    if crate::num::all_finite(values) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite { series, index, value: report(values[index]) }),
    }
}

/// Checks every sample is finite and satisfies `ok`, else names the first offender.
pub(crate) fn check_each<T: Float>(
    series: &'static str,
    values: &[T],
    expected: &'static str,
    ok: impl Fn(T) -> bool,
) -> Result<()> {
    check_each_of(series, values, |&v| v, expected, ok)
}

/// As [`check_each`], for the value `value` reads from each sample (one element
/// of a sample of several).
pub(crate) fn check_each_of<T: Float, S>(
    series: &'static str,
    values: &[S],
    value: impl Fn(&S) -> T,
    expected: &'static str,
    ok: impl Fn(T) -> bool,
) -> Result<()> {
    for (index, sample) in values.iter().enumerate() {
        let v = value(sample);
        if !v.is_finite() {
            return Err(Error::NonFinite { series, index, value: report(v) });
        }
        if !ok(v) {
            return Err(Error::OutOfRange { series, index, value: report(v), expected });
        }
    }
    Ok(())
}

/// Lengths of a body's parts (MTU, belly, tendon): in (0, 10] m
/// ([`MAX_BODY_LENGTH`]), the first offender named (a length in mm is caught;
/// forces and sums of lengths stay finite).
pub(crate) fn check_body_lengths<T: Float>(series: &'static str, values: &[T]) -> Result<()> {
    check_each(series, values, BODY_LENGTH_DOMAIN, body_length_ok)
}

/// One length of a body's part: as [`check_body_lengths`].
pub(crate) fn check_body_length<T: Float>(name: &'static str, value: T) -> Result<()> {
    check_input(name, value, BODY_LENGTH_DOMAIN, body_length_ok)
}

const BODY_LENGTH_DOMAIN: &str = "in (0, 10] m (a length in mm?)";

fn body_length_ok<T: Float>(length: T) -> bool {
    length > T::zero() && length <= lit(MAX_BODY_LENGTH)
}

/// The longest MTU, belly or tendon length a series may hold: 10 m.
pub const MAX_BODY_LENGTH: f64 = 10.0;

pub(crate) fn check_pennations<T: Float>(series: &'static str, values: &[T]) -> Result<()> {
    let limit = half_pi::<T>();
    check_each(series, values, "[0, π/2) rad", |v| v >= T::zero() && v < limit)
}

pub(crate) fn check_unit_interval<T: Float>(series: &'static str, values: &[T]) -> Result<()> {
    check_each(series, values, "[0, 1]", |v| v >= T::zero() && v <= T::one())
}

/// Validates one scalar input (an argument or state field) against a predicate.
pub(crate) fn check_input<T: Float>(
    name: &'static str,
    value: T,
    expected: &'static str,
    ok: impl Fn(T) -> bool,
) -> Result<()> {
    check_scalar(value, ok).map_err(|value| Error::InvalidInput { name, value, expected })
}

/// Validates one model parameter against a predicate.
pub(crate) fn check_parameter<T: Float>(
    name: &'static str,
    value: T,
    expected: &'static str,
    ok: impl Fn(T) -> bool,
) -> Result<()> {
    check_scalar(value, ok).map_err(|value| Error::InvalidParameter { name, value, expected })
}

/// `Ok` when `value` is finite and satisfies `ok`; else the value to report.
fn check_scalar<T: Float>(value: T, ok: impl Fn(T) -> bool) -> core::result::Result<(), f64> {
    if value.is_finite() && ok(value) { Ok(()) } else { Err(report(value)) }
}

/// A computed result, `Ok` where finite, else [`Error::NotRepresentable`] naming it.
pub(crate) fn finite_result<T: Float>(quantity: &'static str, value: T) -> Result<T> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotRepresentable { quantity, value: report(value) })
    }
}

/// Whether `v` is a positive number whose reciprocal is one too: a normal
/// float from the least normal number (2.2e-308 in f64, 1.2e-38 in f32) to its
/// reciprocal (4.5e307, 8.5e37). A subnormal passes "finite and > 0" but its
/// reciprocal overflows, and turns a curve's documented value (F̂_v(0) = 1)
/// into NaN.
pub(crate) fn positive_normal<T: Float>(v: T) -> bool {
    v >= T::min_positive_value() && v <= T::one() / T::min_positive_value()
}

/// The domain of [`positive_normal`], in words.
pub(crate) const POSITIVE_NORMAL: &str = "finite and > 0, a normal float whose reciprocal is too (2.2e-308 to 4.5e307 in f64, 1.2e-38 to 8.5e37 in f32)";

/// The hard domain of an activation or deactivation time constant: 0.1 ms
/// to 10 s (activation dynamics run at 10 to 100 ms; 35 typed for 35 ms is
/// caught). The plausibility report flags those outside 1 ms to 1 s.
pub const TIME_CONSTANT_RANGE: [f64; 2] = [1e-4, 10.0];

/// A time constant within [`TIME_CONSTANT_RANGE`].
pub(crate) fn check_time_constant<T: Float>(name: &'static str, value: T) -> Result<()> {
    let [lo, hi] = TIME_CONSTANT_RANGE;
    check_parameter(name, value, "in [1e-4, 10] s (a value in ms typed as s?)", |t| {
        t >= lit(lo) && t <= lit(hi)
    })
}

/// The largest F_max a muscle may have, in N (10⁶: several times any muscle's).
pub const MAX_ISOMETRIC_FORCE: f64 = 1e6;

/// The range of a normalising length l_0, in m: 0.1 mm to 10 m.
pub const NORMALIZING_LENGTH_RANGE: [f64; 2] = [1e-4, 10.0];

/// A muscle's or tendon's characteristic length (l_0, a tendon slack length)
/// within [`NORMALIZING_LENGTH_RANGE`]: 0.1 mm to 10 m, so that a length typed
/// in mm is caught.
pub(crate) fn check_length_parameter<T: Float>(name: &'static str, value: T) -> Result<()> {
    let [lo, hi] = NORMALIZING_LENGTH_RANGE;
    check_parameter(name, value, "in [1e-4, 10] m (a length in mm?)", |l| l >= lit(lo) && l <= lit(hi))
}

/// An F_max (N) in (0, [`MAX_ISOMETRIC_FORCE`]].
pub(crate) fn check_max_isometric_force<T: Float>(name: &'static str, value: T) -> Result<()> {
    check_parameter(name, value, "in (0, 1e6] N", |f| positive_normal(f) && f <= lit(MAX_ISOMETRIC_FORCE))
}

/// A parameter that must be strictly positive: [`positive_normal`].
pub(crate) fn check_positive_parameter<T: Float>(name: &'static str, value: T) -> Result<()> {
    check_parameter(name, value, POSITIVE_NORMAL, positive_normal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn open_derivative_is_exact_for_quadratics() {
        // x = t², dx/dt = 2t; second-order one-sided ends are exact for quadratics.
        let dt = 0.1;
        let x: Vec<f64> = (0..6).map(|i| (i as f64 * dt).powi(2)).collect();
        let v = derivative(&x, dt, Boundary::Open).unwrap();
        for (i, vi) in v.iter().enumerate() {
            assert_relative_eq!(*vi, 2.0 * i as f64 * dt, epsilon = 1e-12);
        }
    }

    #[test]
    fn two_sample_open_derivative_is_the_forward_difference() {
        let v = derivative(&[1.0f64, 1.5], 0.25, Boundary::Open).unwrap();
        assert_relative_eq!(v[0], 2.0, epsilon = 1e-12);
        assert_relative_eq!(v[1], 2.0, epsilon = 1e-12);
    }

    #[test]
    fn periodic_derivative_wraps_around() {
        // sin over one period, 64 samples, last sample not repeating the first.
        let n = 64;
        let period = 2.0f64;
        let dt = period / n as f64;
        let w = 2.0 * std::f64::consts::PI / period;
        let x: Vec<f64> = (0..n).map(|i| (w * i as f64 * dt).sin()).collect();
        let v = derivative(&x, dt, Boundary::Periodic).unwrap();
        // Central differences of sin(wt) give w cos(wt) · sin(w dt)/(w dt).
        let damping = (w * dt).sin() / (w * dt);
        for (i, vi) in v.iter().enumerate() {
            assert_relative_eq!(*vi, w * (w * i as f64 * dt).cos() * damping, epsilon = 1e-12);
        }
    }

    /// The spline of sin(3t) sampled every 10 ms: values to O(h⁴), slopes to O(h³), ends included.
    #[test]
    fn cubic_spline_interpolates_to_fourth_order() {
        let worst = |h: f64| {
            let values: Vec<f64> =
                (0..=(1.0 / h).round() as usize).map(|i| (3.0 * i as f64 * h).sin()).collect();
            let spline = CubicSpline::new(&values, h);
            let (mut value, mut slope) = (0.0f64, 0.0f64);
            for k in 0..=997 {
                let t = k as f64 * 1e-3;
                let (y, dy) = spline.at(t);
                value = value.max((y - (3.0 * t).sin()).abs());
                slope = slope.max((dy - 3.0 * (3.0 * t).cos()).abs());
            }
            (value, slope)
        };
        let (coarse, fine) = (worst(0.02), worst(0.01));
        assert!(coarse.0 / fine.0 > 12.0 && coarse.1 / fine.1 > 6.0, "{coarse:?} {fine:?}");
        assert!(fine.0 < 1e-7, "{fine:?}");
        // Samples are reproduced exactly, and a line is a line.
        let line = CubicSpline::new(&[1.0, 2.0], 0.5);
        assert_eq!(line.at(0.25), (1.5, 2.0));
    }

    #[test]
    fn derivative_rejects_bad_input() {
        assert_eq!(derivative::<f64>(&[], 0.1, Boundary::Open), Err(Error::EmptySeries { series: "values" }));
        assert!(matches!(
            derivative(&[1.0f64], 0.1, Boundary::Open),
            Err(Error::SeriesTooShort { needed: 2, found: 1, .. })
        ));
        assert!(matches!(
            derivative(&[1.0f64, 2.0], 0.1, Boundary::Periodic),
            Err(Error::SeriesTooShort { needed: 3, .. })
        ));
        assert!(matches!(
            derivative(&[1.0f64, f64::NAN, 2.0], 0.1, Boundary::Open),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            derivative(&[1.0f64, 2.0], 0.0, Boundary::Open),
            Err(Error::InvalidTimeStep { .. })
        ));
        assert!(matches!(
            derivative(&[1.0f64, 2.0], -0.1, Boundary::Open),
            Err(Error::InvalidTimeStep { .. })
        ));
        let mut out = [0.0f64; 3];
        assert!(matches!(
            derivative_into(&[1.0f64, 2.0], 0.1, Boundary::Open, &mut out),
            Err(Error::BufferLength { expected: 2, found: 3, .. })
        ));
    }
}
