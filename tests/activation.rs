//! Activation dynamics (Eq. 3-10 / 4-1, Table 3-3): invariants and an RK4 reference.

use approx::assert_relative_eq;
use musculotendon::activation::{
    ActivationDynamics, ZajacActivation, activation_from_excitation, periodic_activation,
    summed_activation_scale,
};
use musculotendon::{Activation, Excitation};
use proptest::prelude::*;

/// Classic RK4 on da/dt = derivative(a, e) with e held, `substeps` steps over `dt`.
fn rk4<A: ActivationDynamics<f64>>(dynamics: &A, a0: f64, e: f64, dt: f64, substeps: usize) -> f64 {
    let h = dt / substeps as f64;
    let mut a = a0;
    for _ in 0..substeps {
        let k1 = dynamics.derivative(Activation(a), Excitation(e));
        let k2 = dynamics.derivative(Activation(a + 0.5 * h * k1), Excitation(e));
        let k3 = dynamics.derivative(Activation(a + 0.5 * h * k2), Excitation(e));
        let k4 = dynamics.derivative(Activation(a + h * k3), Excitation(e));
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    a
}

fn dynamics(tau: f64, beta: f64) -> ZajacActivation<f64> {
    ZajacActivation::new(tau, beta).unwrap()
}

proptest! {
    // The exact step stays in [0, 1] for any Δt > 0, however large.
    #[test]
    fn step_stays_in_unit_interval(tau in 0.005f64..0.2, beta in 0.01f64..=1.0, a in 0.0f64..=1.0, e in 0.0f64..=1.0, dt in 1e-6f64..100.0) {
        let z = dynamics(tau, beta);
        let next = z.step(Activation(a), Excitation(e), dt).0;
        prop_assert!((0.0..=1.0).contains(&next), "a = {next}");
        let z32 = ZajacActivation::<f32>::new(tau as f32, beta as f32).unwrap();
        let next32 = z32.step(Activation(a as f32), Excitation(e as f32), dt as f32).0;
        prop_assert!((0.0..=1.0).contains(&next32), "a = {next32}");
    }

    // Held excitation converges to e / (β + (1 − β) e).
    #[test]
    fn converges_to_steady_state(tau in 0.005f64..0.2, beta in 0.01f64..=1.0, a in 0.0f64..=1.0, e in 0.0f64..=1.0) {
        let z = dynamics(tau, beta);
        let expected = e / (beta + (1.0 - beta) * e);
        // 60 deactivation time constants: exp(−60) is far below f64 resolution of a.
        let long = 60.0 * tau / beta;
        assert_relative_eq!(z.step(Activation(a), Excitation(e), long).0, expected, epsilon = 1e-12);
        // Many small steps land on the same value (the step composes exactly).
        let mut x = a;
        for _ in 0..600 { x = z.step(Activation(x), Excitation(e), long / 600.0).0; }
        assert_relative_eq!(x, expected, epsilon = 1e-12);
        prop_assert!((z.steady_state(e) - expected).abs() < 1e-15);
        // At the steady state the derivative vanishes.
        prop_assert!(z.derivative(Activation(expected), Excitation(e)).abs() < 1e-9);
    }

    // The exact step matches a fine RK4 integration of the ODE.
    #[test]
    fn matches_rk4_reference(tau in 0.01f64..0.1, beta in 0.1f64..=1.0, a in 0.0f64..=1.0, e in 0.0f64..=1.0, dt in 1e-4f64..0.05) {
        let z = dynamics(tau, beta);
        let exact = z.step(Activation(a), Excitation(e), dt).0;
        let reference = rk4(&z, a, e, dt, 1000);
        prop_assert!((exact - reference).abs() < 1e-11, "exact {exact}, RK4 {reference}");
    }

    // f32 follows f64 closely.
    #[test]
    fn f32_tracks_f64(a in 0.0f64..=1.0, e in 0.0f64..=1.0, dt in 1e-4f64..0.05) {
        let z64 = ZajacActivation::<f64>::slow();
        let z32 = ZajacActivation::<f32>::slow();
        prop_assert!((z32.step(Activation(a as f32), Excitation(e as f32), dt as f32).0 as f64 - z64.step(Activation(a), Excitation(e), dt).0).abs() < 1e-6);
    }
}

#[test]
fn table_3_3_step_responses() {
    // Rise to 1 − 1/e of full activation after one τ: 25 ms fast, 45 ms slow, 35 ms total.
    let dt: f64 = 0.0005;
    let e = vec![1.0; 400];
    for (z, tau) in [
        (ZajacActivation::fast(), 0.025),
        (ZajacActivation::slow(), 0.045),
        (ZajacActivation::total(), 0.035f64),
    ] {
        let a = activation_from_excitation(&z, &e, dt, 0.0).unwrap();
        let i = (tau / dt).round() as usize;
        assert_relative_eq!(a[i], 1.0 - (-1.0f64).exp(), epsilon = 1e-9);
    }
    // Relaxation from 1 with e = 0 decays with τ/β: after τ/β, a = 1/e.
    let off = vec![0.0; 400];
    let z = ZajacActivation::fast();
    let a = activation_from_excitation(&z, &off, dt, 1.0).unwrap();
    let i = (0.025 / 0.6 / dt).round() as usize;
    let t = i as f64 * dt;
    assert_relative_eq!(a[i], (-0.6 * t / 0.025f64).exp(), epsilon = 1e-12);
    // Fast elements respond faster than slow ones to the same step.
    let fast = activation_from_excitation(&ZajacActivation::fast(), &e, dt, 0.0).unwrap();
    let slow = activation_from_excitation(&ZajacActivation::slow(), &e, dt, 0.0).unwrap();
    assert!(fast.iter().zip(&slow).skip(1).all(|(f, s)| f > s));
}

#[test]
fn series_is_the_repeated_step() {
    let z = ZajacActivation::<f32>::total();
    let e: Vec<f32> = (0..50).map(|i| ((i as f32) * 0.3).sin().abs()).collect();
    let a = activation_from_excitation(&z, &e, 0.002, 0.1).unwrap();
    assert_eq!(a[0], 0.1);
    for i in 1..e.len() {
        assert_eq!(a[i], z.step(Activation(a[i - 1]), Excitation(e[i - 1]), 0.002).0);
    }
}

#[test]
fn periodic_activation_is_periodic_and_matches_long_run() {
    let n = 300;
    let dt = 0.6 / n as f64; // 100 r.p.m.
    let e: Vec<f64> = (0..n)
        .map(|i| (0.5 + 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).sin()).powi(3))
        .collect();
    let z = ZajacActivation::slow();
    let a = periodic_activation(&z, &e, dt, 1e-13, 200).unwrap();
    assert_relative_eq!(z.step(Activation(a[n - 1]), Excitation(e[n - 1]), dt).0, a[0], epsilon = 1e-12);
    // Ten cycles from rest end on the same cycle.
    let ten: Vec<f64> = e.iter().cycle().take(10 * n).copied().collect();
    let long = activation_from_excitation(&z, &ten, dt, 0.0).unwrap();
    for i in 0..n {
        assert_relative_eq!(long[9 * n + i], a[i], epsilon = 1e-10);
    }
}

#[test]
fn summed_scale_makes_peaks_match() {
    // Reference trial: total peaks at 0.8, slow + fast at 0.5 → k = 1.6.
    let slow = [0.1, 0.25, 0.2, 0.05];
    let fast = [0.05, 0.25, 0.1, 0.0];
    let total = [0.2, 0.8, 0.5, 0.1];
    let k = summed_activation_scale(&slow, &fast, &total).unwrap();
    assert_relative_eq!(k, 1.6, epsilon = 1e-12);
    let scaled_peak = slow.iter().zip(&fast).map(|(s, f)| k * (s + f)).fold(0.0, f64::max);
    assert_relative_eq!(scaled_peak, 0.8, epsilon = 1e-12);
}
