//! Proptests with hostile strategies (NaN, ±∞, ±0, subnormals, ±MAX, π/2 ± 1
//! ulp, 1e±150, huge counts, mixed with plausible values): beyond "no panic"
//! (the harness in `tests/harness/mod.rs` checks that over millions of inputs,
//! `tests/hostile.rs`), the properties a user relies on at the edges, with
//! proptest's shrinking to the smallest failing case:
//! - constructors that accept a parameter keep the curve's documented values;
//! - an `Ok` is finite, and the states outside a domain are the errors;
//! - a trial with one bad sample names that sample, whatever the others hold;
//! - the metrics are exact under scaling by powers of two and keep their
//!   value at 1e±150;
//! - counts beyond the documented limit are errors, not allocations.

#[path = "harness/mod.rs"]
mod harness;

use musculotendon::Error;
use musculotendon::activation::{ZajacActivation, activation_from_excitation};
use musculotendon::cycle::{FourierSeries, crank_angle_from_cadence};
use musculotendon::force_length::{ForceLength, OttenForceLength};
use musculotendon::force_velocity::{ForceVelocity, HillForceVelocity};
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementState, OneElementTrial};
use musculotendon::musculotendon::{
    DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
};
use musculotendon::series::{Boundary, MAX_SAMPLES};
use musculotendon::validation::{pearson_r, r_squared, rmse};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

/// π/2 − 1 ulp and π/2 + 1 ulp.
fn around_right_angle() -> [f64; 2] {
    [f64::from_bits(FRAC_PI_2.to_bits() - 1), f64::from_bits(FRAC_PI_2.to_bits() + 1)]
}

/// A hostile float: one of the harness's specials (`tests/harness/mod.rs`), any
/// bit pattern, a plausible value, or a power of ten across the whole range.
fn hostile() -> impl Strategy<Value = f64> {
    let specials = harness::specials();
    prop_oneof![
        3 => prop::sample::select(specials),
        2 => any::<f64>(),
        3 => -1e3f64..1e3,
        1 => (-320i32..308).prop_map(|e| 10f64.powi(e)),
    ]
}

/// A value that a series' check must reject: not finite.
fn not_finite() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY])
}

/// A count: small, or far beyond any limit.
fn count() -> impl Strategy<Value = usize> {
    prop_oneof![0usize..64, Just(MAX_SAMPLES + 1), Just(1usize << 40), Just(usize::MAX), any::<usize>()]
}

fn thesis_muscle() -> OneElementMuscle<
    f64,
    musculotendon::force_length::OttenForceLength<f64>,
    musculotendon::force_length::QuadraticPassiveForceLength<f64>,
    HillForceVelocity<f64>,
> {
    OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Eq. 3-5 and 3-8: a curve that constructs keeps F̂_a(1) = 1 and
    /// F̂_v(0) = 1, and is finite and ≥ 0 on its domain (lengths in [0, 10],
    /// any finite velocity).
    #[test]
    fn accepted_curves_keep_their_documented_values(
        a in hostile(), b in hostile(), c in hostile(), x in hostile(),
    ) {
        if let Ok(curve) = OttenForceLength::new(a, b, c) {
            prop_assert!((curve.force(1.0) - 1.0).abs() < 1e-12);
            if (0.0..=10.0).contains(&x) {
                let f = curve.force(x);
                prop_assert!(f.is_finite() && f >= 0.0, "F̂_a({x:e}) = {f}");
            }
        }
        if let Ok(curve) = HillForceVelocity::new(a, b) {
            prop_assert!((curve.force(0.0) - 1.0).abs() < 1e-12);
            if x.is_finite() {
                let f = curve.force(x);
                prop_assert!(f.is_finite() && f >= 0.0, "F̂_v({x:e}) = {f}");
            }
        }
    }

    /// A single state: `Ok` is finite, and each state outside its domain
    /// (fascicle length beyond (0, 5 l_0], pennation beyond [0, π/2),
    /// activation beyond [0, 1], a non-finite velocity) is an error.
    #[test]
    fn a_state_outside_its_domain_is_an_error(
        length in hostile(), velocity in hostile(), pennation in hostile(), activation in hostile(),
    ) {
        let muscle = thesis_muscle();
        let state = OneElementState { fascicle_length: length, fascicle_velocity: velocity, pennation, activation };
        let inside = length > 0.0
            && length <= 5.0 * 0.05
            && velocity.is_finite()
            && (0.0..FRAC_PI_2).contains(&pennation)
            && (0.0..=1.0).contains(&activation);
        match muscle.force(&state) {
            Ok(force) => {
                prop_assert!(inside, "{state:?} accepted");
                prop_assert!(force.along_tendon.is_finite() && force.along_tendon >= 0.0, "{force:?}");
            }
            Err(_) => prop_assert!(!inside, "{state:?} rejected"),
        }
    }

    /// A one-element trial with one non-finite sample in any of its series
    /// names that series and that sample.
    #[test]
    fn a_trial_names_its_one_bad_sample(
        n in 3usize..40, at in any::<prop::sample::Index>(), series in 0usize..3, bad in not_finite(),
    ) {
        let at = at.index(n);
        let mut length: Vec<f64> = (0..n).map(|i| 0.05 + 0.002 * (i as f64).sin()).collect();
        let mut pennation = vec![0.3; n];
        let mut activation = vec![0.5; n];
        let (name, target) = match series {
            0 => ("fascicle_length", &mut length),
            1 => ("pennation", &mut pennation),
            _ => ("activation", &mut activation),
        };
        target[at] = bad;
        let trial = OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: 0.01,
            boundary: Boundary::Open,
        };
        match thesis_muscle().force_series(&trial) {
            Err(Error::NonFinite { series, index, .. }) | Err(Error::OutOfRange { series, index, .. }) => {
                prop_assert_eq!(series, name);
                prop_assert_eq!(index, at);
            }
            other => prop_assert!(false, "expected sample {at} of {name} named, got {other:?}"),
        }
    }

    /// A unit's trial with one hostile MTU length is rejected naming that
    /// sample, or (a finite, positive length the balance can carry) gives
    /// finite outputs.
    #[test]
    fn a_unit_trial_names_its_bad_sample_or_is_finite(
        n in 2usize..12, at in any::<prop::sample::Index>(), bad in hostile(),
    ) {
        let at = at.index(n);
        let unit = MusculotendonUnit::de_groote(&DeGrooteParameters::new(1000.0, 0.1, 0.2)).unwrap();
        let mut mtu: Vec<f64> = (0..n).map(|i| 0.3 + 0.001 * i as f64).collect();
        mtu[at] = bad;
        let excitation = vec![0.5; n];
        let trial = MusculotendonTrial {
            mtu_length: &mtu,
            excitation: &excitation,
            sample_interval: 1e-3,
            start: Start::Equilibrium { activation: 0.5 },
        };
        match unit.simulate(&trial, &FixedStep::default()) {
            Ok(out) => {
                prop_assert!(bad > 0.0 && bad <= 10.0, "MTU length {bad:e} accepted");
                prop_assert!(out.tendon_force.iter().chain(&out.fiber_length).all(|v| v.is_finite()));
            }
            Err(Error::NonFinite { index, .. }) | Err(Error::OutOfRange { index, .. }) => {
                prop_assert_eq!(index, at);
            }
            Err(Error::InfeasibleMusculotendon { sample, .. }) | Err(Error::MusculotendonNoConvergence { sample, .. }) => {
                // A state the unit cannot reach: at the bad sample or after it
                // (its history), or the equilibrium start, whose MTU velocity
                // is the one-sided difference of samples 0 to 2.
                prop_assert!(sample >= at || (sample == 0 && at <= 2), "sample {sample} named for a bad sample {at}");
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    /// Pearson's r, r² and RMSE in scaled series (3.2.6): scaling both series
    /// by a power of two leaves r and r² exactly as they were and scales the
    /// RMSE exactly; scaled to 1e±150 they keep their value to 1e-12.
    #[test]
    fn metrics_are_exact_under_scaling(
        pairs in prop::collection::vec((-100.0f64..100.0, -100.0f64..100.0), 3..50),
        exponent in -1000i32..1000,
        magnitude in prop::sample::select(vec![1e-150, 1e150]),
    ) {
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let (Ok(r), Ok(r2), Ok(e)) = (pearson_r(&x, &y), r_squared(&x, &y), rmse(&x, &y)) else {
            return Ok(());
        };
        let scale = 2f64.powi(exponent);
        let scaled = |v: &[f64], s: f64| v.iter().map(|a| a * s).collect::<Vec<f64>>();
        let (xs, ys) = (scaled(&x, scale), scaled(&y, scale));
        // (Exact only where no scaled value is subnormal.)
        if xs.iter().chain(&ys).all(|v| *v == 0.0 || v.abs() >= f64::MIN_POSITIVE) {
            prop_assert_eq!(pearson_r(&xs, &ys).unwrap(), r);
            prop_assert_eq!(r_squared(&xs, &ys).unwrap(), r2);
            prop_assert_eq!(rmse(&xs, &ys).unwrap(), e * scale);
        }
        let (xm, ym) = (scaled(&x, magnitude), scaled(&y, magnitude));
        prop_assert!((pearson_r(&xm, &ym).unwrap() - r).abs() <= 1e-12);
        prop_assert!((r_squared(&xm, &ym).unwrap() - r2).abs() <= 1e-12);
        prop_assert!((rmse(&xm, &ym).unwrap() / (e * magnitude) - 1.0).abs() <= 1e-12);
    }

    /// Counts the crate would allocate from: beyond `MAX_SAMPLES` an error.
    #[test]
    fn counts_beyond_the_limit_are_errors(n in count()) {
        let angle: Vec<f64> = (0..16).map(|i| i as f64 * 0.4).collect();
        let values: Vec<f64> = angle.iter().map(|a| a.sin()).collect();
        let fit = FourierSeries::fit(&angle, &values, 2).unwrap();
        let sampled = fit.sample(n);
        let crank = crank_angle_from_cadence(n, 1e-3, 10.0, 0.0);
        if n > MAX_SAMPLES {
            prop_assert!(sampled.is_err() && crank.is_err());
        } else if n < 1000 {
            prop_assert_eq!(sampled.unwrap().len(), n);
        }
    }

    /// Zajac's activation over a trial (Eq. 3-1) with hostile settings: `Ok`
    /// stays in [0, 1].
    #[test]
    fn activation_stays_in_the_unit_interval(
        tau in hostile(), beta in hostile(), dt in hostile(), a0 in hostile(),
        excitation in prop::collection::vec(hostile(), 0..20),
    ) {
        if let Ok(dynamics) = ZajacActivation::new(tau, beta)
            && let Ok(a) = activation_from_excitation(&dynamics, &excitation, dt, a0)
        {
            prop_assert!(a.iter().all(|v| (0.0..=1.0).contains(v)), "{a:?}");
        }
    }
}

/// The pennation domain's edge: π/2 − 1 ulp is a state (the force along the
/// tendon vanishes: cos β ≈ 6e-17), π/2 and π/2 + 1 ulp are not.
#[test]
fn pennation_one_ulp_below_a_right_angle_is_a_state() {
    let [below, above] = around_right_angle();
    let muscle = thesis_muscle();
    let state = |pennation| OneElementState {
        fascicle_length: 0.05,
        fascicle_velocity: 0.0,
        pennation,
        activation: 1.0,
    };
    let force = muscle.force(&state(below)).unwrap();
    assert!(force.along_tendon >= 0.0 && force.along_tendon < 1e-12 * 1000.0, "{force:?}");
    for beta in [FRAC_PI_2, above] {
        assert!(matches!(muscle.force(&state(beta)), Err(Error::InvalidInput { name: "pennation", .. })));
    }
}
