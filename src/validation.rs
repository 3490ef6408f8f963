//! Scoring a model against a reference (thesis 3.2.6, 4.2.4).
//!
//! The thesis compares predicted forces with ultrasound-based estimates "using
//! two measures: the coefficient of determination r² and the root mean square
//! error (RMSE)", where r² "was determined using correlation analysis": it is
//! the square of Pearson's r ([`r_squared`]). The textbook coefficient of
//! determination 1 − SS_res/SS_tot is a different number (it penalises bias and
//! gain errors, and can be negative); it is offered under its own name,
//! [`coefficient_of_determination`].
//!
//! Every function takes `predicted` then `reference`, validates both (equal,
//! non-zero lengths; finite samples) and names the offending sample.

use crate::error::{Error, Result};
use crate::num::report;
use crate::series::{check_finite, check_nonempty, check_same_len};
use num_traits::Float;

fn check_pair<T: Float>(predicted: &[T], reference: &[T]) -> Result<()> {
    check_nonempty("reference", reference)?;
    check_same_len("predicted", predicted, "reference", reference)?;
    check_finite("predicted", predicted)?;
    check_finite("reference", reference)
}

fn check_scale<T: Float>(scale: T) -> Result<()> {
    crate::series::check_input("scale", scale, "finite and > 0", |s| s > T::zero())
}

fn count<T: Float>(n: usize) -> T {
    T::from(n).unwrap_or_else(T::nan)
}

fn mean<T: Float>(x: &[T]) -> T {
    x.iter().fold(T::zero(), |acc, &v| acc + v) / count(x.len())
}

/// Whether Σ (x − x̄)² = `sum_of_squares` is zero to rounding: an RMS deviation
/// of at most 1024 ε max |x| (2.3e-13 relative in f64), the scatter that
/// rounding and a solver's tolerance leave on a quantity that is constant in
/// exact arithmetic (the geometry solver's pennation at n = 1, C_apo = 0
/// scatters by 5e-15). Its r² would be the correlation of that noise.
fn constant_to_rounding<T: Float>(x: &[T], sum_of_squares: T) -> bool {
    let peak = x.iter().fold(T::zero(), |m, v| m.max(v.abs()));
    let floor = T::epsilon() * T::from(1024.0).unwrap_or_else(T::nan) * peak;
    sum_of_squares <= count::<T>(x.len()) * floor * floor
}

/// Pearson's correlation coefficient r between `predicted` and `reference`.
///
/// # Errors
/// Empty, unequal-length or non-finite series; [`Error::ZeroVariance`] when
/// either series is constant, or constant to rounding (an RMS deviation of at
/// most 1024 ε of its largest magnitude, 2.3e-13 in f64: r would correlate
/// rounding noise).
pub fn pearson_r<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    check_pair(predicted, reference)?;
    let (mp, mr) = (mean(predicted), mean(reference));
    let (mut spp, mut srr, mut spr) = (T::zero(), T::zero(), T::zero());
    for (&p, &r) in predicted.iter().zip(reference) {
        let (dp, dr) = (p - mp, r - mr);
        spp = spp + dp * dp;
        srr = srr + dr * dr;
        spr = spr + dp * dr;
    }
    for (series, x, s) in [("predicted", predicted, spp), ("reference", reference, srr)] {
        if constant_to_rounding(x, s) {
            return Err(Error::ZeroVariance { series, metric: "Pearson's r" });
        }
    }
    // Clamp rounding that would put |r| a hair above 1.
    Ok((spr / (spp.sqrt() * srr.sqrt())).max(-T::one()).min(T::one()))
}

/// The thesis's r² (3.2.6): the square of Pearson's r, in [0, 1]. Invariant to
/// any affine map of either series (it scores shape, not gain or offset).
///
/// # Errors
/// As [`pearson_r`].
///
/// # Example
/// ```
/// use musculotendon::validation::r_squared;
/// let reference = [0.0, 1.0, 3.0, 2.0];
/// let predicted: Vec<f64> = reference.iter().map(|x| 10.0 + 0.5 * x).collect();
/// assert!((r_squared(&predicted, &reference)? - 1.0).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn r_squared<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    let r = pearson_r(predicted, reference)?;
    Ok(r * r)
}

/// The coefficient of determination R² = 1 − SS_res / SS_tot, with
/// SS_res = Σ (predicted − reference)² and SS_tot = Σ (reference − mean)².
/// 1 for a perfect prediction; negative when worse than the reference mean.
///
/// # Errors
/// Empty, unequal-length or non-finite series; [`Error::ZeroVariance`] when
/// `reference` is constant (to rounding, as in [`pearson_r`]).
pub fn coefficient_of_determination<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    check_pair(predicted, reference)?;
    let mr = mean(reference);
    let (mut ss_res, mut ss_tot) = (T::zero(), T::zero());
    for (&p, &r) in predicted.iter().zip(reference) {
        ss_res = ss_res + (p - r) * (p - r);
        ss_tot = ss_tot + (r - mr) * (r - mr);
    }
    if constant_to_rounding(reference, ss_tot) {
        return Err(Error::ZeroVariance { series: "reference", metric: "the coefficient of determination" });
    }
    Ok(T::one() - ss_res / ss_tot)
}

/// Root mean square error sqrt(mean((predicted − reference)²)), in the units of the series.
///
/// # Errors
/// Empty, unequal-length or non-finite series.
pub fn rmse<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    check_pair(predicted, reference)?;
    let ss = predicted.iter().zip(reference).fold(T::zero(), |acc, (&p, &r)| acc + (p - r) * (p - r));
    Ok((ss / count(predicted.len())).sqrt())
}

/// RMSE divided by `scale`, e.g. F_max for the thesis's "RMSE (% F_max)"
/// (multiply by 100 for per cent).
///
/// # Errors
/// As [`rmse`]; `scale` not finite or ≤ 0.
pub fn normalized_rmse<T: Float>(predicted: &[T], reference: &[T], scale: T) -> Result<T> {
    check_scale(scale)?;
    Ok(rmse(predicted, reference)? / scale)
}

/// Mean absolute error mean(|predicted − reference|).
///
/// # Errors
/// Empty, unequal-length or non-finite series.
pub fn mean_absolute_error<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    check_pair(predicted, reference)?;
    let s = predicted.iter().zip(reference).fold(T::zero(), |acc, (&p, &r)| acc + (p - r).abs());
    Ok(s / count(predicted.len()))
}

/// Difference of the peaks, max(predicted) − max(reference): positive when the
/// model over-predicts the peak (thesis 3.3, "differences in peak forces").
/// The peaks may fall at different samples.
///
/// # Errors
/// Empty, unequal-length or non-finite series.
pub fn peak_difference<T: Float>(predicted: &[T], reference: &[T]) -> Result<T> {
    check_pair(predicted, reference)?;
    let peak = |x: &[T]| x.iter().copied().fold(T::neg_infinity(), T::max);
    Ok(peak(predicted) - peak(reference))
}

/// Every metric of this module for one prediction, with RMSE, MAE and peak
/// difference also normalised by a scale (F_max for forces, l_0 for lengths).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison<T> {
    /// Square of Pearson's r (the thesis's r²).
    pub r_squared: T,
    /// 1 − SS_res / SS_tot.
    pub coefficient_of_determination: T,
    /// RMSE in the series' units.
    pub rmse: T,
    /// RMSE / scale.
    pub normalized_rmse: T,
    /// Mean absolute error in the series' units.
    pub mean_absolute_error: T,
    /// max(predicted) − max(reference), in the series' units.
    pub peak_difference: T,
    /// Peak difference / scale.
    pub normalized_peak_difference: T,
}

impl<T: Float> Comparison<T> {
    /// Scores `predicted` against `reference`, normalising by `scale`.
    ///
    /// # Errors
    /// As the individual metrics; `scale` not finite or ≤ 0.
    ///
    /// # Example
    /// ```
    /// use musculotendon::validation::Comparison;
    /// let reference = [100.0, 400.0, 900.0, 300.0];
    /// let predicted = [120.0, 380.0, 950.0, 280.0];
    /// let c = Comparison::new(&predicted, &reference, 1000.0)?; // F_max = 1000 N
    /// assert!(c.r_squared > 0.99);
    /// assert!((c.peak_difference - 50.0f64).abs() < 1e-12);
    /// assert!((c.normalized_rmse - c.rmse / 1000.0).abs() < 1e-15);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn new(predicted: &[T], reference: &[T], scale: T) -> Result<Self> {
        check_scale(scale)?;
        let rmse = rmse(predicted, reference)?;
        let peak_difference = peak_difference(predicted, reference)?;
        Ok(Self {
            r_squared: r_squared(predicted, reference)?,
            coefficient_of_determination: coefficient_of_determination(predicted, reference)?,
            rmse,
            normalized_rmse: rmse / scale,
            mean_absolute_error: mean_absolute_error(predicted, reference)?,
            peak_difference,
            normalized_peak_difference: peak_difference / scale,
        })
    }
}

impl<T: Float> core::fmt::Display for Comparison<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "r² = {:.3}, R² = {:.3}, RMSE = {:.4} ({:.2} % of scale), MAE = {:.4}, peak difference = {:.4} ({:.2} %)",
            report(self.r_squared),
            report(self.coefficient_of_determination),
            report(self.rmse),
            100.0 * report(self.normalized_rmse),
            report(self.mean_absolute_error),
            report(self.peak_difference),
            100.0 * report(self.normalized_peak_difference),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hand_computed_metrics() {
        // reference 1, 2, 3, 4; predicted 2, 2, 2, 5: differences 1, 0, −1, 1.
        let reference = [1.0f64, 2.0, 3.0, 4.0];
        let predicted = [2.0f64, 2.0, 2.0, 5.0];
        assert_relative_eq!(rmse(&predicted, &reference).unwrap(), (3.0f64 / 4.0).sqrt(), epsilon = 1e-15);
        assert_relative_eq!(mean_absolute_error(&predicted, &reference).unwrap(), 0.75, epsilon = 1e-15);
        assert_relative_eq!(peak_difference(&predicted, &reference).unwrap(), 1.0, epsilon = 1e-15);
        // SS_res = 3, SS_tot = 5 → R² = 0.4.
        assert_relative_eq!(
            coefficient_of_determination(&predicted, &reference).unwrap(),
            0.4,
            epsilon = 1e-15
        );
        // Means 2.75 and 2.5; Σdp·dr = 4.5, Σdp² = 6.75, Σdr² = 5 → r = 4.5/sqrt(33.75).
        let r = 4.5 / 33.75f64.sqrt();
        assert_relative_eq!(pearson_r(&predicted, &reference).unwrap(), r, epsilon = 1e-15);
        assert_relative_eq!(r_squared(&predicted, &reference).unwrap(), r * r, epsilon = 1e-15);
        assert_relative_eq!(
            normalized_rmse(&predicted, &reference, 10.0).unwrap(),
            0.0075f64.sqrt(),
            epsilon = 1e-15
        );
    }

    #[test]
    fn errors() {
        assert!(matches!(rmse::<f64>(&[], &[]), Err(Error::EmptySeries { series: "reference" })));
        assert!(matches!(
            rmse(&[1.0f64], &[1.0, 2.0]),
            Err(Error::LengthMismatch { series: "predicted", expected: 2, found: 1, .. })
        ));
        assert!(matches!(
            rmse(&[1.0f64, f64::INFINITY], &[1.0, 2.0]),
            Err(Error::NonFinite { series: "predicted", index: 1, .. })
        ));
        assert!(matches!(
            r_squared(&[1.0f64, 2.0], &[3.0, 3.0]),
            Err(Error::ZeroVariance { series: "reference", .. })
        ));
        assert!(matches!(
            r_squared(&[1.0f64, 1.0], &[3.0, 4.0]),
            Err(Error::ZeroVariance { series: "predicted", .. })
        ));
        // Constant to rounding counts as constant: r² would correlate noise.
        let noisy_constant = [0.3f64, 0.3 + 5.6e-17, 0.3 - 5.6e-17, 0.3];
        assert!(matches!(
            r_squared(&noisy_constant, &[1.0, 2.0, 3.0, 4.0]),
            Err(Error::ZeroVariance { series: "predicted", .. })
        ));
        assert!(r_squared(&[0.3f64, 0.3 + 1e-11, 0.3, 0.3 + 2e-11], &[1.0, 2.0, 3.0, 4.0]).is_ok());
        assert!(matches!(
            coefficient_of_determination(&[1.0f64, 2.0], &[3.0, 3.0]),
            Err(Error::ZeroVariance { .. })
        ));
        assert!(matches!(
            normalized_rmse(&[1.0f64], &[1.0], 0.0),
            Err(Error::InvalidInput { name: "scale", .. })
        ));
    }
}
