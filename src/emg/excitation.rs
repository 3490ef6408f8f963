//! From intensity to excitation (thesis 2.2.4, 3.2.4, 4.2.2).
//!
//! Intensity approximates the EMG's power; force follows its amplitude
//! (Milner-Brown and Stein 1975), so excitation is the square root of intensity.
//! Intensities are normalised, per muscle, by the maximum intensity of the
//! reference (maximum-effort) trials.

use crate::error::{Error, Result};
use crate::num::{lit, report};
use crate::series::{check_each, check_input, check_nonempty};
use num_traits::Float;

/// The peak of a reference (maximum-effort) trial's intensity, the normalising
/// value (or of any non-negative amplitude measure: the classical route's
/// envelope, [`emg_envelope`](super::emg_envelope)).
///
/// # Errors
/// Empty series; negative or non-finite samples (by index); a peak of zero.
pub fn reference_peak<T: Float>(reference_intensity: &[T]) -> Result<T> {
    check_nonempty("reference_intensity", reference_intensity)?;
    check_each("reference_intensity", reference_intensity, "[0, ∞)", |v| v >= T::zero())?;
    let peak = reference_intensity.iter().copied().fold(T::zero(), T::max);
    if peak <= T::zero() {
        return Err(Error::NonPositivePeak { series: "reference_intensity", value: report(peak) });
    }
    Ok(peak)
}

/// Intensity (or another amplitude measure, as an envelope) normalised by the
/// reference peak, I / I_ref,max.
///
/// # Errors
/// Empty series; negative or non-finite samples (by index); `reference_peak`
/// not finite or ≤ 0; a sample whose ratio to the reference overflows
/// ([`Error::OutOfRange`] naming it).
pub fn normalized_intensity<T: Float>(intensity: &[T], reference_peak: T) -> Result<Vec<T>> {
    check_nonempty("intensity", intensity)?;
    check_each("intensity", intensity, "[0, ∞)", |v| v >= T::zero())?;
    check_input(
        "reference_peak",
        reference_peak,
        crate::series::POSITIVE_NORMAL,
        crate::series::positive_normal,
    )?;
    let normalized: Vec<T> = intensity.iter().map(|&i| i / reference_peak).collect();
    // An intensity far above a tiny reference overflows: said, not returned as ∞.
    if let Some(i) = normalized.iter().position(|v| v.is_infinite()) {
        return Err(Error::OutOfRange {
            series: "intensity",
            index: i,
            value: report(intensity[i]),
            expected: "an intensity whose ratio to reference_peak is finite",
        });
    }
    Ok(normalized)
}

/// Excitation ê = sqrt(I / I_ref,max) per sample. Values above 1 (a trial more
/// intense than the reference) are kept, not clipped: the activation functions
/// reject them by index, so a wrong reference cannot pass silently.
///
/// # Errors
/// As [`normalized_intensity`].
///
/// # Example
/// ```
/// use musculotendon::emg::excitation;
/// let e = excitation(&[0.0, 0.25, 1.0f64], 1.0)?;
/// assert_eq!(e, vec![0.0, 0.5, 1.0]);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn excitation<T: Float>(intensity: &[T], reference_peak: T) -> Result<Vec<T>> {
    Ok(normalized_intensity(intensity, reference_peak)?.into_iter().map(T::sqrt).collect())
}

/// A trial's excitation ê = sqrt(mean normalised intensity) (2.2.4, the input of
/// the scale factor c_e, Eq. 2-2).
///
/// # Errors
/// Empty series; intensities negative or not finite (by index).
pub fn trial_excitation<T: Float>(normalized_intensity: &[T]) -> Result<T> {
    check_nonempty("normalized_intensity", normalized_intensity)?;
    check_each("normalized_intensity", normalized_intensity, "[0, ∞)", |v| v >= T::zero())?;
    let sum = normalized_intensity.iter().fold(T::zero(), |a, &b| a + b);
    Ok((sum / lit(normalized_intensity.len() as f64)).sqrt())
}

/// What in a raw EMG signal looks like a recording fault
/// ([`plausibility`](crate::plausibility)): runs of three or more samples at
/// the signal's extreme (|value| equal to the largest), where the amplifier or
/// converter saturated ([`Concern::SignalClipped`](crate::plausibility::Concern::SignalClipped):
/// the count is the samples in such runs, the first sample the start of the first run).
///
/// # Errors
/// Empty series; non-finite samples (by index).
///
/// # Example
/// ```
/// use musculotendon::emg::signal_plausibility;
/// let clipped = [0.1, 0.5, 1.0, 1.0, 1.0, -0.3, -1.0, 0.2f64];
/// let report = signal_plausibility(&clipped)?;
/// assert_eq!((report.findings[0].first, report.findings[0].count), (2, 3));
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn signal_plausibility<T: Float>(signal: &[T]) -> Result<crate::plausibility::Report> {
    check_nonempty("signal", signal)?;
    crate::series::check_finite("signal", signal)?;
    let extreme = crate::num::max_abs(signal);
    let mut report = crate::plausibility::Report::default();
    if extreme == T::zero() {
        return Ok(report);
    }
    // A sample is in a clipped run where it and its neighbours within a run of
    // three sit at the extreme.
    let at_extreme = |i: usize| signal.get(i).is_some_and(|v| v.abs() == extreme);
    let in_run = |i: usize| {
        at_extreme(i)
            && ((at_extreme(i + 1) && at_extreme(i + 2))
                || (i >= 1 && at_extreme(i - 1) && at_extreme(i + 1))
                || (i >= 2 && at_extreme(i - 1) && at_extreme(i - 2)))
    };
    report.scan(crate::plausibility::Concern::SignalClipped, "signal", signal, |_, &v| v, |i, _| in_run(i));
    Ok(report)
}

/// What in a trial's excitation (from [`excitation`]) looks like a slip in its
/// normalisation ([`plausibility`](crate::plausibility)): a peak below 0.05 of
/// the reference's (one finding at the peak's sample:
/// [`Concern::ExcitationFarBelowReference`](crate::plausibility::Concern::ExcitationFarBelowReference)),
/// and excitations above 1
/// ([`Concern::ExcitationAboveReference`](crate::plausibility::Concern::ExcitationAboveReference)).
/// (A trial of a resting muscle has a low peak too: the finding is then expected.)
///
/// # Errors
/// Empty series; negative or non-finite samples (by index).
///
/// # Example
/// ```
/// use musculotendon::emg::{excitation, excitation_plausibility};
/// use musculotendon::plausibility::Concern;
/// // The trial in V, its reference in mV: intensities 10⁻⁶ of the reference's.
/// let e = excitation(&[1e-7, 4e-7, 2e-7], 0.4)?;
/// let report = excitation_plausibility(&e)?;
/// assert_eq!(report.findings[0].concern, Concern::ExcitationFarBelowReference);
/// assert_eq!(report.findings[0].first, 1);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn excitation_plausibility<T: Float>(excitation: &[T]) -> Result<crate::plausibility::Report> {
    check_nonempty("excitation", excitation)?;
    check_each("excitation", excitation, "[0, ∞)", |v| v >= T::zero())?;
    let (peak_index, peak) = excitation
        .iter()
        .copied()
        .enumerate()
        .fold((0, T::zero()), |best, (i, v)| if v > best.1 { (i, v) } else { best });
    let mut out = crate::plausibility::Report::default();
    if peak < lit(0.05) {
        out.findings.push(crate::plausibility::Finding {
            concern: crate::plausibility::Concern::ExcitationFarBelowReference,
            series: "excitation",
            count: 1,
            first: peak_index,
            first_value: report(peak),
        });
    }
    out.scan(
        crate::plausibility::Concern::ExcitationAboveReference,
        "excitation",
        excitation,
        |_, &v| v,
        |_, v| v > T::one(),
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normalisation_and_excitation() {
        let reference = [0.1f64, 0.4, 0.2];
        let peak = reference_peak(&reference).unwrap();
        assert_eq!(peak, 0.4);
        let e = excitation(&[0.1, 0.4], peak).unwrap();
        assert_relative_eq!(e[0], 0.5, epsilon = 1e-15);
        assert_relative_eq!(e[1], 1.0, epsilon = 1e-15);
        assert!(matches!(reference_peak(&[0.0f64, 0.0]), Err(Error::NonPositivePeak { .. })));
        assert!(matches!(excitation(&[0.1f64, -0.1], 1.0), Err(Error::OutOfRange { index: 1, .. })));
        assert_relative_eq!(trial_excitation(&[0.1f64, 0.3, 0.2, 0.4]).unwrap(), 0.5, epsilon = 1e-15);
    }
}
