//! Signal conditioning against scipy.signal (`tests/data/signal_*.csv`,
//! written by `tests/data/generate_signal_references.py`): Butterworth
//! designs of orders 2 to 5, low-, high-, band-pass and band-stop, run
//! forward (`sosfilt`) and forward-backward (`sosfiltfilt`), and the notch.
//! The designs are the same algorithm; the sections may pair poles and zeros
//! differently, which changes the rounding only: 10⁻¹⁰ relative to the
//! signal's scale.

use musculotendon::Error;
use musculotendon::signal::{Band, Sos, linear_envelope, rectify};

fn rows(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with(|c: char| c.is_alphabetic()))
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

/// The filters of the reference file, in its order.
fn filters() -> Vec<(usize, Band<f64>, f64)> {
    vec![
        (2, Band::LowPass(6.0), 100.0),
        (4, Band::LowPass(6.0), 100.0),
        (3, Band::LowPass(10.0), 1000.0),
        (4, Band::HighPass(20.0), 2000.0),
        (5, Band::HighPass(30.0), 2000.0),
        (2, Band::BandPass(20.0, 450.0), 2000.0),
        (4, Band::BandPass(10.0, 500.0), 2000.0),
        (2, Band::BandStop(45.0, 55.0), 1000.0),
    ]
}

#[test]
fn butterworth_filters_match_scipy() {
    let data = rows("signal_butterworth.csv");
    for (index, (order, band, fs)) in filters().into_iter().enumerate() {
        let mine: Vec<&Vec<f64>> = data.iter().filter(|r| r[0] as usize == index).collect();
        let input: Vec<f64> = mine.iter().map(|r| r[2]).collect();
        let sos = Sos::butterworth(order, band, fs).unwrap();
        let forward = sos.filter(&input).unwrap();
        let both = sos.filtfilt(&input).unwrap();
        let scale = input.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (mut worst_f, mut worst_b) = (0.0f64, 0.0f64);
        for (i, r) in mine.iter().enumerate() {
            worst_f = worst_f.max((forward[i] - r[3]).abs() / scale);
            worst_b = worst_b.max((both[i] - r[4]).abs() / scale);
        }
        println!("{band:?} order {order}: sosfilt {worst_f:.1e}, sosfiltfilt {worst_b:.1e}");
        assert!(worst_f < 1e-10 && worst_b < 1e-10, "{band:?} order {order}: {worst_f:e}, {worst_b:e}");
    }
}

#[test]
fn the_notch_matches_scipy() {
    let data = rows("signal_notch.csv");
    let input: Vec<f64> = data.iter().map(|r| r[1]).collect();
    let out = Sos::notch(50.0, 30.0, 1000.0).unwrap().filtfilt(&input).unwrap();
    let scale = input.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, r) in data.iter().enumerate() {
        assert!((out[i] - r[2]).abs() <= 1e-10 * scale, "sample {i}: {} vs {}", out[i], r[2]);
    }
}

/// A 4th-order low-pass passes DC with gain 1 and kills the Nyquist tone;
/// zero lag: filtfilt of a symmetric pulse stays symmetric; f32 tracks f64.
#[test]
fn filters_keep_their_documented_properties() {
    let sos = Sos::butterworth(4, Band::LowPass(5.0), 100.0).unwrap();
    let constant = vec![2.5; 200];
    for v in sos.filtfilt(&constant).unwrap() {
        approx::assert_relative_eq!(v, 2.5, max_relative = 1e-12);
    }
    // (The ends' transients decay with the poles, radius about 0.9 here.)
    let alternating: Vec<f64> = (0..1000).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
    let out = sos.filtfilt(&alternating).unwrap();
    assert!(out[400..600].iter().all(|v| v.abs() < 1e-10), "{:?}", &out[400..410]);
    // (Away from the ends, whose padding transients differ between the passes.)
    let pulse: Vec<f64> = (0..801).map(|i| (-((i as f64 - 400.0) / 8.0).powi(2)).exp()).collect();
    let out = sos.filtfilt(&pulse).unwrap();
    for i in 0..100 {
        approx::assert_relative_eq!(out[400 - i], out[400 + i], epsilon = 1e-12);
    }
    let sos32 = Sos::<f32>::butterworth(4, Band::LowPass(5.0), 100.0).unwrap();
    let pulse32: Vec<f32> = pulse.iter().map(|&v| v as f32).collect();
    for (a, b) in sos32.filtfilt(&pulse32).unwrap().iter().zip(&out) {
        assert!((f64::from(*a) - b).abs() < 1e-5, "{a} vs {b}");
    }
    // The linear envelope of a rectified burst rises and falls with it.
    let emg: Vec<f64> =
        (0..2000).map(|i| if (500..1500).contains(&i) { (i as f64 * 1.7).sin() } else { 0.0 }).collect();
    let envelope = linear_envelope(&emg, 2000.0, 6.0, 4).unwrap();
    assert!(envelope[1000] > 0.5 && envelope[100].abs() < 0.05 && envelope[1900].abs() < 0.05);
    assert_eq!(rectify(&[-1.0, 2.0, -0.5]).unwrap(), vec![1.0, 2.0, 0.5]);
}

#[test]
fn bad_designs_and_signals_are_errors() {
    assert!(matches!(
        Sos::butterworth(4, Band::LowPass(60.0), 100.0),
        Err(Error::InvalidParameter { name: "cutoff", .. })
    ));
    assert!(matches!(
        Sos::butterworth(0, Band::LowPass(6.0), 100.0),
        Err(Error::InvalidParameter { name: "order", .. })
    ));
    assert!(Sos::butterworth(200, Band::LowPass(6.0), 100.0).is_err());
    assert!(matches!(
        Sos::butterworth(2, Band::BandPass(450.0, 20.0), 2000.0),
        Err(Error::InvalidParameter { name: "high_cutoff", .. })
    ));
    assert!(Sos::butterworth(2, Band::LowPass(6.0), f64::NAN).is_err());
    let sos = Sos::butterworth(4, Band::LowPass(6.0), 100.0).unwrap();
    // Two sections: 3 × 5 samples of padding at each end.
    assert!(matches!(sos.filtfilt(&[1.0; 15]), Err(Error::SeriesTooShort { needed: 16, .. })));
    assert!(sos.filtfilt(&[1.0; 16]).is_ok());
    assert!(matches!(sos.filter(&[1.0, f64::NAN]), Err(Error::NonFinite { index: 1, .. })));
    assert!(Sos::notch(600.0, 30.0, 1000.0).is_err());
}

/// Savitzky–Golay smoothing and derivatives against scipy's `savgol_filter`
/// (mode "interp"): windows 5 to 51, orders 2 to 5, derivatives 0 to 2.
#[test]
fn savitzky_golay_matches_scipy() {
    use musculotendon::signal::SavitzkyGolay;
    let data = rows("signal_savgol.csv");
    let settings = [(5, 2, 0, 1.0), (11, 3, 0, 1.0), (21, 4, 1, 0.01), (9, 2, 2, 0.005), (51, 5, 1, 0.001)];
    for (k, &(w, p, d, delta)) in settings.iter().enumerate() {
        let mine: Vec<&Vec<f64>> = data.iter().filter(|r| r[0] as usize == k).collect();
        let input: Vec<f64> = mine.iter().map(|r| r[2]).collect();
        let out = SavitzkyGolay::new(w, p, d, delta).unwrap().apply(&input).unwrap();
        let scale = mine.iter().fold(0.0f64, |m, r| m.max(r[3].abs()));
        let worst = mine.iter().enumerate().fold(0.0f64, |m, (i, r)| m.max((out[i] - r[3]).abs() / scale));
        let interior = mine
            .iter()
            .enumerate()
            .skip(w / 2)
            .take(input.len() - w + 1)
            .fold(0.0f64, |m, (i, r)| m.max((out[i] - r[3]).abs() / scale));
        println!("window {w}, order {p}, derivative {d}: {worst:.1e} (interior {interior:.1e})");
        assert!(worst < 1e-10, "window {w}, order {p}, derivative {d}: {worst:e}");
    }
    assert!(SavitzkyGolay::<f64>::new(6, 2, 0, 1.0).is_err());
    assert!(SavitzkyGolay::<f64>::new(5, 2, 3, 1.0).is_err());
    assert!(SavitzkyGolay::new(5, 2, 0, 1.0).unwrap().apply(&[1.0, 2.0, 3.0]).is_err());
}

/// Deterministic white noise of standard deviation `sd` (SplitMix64, the sum
/// of four uniforms).
fn noise(n: usize, sd: f64, seed: u64) -> Vec<f64> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    // The sum of four U(0, 1) has variance 4/12.
    (0..n).map(|_| (next() + next() + next() + next() - 2.0) * sd / (1.0f64 / 3.0).sqrt()).collect()
}

/// Winter's residual analysis on a 3 Hz movement sampled at 200 Hz with white
/// noise of RMS 0.02: the line's intercept recovers the noise's RMS (within
/// 15 %), the chosen cut-off lies above the movement and well below the
/// noise; the filtered derivative beats differences of the raw signal.
#[test]
fn residual_analysis_finds_the_noise_and_a_cutoff() {
    use musculotendon::signal::{filtered_derivative, residual_analysis};
    let (n, fs, sd) = (2000, 200.0, 0.02);
    let tau = std::f64::consts::TAU;
    let clean: Vec<f64> = (0..n).map(|i| (tau * 3.0 * i as f64 / fs).sin()).collect();
    let e = noise(n, sd, 7);
    let noisy: Vec<f64> = clean.iter().zip(&e).map(|(a, b)| a + b).collect();
    let actual_rms = (e.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
    let analysis = residual_analysis(&noisy, fs, 80, 40.0).unwrap();
    println!("noise {:.4} (actual {actual_rms:.4}), cut-off {:.2} Hz", analysis.noise_rms, analysis.cutoff);
    assert!((analysis.noise_rms / actual_rms - 1.0).abs() < 0.15, "{}", analysis.noise_rms);
    assert!(analysis.cutoff > 3.0 && analysis.cutoff < 20.0, "{}", analysis.cutoff);
    // The residual falls as the cut-off rises.
    assert!(analysis.residuals.windows(2).filter(|w| w[1] > w[0]).count() < 3);
    let velocity: Vec<f64> = (0..n).map(|i| tau * 3.0 * (tau * 3.0 * i as f64 / fs).cos()).collect();
    let filtered = filtered_derivative(&noisy, fs, analysis.cutoff, 4).unwrap();
    let raw =
        musculotendon::series::derivative(&noisy, 1.0 / fs, musculotendon::series::Boundary::Open).unwrap();
    let rms = |x: &[f64]| {
        (x[100..n - 100].iter().zip(&velocity[100..n - 100]).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
            / (n - 200) as f64)
            .sqrt()
    };
    assert!(rms(&filtered) * 5.0 < rms(&raw), "filtered {} vs raw {}", rms(&filtered), rms(&raw));
    assert!(residual_analysis(&noisy, fs, 80, 90.0).is_err());
    assert!(residual_analysis(&noisy, fs, 4, 40.0).is_err());
}

/// Several channels at once are each channel's `filtfilt`, bit for bit
/// (four of one length side by side, the rest alone); a bad channel is named.
#[test]
fn channels_at_once_are_each_channel_alone() {
    let sos = Sos::butterworth(4, Band::BandPass(20.0, 450.0), 2000.0).unwrap();
    let channels: Vec<Vec<f64>> = (0..6)
        .map(|c| {
            (0..(if c == 5 { 300 } else { 500 }))
                .map(|i| ((i * (c + 3)) as f64 * 0.07).sin() * (c + 1) as f64)
                .collect()
        })
        .collect();
    let refs: Vec<&[f64]> = channels.iter().map(|c| c.as_slice()).collect();
    let together = sos.filtfilt_channels(&refs).unwrap();
    for (c, channel) in channels.iter().enumerate() {
        assert_eq!(together[c], sos.filtfilt(channel).unwrap(), "channel {c}");
    }
    let mut bad = channels.clone();
    bad[2][10] = f64::NAN;
    let refs: Vec<&[f64]> = bad.iter().map(|c| c.as_slice()).collect();
    assert!(
        matches!(sos.filtfilt_channels(&refs), Err(Error::InvalidInput { name: "channels", value, .. }) if value == 2.0)
    );
}
