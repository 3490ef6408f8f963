//! Wavelet intensity analysis of EMG (von Tscharner 2000; thesis 3.2.4).
//!
//! For each wavelet, the signal's spectrum is multiplied by ψ(f) (Eq. 3-9) on
//! positive frequencies only, so the inverse FFT is the complex (analytic)
//! wavelet output: its real part is the in-phase and its imaginary part the
//! quadrature component. The intensity is half its squared magnitude, the
//! power envelope: a sinusoid of amplitude A at a wavelet's centre frequency
//! has intensity A²/2, its mean power. The intensity is then smoothed with a
//! Gaussian of a given time resolution (50 ms in the thesis for every wavelet).
//!
//! Time resolution t_r is the width of the smoothing Gaussian's impulse
//! response at 1/e of its peak (the 1/e convention von Tscharner uses for the
//! wavelets' own time resolution): σ = t_r / (2√2). (Von Tscharner's program
//! uses σ = 3/8 t_r, 6 % wider.)
//!
//! The ends are handled by mirroring the signal (and the intensity) over half a
//! second or the whole signal, whichever is shorter, before the FFTs.

use super::wavelet::{Wavelet, WaveletBank};
use crate::error::{Error, Result};
use crate::num::lit;
use crate::series::{check_finite, check_min_len, check_positive_parameter};
use num_traits::Float;
use rustfft::num_complex::Complex;
use rustfft::{FftNum, FftPlanner};

/// The thesis's smoothing time resolution: 50 ms (3.2.4), in s.
pub const THESIS_TIME_RESOLUTION: f64 = 0.05;

/// Mirror padding at each end, in s (capped at the signal length).
const PADDING_SECONDS: f64 = 0.5;

/// Intensities of one signal: one series per wavelet, sampled as the signal.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct Intensities<T> {
    /// Sampling rate, in Hz.
    pub sampling_rate: T,
    /// The wavelets, in the order of `per_wavelet`.
    pub wavelets: Vec<Wavelet<T>>,
    /// Intensity per wavelet and sample (signal units², e.g. V²).
    pub per_wavelet: Vec<Vec<T>>,
}

impl<T: Float> Intensities<T> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.per_wavelet.first().map_or(0, Vec::len)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total intensity: the sum over wavelets at each sample (with the
    /// von Tscharner bank, the intensity over the 10–450 Hz band).
    pub fn total(&self) -> Vec<T> {
        let mut total = vec![T::zero(); self.len()];
        for series in &self.per_wavelet {
            for (t, &v) in total.iter_mut().zip(series) {
                *t = *t + v;
            }
        }
        total
    }

    /// The intensity spectrum at sample `index` (one value per wavelet), if in range.
    pub fn spectrum_at(&self, index: usize) -> Option<Vec<T>> {
        // (`per_wavelet` is public: a series shorter than the first gives None.)
        if index >= self.len() {
            return None;
        }
        self.per_wavelet.iter().map(|s| s.get(index).copied()).collect()
    }

    /// The mean intensity spectrum over samples `range` (one value per wavelet).
    ///
    /// # Errors
    /// An empty or out-of-range window.
    pub fn mean_spectrum(&self, range: core::ops::Range<usize>) -> Result<Vec<T>> {
        if range.start >= range.end || range.end > self.len() {
            return Err(Error::InvalidInput {
                name: "range",
                value: range.end as f64,
                expected: "a non-empty window within the signal",
            });
        }
        let n: T = lit((range.end - range.start) as f64);
        self.per_wavelet
            .iter()
            .map(|s| {
                let window = s.get(range.clone()).ok_or(Error::InvalidInput {
                    name: "range",
                    value: range.end as f64,
                    expected: "a window within every wavelet's series (per_wavelet has one shorter than the first)",
                })?;
                Ok(window.iter().fold(T::zero(), |a, &b| a + b / n))
            })
            .collect()
    }
}

/// The intensity analysis: a set of wavelets, a sampling rate and a smoothing
/// time resolution. Plans its FFTs, and tabulates the wavelets' responses and
/// the Gaussian, once per signal length, and reuses them for further signals of
/// that length (the trials of a protocol usually share one).
pub struct IntensityAnalysis<T: FftNum> {
    wavelets: Vec<Wavelet<T>>,
    sampling_rate: T,
    time_resolution: T,
    planner: FftPlanner<T>,
    /// Per transform length: each wavelet's 2ψ(f)/len on the positive bins and the
    /// Gaussian's transfer function, so repeated trials of one length reuse them.
    tables: Option<Tables<T>>,
}

struct Tables<T> {
    len: usize,
    responses: Vec<Vec<T>>,
    gauss: Vec<T>,
}

impl<T: Float + FftNum> core::fmt::Debug for IntensityAnalysis<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("IntensityAnalysis")
            .field("wavelets", &self.wavelets)
            .field("sampling_rate", &self.sampling_rate)
            .field("time_resolution", &self.time_resolution)
            .finish()
    }
}

impl<T: Float + FftNum> IntensityAnalysis<T> {
    /// An analysis with `wavelets` (e.g. [`WaveletBank::wavelets`] or a muscle's
    /// [`OptimizedWavelets`](super::OptimizedWavelets)), at `sampling_rate` (Hz),
    /// smoothing with `time_resolution` (s).
    ///
    /// # Errors
    /// No wavelets; a sampling rate or time resolution not finite or ≤ 0; a
    /// wavelet centre frequency at or above the Nyquist frequency.
    pub fn new(wavelets: Vec<Wavelet<T>>, sampling_rate: T, time_resolution: T) -> Result<Self> {
        check_positive_parameter("sampling_rate", sampling_rate)?;
        check_positive_parameter("time_resolution", time_resolution)?;
        if wavelets.is_empty() {
            return Err(Error::InvalidParameter {
                name: "wavelets",
                value: 0.0,
                expected: "at least one wavelet",
            });
        }
        let nyquist = sampling_rate / lit(2.0);
        for w in &wavelets {
            if w.centre_frequency() >= nyquist {
                return Err(Error::InvalidParameter {
                    name: "centre_frequency",
                    value: crate::num::report(w.centre_frequency()),
                    expected: "below the Nyquist frequency (sampling_rate / 2)",
                });
            }
        }
        Ok(Self { wavelets, sampling_rate, time_resolution, planner: FftPlanner::new(), tables: None })
    }

    /// The thesis's analysis: von Tscharner's 11-wavelet bank, 50 ms time resolution.
    ///
    /// # Errors
    /// As [`new`](Self::new) (a sampling rate of 791 Hz or less puts the top wavelet above Nyquist).
    pub fn von_tscharner(sampling_rate: T) -> Result<Self> {
        Self::new(WaveletBank::von_tscharner().wavelets(), sampling_rate, lit(THESIS_TIME_RESOLUTION))
    }

    /// The wavelets.
    pub fn wavelets(&self) -> &[Wavelet<T>] {
        &self.wavelets
    }

    /// Fewest samples a signal needs: one time resolution, and at least 4.
    pub fn min_samples(&self) -> usize {
        let n = (self.time_resolution * self.sampling_rate).ceil().to_usize().unwrap_or(usize::MAX);
        n.max(4)
    }

    /// Intensities of `signal` (sampled at the analysis's rate) for every wavelet.
    ///
    /// The signal is scaled by a power of two (exact) before the transforms and
    /// the intensities unscaled after, so that signals of any magnitude give
    /// the intensities of a signal of order 1, scaled.
    ///
    /// # Errors
    /// A signal shorter than [`min_samples`](Self::min_samples); non-finite
    /// samples (by index); [`Error::NotRepresentable`]
    /// where an intensity (the signal's square) exceeds the float's range.
    pub fn analyze(&mut self, signal: &[T]) -> Result<Intensities<T>> {
        check_min_len("signal", signal, self.min_samples())?;
        check_finite("signal", signal)?;
        let scale = crate::num::power_of_two_scale(crate::num::max_abs(signal));
        let n = signal.len();
        let pad = (lit::<T>(PADDING_SECONDS) * self.sampling_rate).to_usize().unwrap_or(0).min(n - 1);
        let len = n + 2 * pad;
        let fft = self.planner.plan_fft_forward(len);
        let ifft = self.planner.plan_fft_inverse(len);
        let mut scratch = vec![
            Complex::new(T::zero(), T::zero());
            fft.get_inplace_scratch_len().max(ifft.get_inplace_scratch_len())
        ];

        let mut spectrum: Vec<Complex<T>> =
            mirrored(signal, pad).map(|x| Complex::new(x * scale, T::zero())).collect();
        fft.process_with_scratch(&mut spectrum, &mut scratch);

        let bin_width = self.sampling_rate / lit(len as f64);
        let half = len / 2;
        let inv_len = T::one() / lit(len as f64);
        if self.tables.as_ref().is_some_and(|t| t.len != len) {
            self.tables = None;
        }
        let (wavelets, time_resolution) = (&self.wavelets, self.time_resolution);
        let tables = self.tables.get_or_insert_with(|| {
            let two: T = lit(2.0);
            let responses = wavelets
                .iter()
                .map(|w| {
                    (0..=half).map(|j| two * w.response(lit::<T>(j as f64) * bin_width) * inv_len).collect()
                })
                .collect();
            Tables { len, responses, gauss: gaussian_transfer(len, bin_width, time_resolution) }
        });
        let gauss = &tables.gauss;

        let mut work = vec![Complex::new(T::zero(), T::zero()); len];
        let mut packed = vec![Complex::new(T::zero(), T::zero()); len];
        let mut per_wavelet: Vec<Vec<T>> = Vec::with_capacity(self.wavelets.len());
        let two: T = lit(2.0);
        // Wavelets in pairs: both intensities are real, so one complex FFT smooths both
        // (first in the real part, second in the imaginary part; the Gaussian is real
        // and even, so smoothing keeps each part real).
        for pair in tables.responses.chunks(2) {
            for (slot, response) in pair.iter().enumerate() {
                // Analytic wavelet output: positive frequencies × 2 ψ(f), negative ones 0.
                for (j, out) in work.iter_mut().enumerate() {
                    *out = if j >= 1 && j <= half {
                        spectrum[j] * response[j]
                    } else {
                        Complex::new(T::zero(), T::zero())
                    };
                }
                ifft.process_with_scratch(&mut work, &mut scratch);
                // Intensity = |in-phase + i quadrature|² / 2, over the padded span.
                for (p, z) in packed.iter_mut().zip(&work) {
                    let intensity = z.norm_sqr() / two;
                    if slot == 0 {
                        *p = Complex::new(intensity, T::zero());
                    } else {
                        p.im = intensity;
                    }
                }
            }
            fft.process_with_scratch(&mut packed, &mut scratch);
            for (z, &g) in packed.iter_mut().zip(gauss) {
                *z = *z * (g * inv_len);
            }
            ifft.process_with_scratch(&mut packed, &mut scratch);
            // Unscaled by two exact divisions (1/scale² may not be representable).
            let unscale = |x: T| x.max(T::zero()) / scale / scale;
            per_wavelet.push(packed[pad..pad + n].iter().map(|z| unscale(z.re)).collect());
            if pair.len() == 2 {
                per_wavelet.push(packed[pad..pad + n].iter().map(|z| unscale(z.im)).collect());
            }
        }
        for w in &per_wavelet {
            if let Some(&x) = w.iter().find(|x| !x.is_finite()) {
                crate::series::finite_result("an EMG intensity (the signal's square)", x)?;
            }
        }
        Ok(Intensities { sampling_rate: self.sampling_rate, wavelets: self.wavelets.clone(), per_wavelet })
    }
}

/// The Gaussian's transfer function exp(−2π² σ² f²), σ = t_r / (2√2), per FFT bin
/// of a transform of length `len` with bins `bin_width` Hz apart.
fn gaussian_transfer<T: Float>(len: usize, bin_width: T, time_resolution: T) -> Vec<T> {
    let half = len / 2;
    let sigma = time_resolution / lit(2.0 * core::f64::consts::SQRT_2);
    let two_pi_sq_sigma_sq = lit::<T>(2.0 * core::f64::consts::PI * core::f64::consts::PI) * sigma * sigma;
    (0..len)
        .map(|j| {
            let f =
                if j <= half { lit::<T>(j as f64) } else { lit::<T>(j as f64) - lit(len as f64) } * bin_width;
            (-two_pi_sq_sigma_sq * f * f).exp()
        })
        .collect()
}

/// Smooths `series` (sampled at `sampling_rate` Hz) with the analysis's Gaussian
/// of time resolution `time_resolution` (s): the 1/e width of its impulse
/// response. Ends are mirrored, as in [`IntensityAnalysis::analyze`].
///
/// # Errors
/// Fewer than 2 samples; non-finite samples; a rate or resolution not finite
/// or ≤ 0; a smoothed value beyond the float's range (samples within a few
/// ulps of its largest, [`Error::NotRepresentable`]).
///
/// # Example
/// ```
/// use musculotendon::emg::gaussian_smooth;
/// let mut impulse = vec![0.0f64; 2001];
/// impulse[1000] = 1.0;
/// let smooth = gaussian_smooth(&impulse, 2000.0, 0.05)?;
/// // Half the 50 ms 1/e width each side: 25 ms = 50 samples from the peak.
/// assert!((smooth[1050] / smooth[1000] - (-1.0f64).exp()).abs() < 1e-3);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn gaussian_smooth<T: Float + FftNum>(
    series: &[T],
    sampling_rate: T,
    time_resolution: T,
) -> Result<Vec<T>> {
    check_positive_parameter("sampling_rate", sampling_rate)?;
    check_positive_parameter("time_resolution", time_resolution)?;
    check_min_len("series", series, 2)?;
    check_finite("series", series)?;
    let n = series.len();
    let pad = (lit::<T>(PADDING_SECONDS) * sampling_rate).to_usize().unwrap_or(0).min(n - 1);
    let len = n + 2 * pad;
    // The filter is linear: run it on the series over its largest magnitude (so the
    // transform's sums cannot overflow, nor subnormals lose their digits) and scale back.
    let magnitude = series.iter().fold(T::zero(), |m, x| m.max(x.abs()));
    if magnitude == T::zero() {
        return Ok(vec![T::zero(); n]);
    }
    let mut planner = FftPlanner::new();
    let (fft, ifft) = (planner.plan_fft_forward(len), planner.plan_fft_inverse(len));
    let mut work: Vec<Complex<T>> =
        mirrored(series, pad).map(|x| Complex::new(x / magnitude, T::zero())).collect();
    fft.process(&mut work);
    let inv_len = T::one() / lit(len as f64);
    for (z, g) in work.iter_mut().zip(gaussian_transfer(len, sampling_rate * inv_len, time_resolution)) {
        *z = *z * (g * inv_len);
    }
    ifft.process(&mut work);
    let smooth: Vec<T> = work[pad..pad + n].iter().map(|z| z.re * magnitude).collect();
    if smooth.iter().any(|v| !v.is_finite()) {
        return Err(Error::NotRepresentable { quantity: "the smoothed series", value: f64::INFINITY });
    }
    Ok(smooth)
}

/// The signal with `pad` samples mirrored (without repeating the end sample) at each end.
fn mirrored<T: Copy>(signal: &[T], pad: usize) -> impl Iterator<Item = T> + '_ {
    let n = signal.len();
    (0..pad)
        .map(move |i| signal[pad - i])
        .chain(signal.iter().copied())
        .chain((0..pad).map(move |i| signal[n - 2 - i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_padding() {
        let s = [1, 2, 3, 4];
        assert_eq!(mirrored(&s, 2).collect::<Vec<_>>(), vec![3, 2, 1, 2, 3, 4, 3, 2]);
    }

    #[test]
    fn rejects_bad_configuration_and_signals() {
        assert!(IntensityAnalysis::<f64>::von_tscharner(0.0).is_err());
        assert!(IntensityAnalysis::<f64>::von_tscharner(700.0).is_err());
        let mut a = IntensityAnalysis::<f64>::von_tscharner(2000.0).unwrap();
        assert!(matches!(a.analyze(&[0.0; 50]), Err(Error::SeriesTooShort { needed: 100, .. })));
        let mut s = vec![0.0; 500];
        s[7] = f64::NAN;
        assert!(matches!(a.analyze(&s), Err(Error::NonFinite { index: 7, .. })));
    }
}
