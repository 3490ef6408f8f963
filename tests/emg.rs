//! EMG wavelet analysis (3.2.4, Eq. 3-9, Table 3-2; von Tscharner 2000).

use approx::assert_relative_eq;
use musculotendon::emg::*;
use std::f64::consts::PI;

const FS: f64 = 2000.0;

fn sine(frequency: f64, amplitude: f64, seconds: f64) -> Vec<f64> {
    (0..(seconds * FS) as usize).map(|i| amplitude * (2.0 * PI * frequency * i as f64 / FS).sin()).collect()
}

fn middle(series: &[f64]) -> f64 {
    series[series.len() / 2]
}

#[test]
fn a_sinusoid_lands_in_the_nearest_wavelet() {
    let bank = WaveletBank::<f64>::von_tscharner();
    let mut analysis = IntensityAnalysis::von_tscharner(FS).unwrap();
    for k in 1..10 {
        for detune in [1.0, 0.97, 1.03] {
            let f = bank.centre_frequency(k) * detune;
            let intensities = analysis.analyze(&sine(f, 1.0, 1.0)).unwrap();
            let at_middle: Vec<f64> = intensities.per_wavelet.iter().map(|s| middle(s)).collect();
            let best = (0..at_middle.len()).fold(0, |b, i| if at_middle[i] > at_middle[b] { i } else { b });
            assert_eq!(best, k, "f = {f:.1} Hz: intensities {at_middle:?}");
        }
    }
}

#[test]
fn intensity_is_mean_power_and_scales_with_amplitude_squared() {
    let bank = WaveletBank::<f64>::von_tscharner();
    let mut analysis = IntensityAnalysis::von_tscharner(FS).unwrap();
    let f = bank.centre_frequency(5);
    let one = analysis.analyze(&sine(f, 1.0, 1.0)).unwrap();
    let three = analysis.analyze(&sine(f, 3.0, 1.0)).unwrap();
    // At its centre frequency ψ = 1: intensity A²/2, the sinusoid's mean power.
    assert_relative_eq!(middle(&one.per_wavelet[5]), 0.5, max_relative = 1e-3);
    // Every wavelet above the FFT's rounding floor scales by 3² = 9.
    for k in (0..11).filter(|&k| middle(&one.per_wavelet[k]) > 1e-9) {
        assert_relative_eq!(
            middle(&three.per_wavelet[k]),
            9.0 * middle(&one.per_wavelet[k]),
            max_relative = 1e-9
        );
    }
    assert!((0..11).filter(|&k| middle(&one.per_wavelet[k]) > 1e-9).count() >= 5);
    let total = three.total();
    assert!(middle(&total) >= middle(&three.per_wavelet[5]));
    assert_eq!(three.spectrum_at(1000).unwrap().len(), 11);
    assert_eq!(three.mean_spectrum(500..1500).unwrap().len(), 11);
}

#[test]
fn wavelets_peak_at_one_at_their_centre_frequency() {
    for w in WaveletBank::<f64>::von_tscharner().wavelets().into_iter().chain([
        OptimizedWavelets::<f64>::lateral_gastrocnemius().low,
        OptimizedWavelets::medial_gastrocnemius().high,
    ]) {
        let fc = w.centre_frequency();
        assert_relative_eq!(w.response(fc), 1.0, epsilon = 1e-15);
        for r in [0.5, 0.9, 0.99, 1.01, 1.1, 2.0] {
            assert!(w.response(fc * r) < 1.0);
        }
    }
}

#[test]
fn gaussian_smoothing_has_the_stated_time_resolution() {
    for resolution in [0.02, 0.05, 0.1] {
        let mut impulse = vec![0.0; 4001];
        impulse[2000] = 1.0;
        let out = gaussian_smooth(&impulse, FS, resolution).unwrap();
        let peak = out[2000];
        // Unit area (a normalised Gaussian) and a 1/e full width equal to the resolution.
        assert_relative_eq!(out.iter().sum::<f64>(), 1.0, max_relative = 1e-9);
        let above: Vec<usize> = (0..out.len()).filter(|&i| out[i] >= peak / std::f64::consts::E).collect();
        let width = (above[above.len() - 1] - above[0]) as f64 / FS;
        assert!((width - resolution).abs() <= 2.0 / FS, "width {width} vs {resolution}");
    }
}

#[test]
fn eq_3_9_fit_recovers_known_wavelets() {
    let frequencies = WaveletBank::<f64>::von_tscharner()
        .wavelets()
        .iter()
        .map(|w| w.centre_frequency())
        .collect::<Vec<_>>();
    for (fc, s, amplitude) in [(72.87, 0.085, 1.0), (146.95, 0.051, 0.4), (62.32, 0.078, 2.5)] {
        let w = Wavelet::new(fc, s).unwrap();
        let spectrum: Vec<f64> = frequencies.iter().map(|&f| amplitude * w.response(f)).collect();
        let fit = fit_wavelet(&frequencies, &spectrum).unwrap();
        assert_relative_eq!(fit.wavelet.centre_frequency(), fc, max_relative = 1e-6);
        assert_relative_eq!(fit.wavelet.scale(), s, max_relative = 1e-6);
        assert_relative_eq!(fit.amplitude, amplitude, max_relative = 1e-6);
        // With ±2 % multiplicative noise: within 3 % on f_c and 10 % on s.
        let noisy: Vec<f64> =
            spectrum.iter().enumerate().map(|(i, v)| v * (1.0 + 0.02 * ((i as f64 * 2.7).sin()))).collect();
        let fit = fit_wavelet(&frequencies, &noisy).unwrap();
        assert_relative_eq!(fit.wavelet.centre_frequency(), fc, max_relative = 0.03);
        assert_relative_eq!(fit.wavelet.scale(), s, max_relative = 0.10);
    }
}

#[test]
fn pca_of_mixtures_recovers_the_two_spectra_up_to_scale() {
    // Two non-negative spectra on 11 frequencies, each zero where the other is strong.
    let frequencies: Vec<f64> = (0..11).map(|k| 10.0 + 40.0 * k as f64).collect();
    let low = [0.2, 0.8, 1.0, 0.7, 0.4, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0];
    let high = [0.0, 0.0, 0.0, 0.0, 0.1, 0.3, 0.6, 1.0, 0.9, 0.5, 0.2];
    let spectra: Vec<Vec<f64>> = (0..40)
        .map(|i| {
            let a = 0.2 + 0.8 * ((i as f64 * 0.37).sin() * 0.5 + 0.5);
            let b = 0.2 + 0.8 * ((i as f64 * 0.73 + 1.0).cos() * 0.5 + 0.5);
            (0..11).map(|j| a * low[j] + b * high[j]).collect()
        })
        .collect();
    let pcs = principal_components(&spectra).unwrap();
    assert!(pcs.singular_values[2] < 1e-10 * pcs.singular_values[0]); // rank 2
    let (found_low, found_high) = extreme_spectra(&pcs, &frequencies).unwrap();
    for (found, truth) in [(&found_low, &low), (&found_high, &high)] {
        let scale = found.iter().sum::<f64>() / truth.iter().sum::<f64>();
        for (f, t) in found.iter().zip(truth.iter()) {
            assert!((f - scale * t).abs() < 1e-9, "{found:?} vs {truth:?}");
        }
    }
}

#[test]
fn slow_and_fast_intensities_separate_low_and_high_frequency_bursts() {
    // 1 s of synthetic EMG: a 40 Hz burst at 0.2–0.4 s and a 300 Hz burst at 0.6–0.8 s.
    let n = FS as usize;
    let signal: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            let low = if (0.2..0.4).contains(&t) { (2.0 * PI * 40.0 * t).sin() } else { 0.0 };
            let high = if (0.6..0.8).contains(&t) { (2.0 * PI * 300.0 * t).sin() } else { 0.0 };
            low + high
        })
        .collect();
    let mg = OptimizedWavelets::<f64>::medial_gastrocnemius();
    let mut analysis = IntensityAnalysis::new(vec![mg.low, mg.high], FS, THESIS_TIME_RESOLUTION).unwrap();
    let i = analysis.analyze(&signal).unwrap();
    let argmax = |s: &[f64]| (0..s.len()).fold(0, |b, k| if s[k] > s[b] { k } else { b }) as f64 / FS;
    let (slow, fast) = (&i.per_wavelet[0], &i.per_wavelet[1]);
    assert!((0.2..0.4).contains(&argmax(slow)), "slow peak at {}", argmax(slow));
    assert!((0.6..0.8).contains(&argmax(fast)), "fast peak at {}", argmax(fast));
    // Each dominates its own burst.
    assert!(slow[600] > 10.0 * fast[600] && fast[1400] > 10.0 * slow[1400]);
}

#[test]
fn excitation_from_intensity_and_f32() {
    let mut analysis = IntensityAnalysis::<f32>::von_tscharner(2000.0).unwrap();
    let signal: Vec<f32> = sine(100.0, 0.5, 0.5).into_iter().map(|v| v as f32).collect();
    let total = analysis.analyze(&signal).unwrap().total();
    let peak = reference_peak(&total).unwrap();
    let e = excitation(&total, peak).unwrap();
    assert!(e.iter().all(|&x| (0.0..=1.0).contains(&x)));
    assert_relative_eq!(e.iter().copied().fold(0.0f32, f32::max), 1.0, epsilon = 1e-6);
    let mean = trial_excitation(&normalized_intensity(&total, peak).unwrap()).unwrap();
    assert!(mean > 0.0 && mean <= 1.0);
}

#[test]
fn errors() {
    assert!(IntensityAnalysis::new(Vec::<Wavelet<f64>>::new(), FS, 0.05).is_err());
    assert!(IntensityAnalysis::new(WaveletBank::von_tscharner().wavelets(), -1.0f64, 0.05).is_err());
    assert!(IntensityAnalysis::new(WaveletBank::von_tscharner().wavelets(), FS, 0.0).is_err());
    assert!(fit_wavelet(&[10.0, 20.0], &[1.0, 2.0]).is_err());
    assert!(fit_wavelet(&[10.0, 20.0, 30.0], &[0.0, 0.0, 0.0]).is_err());
    assert!(principal_components(&[vec![1.0, 2.0]]).is_err());
    assert!(gaussian_smooth(&[1.0, f64::NAN, 2.0], FS, 0.05).is_err());
}

/// The classical route: the envelope of an amplitude-modulated carrier
/// follows the modulation (r² above 0.95 away from the ends), normalised to
/// an MVC trial's peak it stays in [0, 1], and drives activation dynamics.
#[test]
fn the_classical_envelope_follows_the_amplitude() {
    use musculotendon::activation::{ZajacActivation, activation_from_excitation};
    use musculotendon::emg::{EnvelopeSettings, emg_envelope, normalized_intensity, reference_peak};
    let fs = 2000.0;
    let n = 4000;
    let modulation: Vec<f64> =
        (0..n).map(|i| 0.5 - 0.45 * (std::f64::consts::TAU * i as f64 / fs).cos()).collect();
    // A broadband carrier: three tones in the EMG band.
    let carrier = |i: usize| {
        let t = i as f64 / fs;
        (std::f64::consts::TAU * 83.0 * t).sin()
            + (std::f64::consts::TAU * 151.0 * t).sin() * 0.7
            + (std::f64::consts::TAU * 237.0 * t).sin() * 0.5
    };
    let raw: Vec<f64> = (0..n).map(|i| modulation[i] * carrier(i)).collect();
    let envelope = emg_envelope(&raw, fs, &EnvelopeSettings::default()).unwrap();
    assert!(envelope.iter().all(|&e| e >= 0.0));
    let inner = 400..n - 400;
    let r2 = musculotendon::validation::r_squared(&envelope[inner.clone()], &modulation[inner]).unwrap();
    assert!(r2 > 0.95, "r² = {r2}");
    let mvc: Vec<f64> = (0..n).map(|i| 1.2 * carrier(i)).collect();
    let peak = reference_peak(&emg_envelope(&mvc, fs, &EnvelopeSettings::default()).unwrap()).unwrap();
    let excitation = normalized_intensity(&envelope, peak).unwrap();
    assert!(
        excitation.iter().all(|&e| (0.0..=1.0).contains(&e)),
        "{:?}",
        excitation.iter().cloned().fold(0.0, f64::max)
    );
    let activation =
        activation_from_excitation(&ZajacActivation::total(), &excitation, 1.0 / fs, 0.05).unwrap();
    assert!(activation.iter().all(|a| (0.0..=1.0).contains(a)));
    // A band edge above Nyquist is an error naming it.
    assert!(emg_envelope(&raw, 800.0, &EnvelopeSettings::default()).is_err());
}
