//! The labelled lab trial: a uniform time base from a time column (a dropped
//! frame named), named channels (errors naming the channel), trimming,
//! resampling (linear exact on lines, cubic to O(Δt⁴)), crank cycles.

use musculotendon::lab::{Interpolation, LabTrial};
use musculotendon::{ChannelFault, Error};

#[test]
fn a_time_column_is_checked_uniform() {
    // 100 Hz with jitter of 10⁻⁷ s: within a tolerance of 10⁻⁴ Δt.
    let time: Vec<f64> =
        (0..200).map(|i| 1.5 + i as f64 * 0.01 + 1e-7 * ((i * 37 % 11) as f64 / 10.0 - 0.5)).collect();
    let trial = LabTrial::from_time(&time, 1e-3).unwrap();
    approx::assert_relative_eq!(trial.sampling_rate(), 100.0, max_relative = 1e-6);
    approx::assert_relative_eq!(trial.time_at(0), 1.5, epsilon = 1e-6); // (the first time, jitter and all)
    // A dropped frame (sample 120 missing) is named.
    let dropped: Vec<f64> = (0..200).filter(|&i| i != 120).map(|i| i as f64 * 0.01).collect();
    assert!(matches!(LabTrial::from_time(&dropped, 0.1), Err(Error::OutOfRange { series: "time", .. })));
    let repeated = [0.0, 0.01, 0.01, 0.03];
    assert!(LabTrial::from_time(&repeated, 0.1).is_err());
    assert!(LabTrial::from_time(&[0.0, f64::NAN], 0.1).is_err());
}

#[test]
fn channels_are_named_in_their_errors() {
    let mut trial = LabTrial::new(0.0, 1000.0, 5).unwrap();
    trial.add_channel("emg_mg", "V", vec![0.0, 1e-4, -2e-4, 1e-4, 0.0]).unwrap();
    let message = |e: Error| e.to_string();
    // Each cause is a variant a caller can match, and the message names the channel.
    let duplicate = trial.add_channel("emg_mg", "V", vec![0.0; 5]).unwrap_err();
    assert!(matches!(&duplicate, Error::Channel { fault: ChannelFault::Duplicate, .. }), "{duplicate}");
    assert!(message(duplicate).contains("emg_mg"));
    let short = trial.add_channel("emg_lg", "V", vec![0.0; 1]).unwrap_err();
    assert!(matches!(short, Error::Channel { fault: ChannelFault::Length { found: 1, expected: 5 }, .. }));
    assert!(message(short).contains("1 sample, where 5 are needed"));
    let bad = trial.add_channel("emg_sol", "V", vec![0.0, 0.0, f64::INFINITY, 0.0, 0.0]).unwrap_err();
    assert!(matches!(bad, Error::Channel { fault: ChannelFault::NonFinite { sample: 2 }, .. }));
    assert!(message(bad).contains("sample 2"));
    let missing = trial.channel("emg_ta").unwrap_err();
    assert!(
        matches!(&missing, Error::Channel { channel, fault: ChannelFault::Missing { kind: "channel", .. } } if channel == "emg_ta")
    );
    assert!(message(missing).contains("emg_mg"), "lists the channels there are");
    assert_eq!(trial.unit("emg_mg").unwrap(), "V");
}

#[test]
fn trimming_and_resampling_keep_the_time_base() {
    let n = 101;
    let mut trial = LabTrial::new(0.0, 100.0, n).unwrap();
    let line: Vec<f64> = (0..n).map(|i| 0.3 + 0.002 * i as f64).collect();
    let sine: Vec<f64> = (0..n).map(|i| (std::f64::consts::TAU * i as f64 / 100.0).sin()).collect();
    trial.add_channel("mtu_length", "m", line.clone()).unwrap();
    trial.add_channel("angle", "rad", sine).unwrap();
    // Trim: the samples at or after 0.25 s up to 0.5 s, both ends kept.
    let part = trial.trim(0.25, 0.5).unwrap();
    assert_eq!(part.len(), 26);
    approx::assert_relative_eq!(part.time_at(0), 0.25, epsilon = 1e-12);
    assert_eq!(part.channel("mtu_length").unwrap(), &line[25..=50]);
    assert!(trial.trim(2.0, 3.0).is_err());
    // Linear resampling of a line is exact; the cubic spline of a sine is O(Δt⁴).
    let fine = trial.resample(1000.0, Interpolation::Linear).unwrap();
    assert_eq!(fine.len(), 1001);
    for (k, v) in fine.channel("mtu_length").unwrap().iter().enumerate() {
        approx::assert_relative_eq!(*v, 0.3 + 0.0002 * k as f64, epsilon = 1e-12);
    }
    let cubic = trial.resample(1000.0, Interpolation::Cubic).unwrap();
    for (k, v) in cubic.channel("angle").unwrap().iter().enumerate() {
        let exact = (std::f64::consts::TAU * k as f64 / 1000.0).sin();
        assert!((v - exact).abs() < 1e-5, "{k}: {v} vs {exact}");
    }
    let coarse = trial.resample(30.0, Interpolation::Linear).unwrap();
    assert_eq!(coarse.len(), 31);
    assert!(trial.resample(f64::NAN, Interpolation::Linear).is_err());
}

#[test]
fn cycles_of_an_angle_channel() {
    // Three revolutions at 1 Hz, 100 Hz.
    let n = 301;
    let mut trial = LabTrial::new(0.0, 100.0, n).unwrap();
    trial
        .add_channel("crank", "rad", (0..n).map(|i| 0.1 + std::f64::consts::TAU * i as f64 / 100.0).collect())
        .unwrap();
    let cycles = trial.cycles("crank").unwrap();
    assert!(cycles.len() >= 2 && cycles.len() <= 3, "{}", cycles.len());
    assert!(trial.cycles("pedal").is_err());
}
