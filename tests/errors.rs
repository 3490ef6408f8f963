//! Every kind of bad input a user can pass returns an error naming what is wrong
//! (deliverable 6 of the foundation issue). None of these calls panics.

use musculotendon::muscle::ThesisOneElementMuscle;
use musculotendon::prelude::*;
use musculotendon::series::derivative;
use musculotendon::validation::{pearson_r, r_squared};

const N: usize = 10;

fn good() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (vec![0.05; N], vec![0.3; N], vec![0.5; N])
}

fn one() -> ThesisOneElementMuscle<f64> {
    OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap())
}

fn run_one(
    length: &[f64],
    pennation: &[f64],
    activation: &[f64],
    dt: f64,
) -> musculotendon::Result<Vec<f64>> {
    one().force_series(&OneElementTrial {
        fascicle_length: length,
        pennation,
        activation,
        sample_interval: dt,
        boundary: Boundary::Open,
    })
}

#[test]
fn non_finite_samples_are_named_by_index() {
    let (mut l, p, a) = good();
    l[7] = f64::NAN;
    // NaN != NaN, so match on the fields rather than comparing errors.
    match run_one(&l, &p, &a, 0.01) {
        Err(Error::NonFinite { series: "fascicle_length", index: 7, .. }) => {}
        other => panic!("unexpected {other:?}"),
    }
    let (l, mut p, a) = good();
    p[3] = f64::INFINITY;
    assert!(matches!(run_one(&l, &p, &a, 0.01), Err(Error::NonFinite { series: "pennation", index: 3, .. })));
    let (l, p, mut a) = good();
    a[0] = f64::NEG_INFINITY;
    assert!(matches!(
        run_one(&l, &p, &a, 0.01),
        Err(Error::NonFinite { series: "activation", index: 0, .. })
    ));
    let msg = run_one(&l, &p, &a, 0.01).unwrap_err().to_string();
    assert!(msg.contains("sample 0") && msg.contains("activation"), "{msg}");
}

#[test]
fn zero_and_negative_lengths() {
    let (mut l, p, a) = good();
    l[2] = 0.0;
    assert!(matches!(
        run_one(&l, &p, &a, 0.01),
        Err(Error::OutOfRange { series: "fascicle_length", index: 2, .. })
    ));
    l[2] = -0.01;
    assert!(matches!(
        run_one(&l, &p, &a, 0.01),
        Err(Error::OutOfRange { series: "fascicle_length", index: 2, .. })
    ));
    let state =
        OneElementState { fascicle_length: 0.0, fascicle_velocity: 0.0, pennation: 0.1, activation: 0.5 };
    assert!(matches!(one().force(&state), Err(Error::InvalidInput { name: "fascicle_length", .. })));
}

#[test]
fn pennation_outside_zero_to_half_pi() {
    for bad in [-0.01, std::f64::consts::FRAC_PI_2, 2.0] {
        let (l, mut p, a) = good();
        p[5] = bad;
        assert!(matches!(
            run_one(&l, &p, &a, 0.01),
            Err(Error::OutOfRange { series: "pennation", index: 5, .. })
        ));
        let state = OneElementState {
            fascicle_length: 0.05,
            fascicle_velocity: 0.0,
            pennation: bad,
            activation: 0.5,
        };
        assert!(matches!(one().force(&state), Err(Error::InvalidInput { name: "pennation", .. })));
    }
}

#[test]
fn activation_outside_unit_interval() {
    for bad in [-1e-9, 1.0 + 1e-9] {
        let (l, p, mut a) = good();
        a[9] = bad;
        assert!(matches!(
            run_one(&l, &p, &a, 0.01),
            Err(Error::OutOfRange { series: "activation", index: 9, .. })
        ));
        let two =
            TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap());
        let state = TwoElementState {
            fascicle_length: 0.05,
            fascicle_velocity: 0.0,
            pennation: 0.2,
            slow_activation: 0.5,
            fast_activation: bad,
        };
        assert!(matches!(two.force(&state), Err(Error::InvalidInput { name: "fast_activation", .. })));
        let (l, p, a) = good();
        let mut fast = a.clone();
        fast[4] = bad;
        let r = two.force_series(&TwoElementTrial {
            fascicle_length: &l,
            pennation: &p,
            slow_activation: &a,
            fast_activation: &fast,
            sample_interval: 0.01,
            boundary: Boundary::Periodic,
        });
        assert!(matches!(r, Err(Error::OutOfRange { series: "fast_activation", index: 4, .. })));
    }
}

#[test]
fn unequal_lengths_and_empty_series() {
    let (l, p, a) = good();
    assert!(matches!(
        run_one(&l, &p[..N - 1], &a, 0.01),
        Err(Error::LengthMismatch { series: "pennation", expected: N, found: 9, .. })
    ));
    assert!(matches!(
        run_one(&l, &p, &a[..3], 0.01),
        Err(Error::LengthMismatch { series: "activation", expected: N, found: 3, .. })
    ));
    assert!(matches!(run_one(&[], &[], &[], 0.01), Err(Error::EmptySeries { series: "fascicle_length" })));
    assert!(matches!(run_one(&l[..1], &p[..1], &a[..1], 0.01), Err(Error::SeriesTooShort { .. })));
    assert!(matches!(rmse::<f64>(&[], &[]), Err(Error::EmptySeries { .. })));
    assert!(matches!(
        activation_from_excitation::<f64, _>(&ZajacActivation::total(), &[], 0.01, 0.0),
        Err(Error::EmptySeries { .. })
    ));
    let mut out = vec![0.0; N + 1];
    let trial = OneElementTrial {
        fascicle_length: &l,
        pennation: &p,
        activation: &a,
        sample_interval: 0.01,
        boundary: Boundary::Open,
    };
    assert!(matches!(one().force_series_into(&trial, &mut out), Err(Error::BufferLength { .. })));
}

#[test]
fn non_positive_time_step() {
    let (l, p, a) = good();
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        assert!(matches!(run_one(&l, &p, &a, dt), Err(Error::InvalidTimeStep { .. })));
        assert!(matches!(derivative(&l, dt, Boundary::Open), Err(Error::InvalidTimeStep { .. })));
        assert!(matches!(
            activation_from_excitation(&ZajacActivation::total(), &a, dt, 0.0),
            Err(Error::InvalidTimeStep { .. })
        ));
    }
}

#[test]
fn zero_variance_where_r2_is_undefined() {
    assert!(matches!(
        r_squared(&[1.0, 2.0, 3.0], &[5.0; 3]),
        Err(Error::ZeroVariance { series: "reference", .. })
    ));
    assert!(matches!(
        pearson_r(&[5.0; 3], &[1.0, 2.0, 3.0]),
        Err(Error::ZeroVariance { series: "predicted", .. })
    ));
    assert!(matches!(Comparison::new(&[1.0, 2.0], &[3.0, 3.0], 1.0), Err(Error::ZeroVariance { .. })));
}

#[test]
fn invalid_parameters() {
    let bad = |r: musculotendon::Result<()>, name: &str| match r {
        Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
        other => panic!("expected invalid `{name}`, got {other:?}"),
    };
    bad(ZajacActivation::new(0.0, 0.6).map(drop), "time_constant");
    bad(ZajacActivation::new(-0.035, 0.6).map(drop), "time_constant");
    bad(ZajacActivation::new(0.035, 0.0).map(drop), "deactivation_ratio");
    bad(ZajacActivation::new(0.035, 1.5).map(drop), "deactivation_ratio");
    bad(HillForceVelocity::new(0.0, 0.2).map(drop), "max_velocity");
    bad(HillForceVelocity::new(-7.5, 0.2).map(drop), "max_velocity");
    bad(HillForceVelocity::new(7.5, 0.0).map(drop), "curvature");
    bad(HillForceVelocity::new(7.5, -0.1).map(drop), "curvature");
    bad(MuscleParameters::from_fascicle_slack_length(0.0, 0.05).map(drop), "max_isometric_force");
    bad(MuscleParameters::from_fascicle_slack_length(-1.0, 0.05).map(drop), "max_isometric_force");
    bad(MuscleParameters::from_fascicle_slack_length(1000.0, -0.05).map(drop), "fascicle_slack_length");
    bad(MuscleParameters::from_volume(0.0, 0.05).map(drop), "volume");
    bad(OttenForceLength::new(0.6, 0.0, 2.3).map(drop), "width");
    let p = MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap();
    bad(
        TwoElementMuscle::new(
            p,
            OttenForceLength::thesis(),
            QuadraticPassiveForceLength::thesis(),
            HillForceVelocity::slow(),
            HillForceVelocity::fast(),
            0.0,
        )
        .map(drop),
        "fast_scale",
    );
    bad(ConstantVolume::new(0.05, 1.2).map(drop), "shape_factor");
    bad(ConstantArea::new(-0.05).map(drop), "compliance");
    bad(PiecewiseLinearTendon::with_thesis_toe(0.2, 0.0).map(drop), "linear_stiffness");
}

/// Messages print values compactly (exponent form outside 1e-4 … 1e7) and
/// counts with the right number.
#[test]
fn messages_are_compact_and_counted() {
    use musculotendon::Error;
    let huge = Error::InvalidInput { name: "x", value: 1e300, expected: "small" }.to_string();
    assert!(huge.contains("= 1e300:"), "{huge}");
    let tiny = Error::InvalidInput { name: "x", value: 5e-324, expected: "normal" }.to_string();
    assert!(tiny.contains("= 5e-324:"), "{tiny}");
    let plain = Error::InvalidInput { name: "x", value: 0.055, expected: "m" }.to_string();
    assert!(plain.contains("= 0.055:"), "{plain}");
    let one = Error::SeriesTooShort { series: "x", needed: 2, found: 1 }.to_string();
    assert_eq!(one, "series `x` has 1 sample; at least 2 are needed");
    let needed_one = Error::SeriesTooShort { series: "x", needed: 1, found: 0 }.to_string();
    assert_eq!(needed_one, "series `x` has 0 samples; at least 1 is needed");
    let buffer = Error::BufferLength { buffer: "out", expected: 1, found: 3 }.to_string();
    assert_eq!(buffer, "output buffer `out` has 3 elements; 1 is needed");
}

/// A negative marker height is reported as the value passed (it was NaN).
#[test]
fn a_negative_marker_height_is_reported_as_passed() {
    use musculotendon::Error;
    use nalgebra::{Point3, Vector3};
    let e = musculotendon::achilles::calcaneus_insertion(
        &Point3::new(0.0f64, 0.0, 0.0),
        &Vector3::new(0.0, 0.0, 1.0),
        -0.01,
        0.005,
    )
    .unwrap_err();
    assert!(matches!(e, Error::InvalidInput { name: "marker_height", value, .. } if value == -0.01), "{e}");
}
