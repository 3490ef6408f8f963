//! AT slack length from cycling data (2.2.3, 2.2.4, 3.2.5): the mean tendon
//! length at 310° of the crank cycle over all cycles.

use crate::error::{Error, Result};
use crate::num::{lit, report, wrap_signed};
use crate::series::{check_min_len, check_same_len};
use num_traits::{Float, FloatConst};

/// The crank angle at which the thesis reads slack length: 310° (Gregor et al.
/// 1987: tendon force starts to rise near 310°), in rad.
pub const THESIS_SLACK_CRANK_ANGLE: f64 = 310.0 * core::f64::consts::PI / 180.0;

/// Tendon length each time the crank passes `crank_angle` (rad), linearly
/// interpolated between the two samples that bracket it; one value per pass, in
/// time order. Crank angles may be given in [0, 2π) (wrapping at top dead
/// centre) or unwrapped; they must increase (forward pedalling) by less than π
/// per sample.
///
/// # Errors
/// Fewer than 2 samples; mismatched series; angles (and `target`) beyond
/// [`MAX_CRANK_ANGLE`](crate::cycle::MAX_CRANK_ANGLE) or not finite, lengths
/// outside (0, 10] m (by index); no pass through `target`.
pub fn tendon_length_at_crank_angle<T: Float + FloatConst>(
    crank_angle: &[T],
    tendon_length: &[T],
    target: T,
) -> Result<Vec<T>> {
    check_min_len("crank_angle", crank_angle, 2)?;
    check_same_len("tendon_length", tendon_length, "crank_angle", crank_angle)?;
    crate::cycle::check_angles("crank_angle", crank_angle)?;
    crate::series::check_body_lengths("tendon_length", tendon_length)?;
    crate::cycle::check_angle("target", target)?;
    let mut passes = Vec::new();
    for i in 0..crank_angle.len() - 1 {
        let before = wrap_signed(crank_angle[i] - target);
        let after = before + wrap_signed(crank_angle[i + 1] - crank_angle[i]);
        // A forward pass: from behind the target (or on it) to past it.
        if before <= T::zero() && after > T::zero() {
            let fraction = -before / (after - before);
            passes.push(tendon_length[i] + fraction * (tendon_length[i + 1] - tendon_length[i]));
        }
    }
    // The last sample sitting exactly on the target is a pass too.
    let last = crank_angle.len() - 1;
    if wrap_signed(crank_angle[last] - target) == T::zero() {
        passes.push(tendon_length[last]);
    }
    if passes.is_empty() {
        return Err(Error::InvalidInput {
            name: "target",
            value: report(target),
            expected: "a crank angle (rad) that the trial passes at least once",
        });
    }
    Ok(passes)
}

/// AT slack length l_0,AT as the thesis estimates it: the mean, over every pass
/// of the crank through `crank_angle` ([`THESIS_SLACK_CRANK_ANGLE`] = 310° by
/// default), of the interpolated tendon length, in m. Correct across the
/// 360° → 0° wrap.
///
/// # Errors
/// As [`tendon_length_at_crank_angle`].
///
/// # Example
/// ```
/// use musculotendon::achilles::{slack_length_from_cycling, THESIS_SLACK_CRANK_ANGLE};
/// // Two cycles sampled every 20°, tendon length 0.2 m + 1 mm × (angle in rad).
/// let angle: Vec<f64> = (0..36).map(|i| (i as f64 * 20.0).to_radians() % std::f64::consts::TAU).collect();
/// let length: Vec<f64> = angle.iter().map(|a| 0.2 + 0.001 * a).collect();
/// let slack = slack_length_from_cycling(&angle, &length, THESIS_SLACK_CRANK_ANGLE)?;
/// assert!((slack - (0.2 + 0.001 * THESIS_SLACK_CRANK_ANGLE)).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn slack_length_from_cycling<T: Float + FloatConst>(
    crank_angle: &[T],
    tendon_length: &[T],
    target: T,
) -> Result<T> {
    let passes = tendon_length_at_crank_angle(crank_angle, tendon_length, target)?;
    let n: T = lit(passes.len() as f64);
    Ok(passes.iter().fold(T::zero(), |a, &b| a + b) / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::TAU;

    #[test]
    fn interpolates_across_the_wrap() {
        // Samples at 350°, 10° (wrapped): 0° lies halfway.
        let angle = [350f64.to_radians(), 10f64.to_radians()];
        let length = [0.20, 0.22];
        let l = tendon_length_at_crank_angle(&angle, &length, 0.0).unwrap();
        assert_eq!(l.len(), 1);
        assert_relative_eq!(l[0], 0.21, epsilon = 1e-12);
        // The same target written as 360°.
        let l = tendon_length_at_crank_angle(&angle, &length, TAU).unwrap();
        assert_relative_eq!(l[0], 0.21, epsilon = 1e-12);
    }

    #[test]
    fn ignores_the_antipodal_jump_and_counts_every_cycle() {
        // Three cycles at 7° steps, unwrapped angles; tendon length differs per cycle.
        let angle: Vec<f64> = (0..(3 * 360 / 7)).map(|i| (i as f64 * 7.0).to_radians()).collect();
        let length: Vec<f64> = angle.iter().map(|a| 0.2 + 0.001 * (a / TAU).floor()).collect();
        let passes = tendon_length_at_crank_angle(&angle, &length, 310f64.to_radians()).unwrap();
        assert_eq!(passes.len(), 3);
        assert_relative_eq!(passes[2], 0.202, epsilon = 1e-12);
        let slack = slack_length_from_cycling(&angle, &length, 310f64.to_radians()).unwrap();
        assert_relative_eq!(slack, 0.201, epsilon = 1e-12);
    }

    #[test]
    fn errors() {
        assert!(matches!(
            slack_length_from_cycling(&[0.1f64, f64::NAN], &[0.2, 0.2], 0.0),
            Err(Error::NonFinite { series: "crank_angle", index: 1, .. })
        ));
        assert!(matches!(
            slack_length_from_cycling(&[0.1f64, 0.2], &[0.2], 0.0),
            Err(Error::LengthMismatch { .. })
        ));
        // Never reaches 310°.
        assert!(matches!(
            slack_length_from_cycling(&[0.1f64, 0.2, 0.3], &[0.2; 3], THESIS_SLACK_CRANK_ANGLE),
            Err(Error::InvalidInput { name: "target", .. })
        ));
    }
}
