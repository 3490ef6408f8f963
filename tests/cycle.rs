//! Crank-cycle tools (3.2.3, 4.2.2, 2.2.4): Fourier fits, resampling, averaging, shifts.

use approx::assert_relative_eq;
use musculotendon::Error;
use musculotendon::cycle::*;
use std::f64::consts::{PI, TAU};

/// A trigonometric polynomial of degree 2: a fascicle length over crank angle (m).
fn length(theta: f64) -> f64 {
    0.055 + 0.004 * theta.cos() - 0.002 * theta.sin()
        + 0.001 * (2.0 * theta).cos()
        + 0.0005 * (2.0 * theta).sin()
}

fn length_derivative(theta: f64) -> f64 {
    -0.004 * theta.sin() - 0.002 * theta.cos() - 0.002 * (2.0 * theta).sin() + 0.001 * (2.0 * theta).cos()
}

#[test]
fn fourier_fit_is_exact_for_trigonometric_polynomials() {
    // Ten irregularly sampled cycles, as digitised ultrasound frames are.
    let angle: Vec<f64> = (0..400).map(|i| i as f64 * 0.157 + 0.05 * (i as f64).sin()).collect();
    let values: Vec<f64> = angle.iter().map(|&a| length(a)).collect();
    for h in [THESIS_HARMONICS, 3, 5] {
        let fit = FourierSeries::fit(&angle, &values, h).unwrap();
        assert_eq!(fit.harmonics(), h);
        for k in 0..50 {
            let theta = k as f64 * 0.13;
            assert_relative_eq!(fit.evaluate(theta), length(theta), epsilon = 1e-12);
            assert_relative_eq!(fit.derivative(theta), length_derivative(theta), epsilon = 1e-12);
        }
    }
    let fit = FourierSeries::fit(&angle, &values, 2).unwrap();
    assert_relative_eq!(fit.mean(), 0.055, epsilon = 1e-14);
    assert_relative_eq!(fit.cosine()[1], 0.001, epsilon = 1e-14);
    assert_relative_eq!(fit.sine()[0], -0.002, epsilon = 1e-14);
    // Velocity at 80 r.p.m.: dl/dt = dl/dθ · ω.
    let omega = angular_velocity_from_cadence(80.0).unwrap();
    assert_relative_eq!(fit.time_derivative(1.0, omega), length_derivative(1.0) * omega, epsilon = 1e-12);
    // A degree-1 fit of the same data is the least-squares projection: it keeps the first harmonic.
    let first = FourierSeries::fit(&angle, &values, 1).unwrap();
    assert_relative_eq!(first.cosine()[0], 0.004, epsilon = 2e-5);
}

#[test]
fn fourier_fit_rejects_what_the_data_cannot_determine() {
    let angle = [0.0, 1.0, 2.0, 3.0];
    let values = [1.0, 2.0, 3.0, 4.0];
    assert!(matches!(
        FourierSeries::fit(&angle, &values, 2),
        Err(Error::TooFewPoints { needed: 5, found: 4, .. })
    ));
    // Enough samples, but all at two angles: rank deficient.
    let angle = [0.0, PI, 0.0, PI, 0.0, PI, 0.0];
    let values = [1.0; 7];
    assert!(matches!(
        FourierSeries::fit(&angle, &values, 2),
        Err(Error::InvalidParameter { name: "harmonics", .. })
    ));
}

#[test]
fn resampling_and_averaging_a_periodic_signal_return_it() {
    // 80 r.p.m. for 10.4 cycles at 100 Hz, starting mid-cycle.
    let omega = angular_velocity_from_cadence(80.0).unwrap();
    let angle = crank_angle_from_cadence(780, 0.01, omega, 1.3).unwrap();
    let values: Vec<f64> = angle.iter().map(|&a| length(a)).collect();
    let cycles = resample_cycles(&angle, &values, 360).unwrap();
    assert_eq!(cycles.len(), 9); // complete cycles only
    let stats = cycle_statistics(&cycles).unwrap();
    for j in 0..360 {
        let theta = TAU * j as f64 / 360.0;
        // Linear interpolation at 100 Hz (0.084 rad steps) errs by < 1e-5 m on this curve.
        assert_relative_eq!(stats.mean[j], length(theta), epsilon = 1e-5);
        assert!(stats.standard_error.as_ref().unwrap()[j] < 1e-5);
    }
    assert_eq!(stats.cycles, 9);
    // A single cycle has no standard error.
    assert!(cycle_statistics(&cycles[..1]).unwrap().standard_error.is_none());
}

#[test]
fn cycles_from_tdc_events() {
    // TDC every 0.75 s with a slower cycle in the middle; samples at 200 Hz.
    let events = [0.1, 0.85, 1.65, 2.4, 3.15];
    let times: Vec<f64> = (0..640).map(|i| i as f64 / 200.0).collect();
    let angle = crank_angle_from_events(&times, &events).unwrap();
    // At each event the angle is a whole number of turns.
    for (k, &t) in events.iter().enumerate() {
        let i = (t * 200.0_f64).round() as usize;
        assert_relative_eq!(angle[i], TAU * k as f64, epsilon = 1e-9);
    }
    let spans = split_cycles(&angle).unwrap();
    assert_eq!(spans.iter().map(|s| s.cycle).collect::<Vec<_>>(), vec![0, 1, 2, 3]);
    assert!(matches!(
        crank_angle_from_events(&times, &[0.1, 0.85, 0.85, 2.4]),
        Err(Error::NotIncreasing { series: "tdc_times", index: 2, .. })
    ));
    assert!(matches!(
        crank_angle_from_events(&[0.0, f64::NAN], &events),
        Err(Error::NonFinite { index: 1, .. })
    ));
}

#[test]
fn contralateral_shift_and_periodic_interpolation() {
    let grid: Vec<f64> = (0..360).map(|j| length(TAU * j as f64 / 360.0)).collect();
    let shifted = contralateral_shift(&grid).unwrap();
    for (j, v) in shifted.iter().enumerate() {
        assert_relative_eq!(*v, length(TAU * j as f64 / 360.0 + PI), epsilon = 1e-15);
    }
    // Shifting twice by 180° is the identity.
    assert_eq!(contralateral_shift(&shifted).unwrap(), grid);
    assert_relative_eq!(periodic_interpolate(&grid, 4.0 * PI + 0.5).unwrap(), length(0.5), epsilon = 2e-6);
    // Fourier sampling on the same grid reproduces it.
    let fit =
        FourierSeries::fit(&(0..360).map(|j| TAU * j as f64 / 360.0).collect::<Vec<_>>(), &grid, 2).unwrap();
    for (a, b) in fit.sample(360).unwrap().iter().zip(&grid) {
        assert_relative_eq!(a, b, epsilon = 1e-13);
    }
}

#[test]
fn empty_and_short_inputs_are_errors() {
    assert!(matches!(split_cycles(&[0.0, 1.0, 2.0]), Err(Error::EmptySeries { series: "complete cycles" })));
    assert!(matches!(cycle_statistics::<f64>(&[]), Err(Error::EmptySeries { .. })));
    assert!(matches!(resample_cycles(&[0.0, 7.0], &[1.0, 2.0], 1), Err(Error::InvalidInput { .. })));
    assert!(matches!(split_cycles(&[0.0, 3.0, 2.0, 9.0]), Err(Error::NotIncreasing { index: 2, .. })));
    assert!(crank_angle_from_cadence::<f64>(10, 0.0, 1.0, 0.0).is_err());
    assert!(angular_velocity_from_cadence(0.0f64).is_err());
    // Derivatives of sampled series are re-exported here with their periodic option.
    let v = derivative(&[0.0, 1.0, 0.0, -1.0], 0.25, Boundary::Periodic).unwrap();
    assert_relative_eq!(v[0], 4.0, epsilon = 1e-12);
}
