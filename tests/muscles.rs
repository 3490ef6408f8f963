//! One- and two-element Hill muscles (Eq. 3-1, 3-2, 3-3): hand values, the
//! reduction of the two-element model to the one-element model, and whole trials.

use approx::assert_relative_eq;
use musculotendon::prelude::*;
use musculotendon::series::derivative;
use proptest::prelude::*;

const F_MAX: f64 = 1179.0; // Table 3-1, subject 1, MG
const L0: f64 = 0.055;

fn params() -> MuscleParameters<f64> {
    MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap()
}

#[test]
fn eq_3_1_isometric_at_l0_is_f_max_cos_beta() {
    let mg = OneElementMuscle::thesis(params());
    for beta in [0.0, 0.2, 0.4, 1.0] {
        let f = mg
            .force(&OneElementState {
                fascicle_length: L0,
                fascicle_velocity: 0.0,
                pennation: beta,
                activation: 1.0,
            })
            .unwrap();
        assert_relative_eq!(f.along_tendon, F_MAX * f64::cos(beta), epsilon = 1e-9);
        assert_relative_eq!(f.active, F_MAX, epsilon = 1e-9);
        assert_eq!(f.passive, 0.0);
    }
}

#[test]
fn eq_3_1_by_hand_at_a_stretched_shortening_state() {
    // l = 1.2 l0, v = −0.5 l0/s, β = 0.3, a = 0.6, thesis one-element curves.
    let mg = OneElementMuscle::thesis(params());
    let f = mg
        .force(&OneElementState {
            fascicle_length: 1.2 * L0,
            fascicle_velocity: -0.5 * L0,
            pennation: 0.3,
            activation: 0.6,
        })
        .unwrap();
    let fa = (-((1.2f64.powf(0.6) - 1.0) / 0.3).abs().powf(2.3)).exp(); // Eq. 3-4
    let fp = 2.64 * 1.44 - 5.30 * 1.2 + 2.66; // Eq. 3-5
    let r = 0.5 / 7.5;
    let fv = (1.0 - r) / (1.0 + r / 0.235); // Eq. 3-7 with v0 used as −v0
    assert_relative_eq!(f.active, F_MAX * 0.6 * fa * fv, epsilon = 1e-9);
    assert_relative_eq!(f.passive, F_MAX * fp, epsilon = 1e-9);
    assert_relative_eq!(f.along_tendon, F_MAX * (0.6 * fa * fv + fp) * 0.3f64.cos(), epsilon = 1e-9);
    assert_relative_eq!(f.fascicle(), f.active + f.passive);
}

#[test]
fn eq_3_2_by_hand() {
    // l = 0.9 l0, v = +0.3 l0/s (lengthening), β = 0.25, â_slow = 0.3, â_fast = 0.2, c1 = 2.
    let mg = TwoElementMuscle::thesis(params());
    let f = mg
        .force(&TwoElementState {
            fascicle_length: 0.9 * L0,
            fascicle_velocity: 0.3 * L0,
            pennation: 0.25,
            slow_activation: 0.3,
            fast_activation: 0.2,
        })
        .unwrap();
    let fa = (-((0.9f64.powf(0.6) - 1.0) / 0.3).abs().powf(2.3)).exp();
    let ecc = |v0: f64, alpha: f64| {
        let r = -0.3 / v0;
        1.5 - 0.5 * (1.0 - r) / (1.0 - 7.56 * r / alpha)
    }; // Eq. 3-8
    let slow = 0.3 * fa * ecc(5.0, 0.18);
    let fast = 2.0 * 0.2 * fa * ecc(10.0, 0.29);
    assert_relative_eq!(f.slow_active, F_MAX * slow, epsilon = 1e-9);
    assert_relative_eq!(f.fast_active, F_MAX * fast, epsilon = 1e-9);
    assert_eq!(f.passive, 0.0);
    assert_relative_eq!(f.along_tendon, F_MAX * (slow + fast) * 0.25f64.cos(), epsilon = 1e-9);
    assert_relative_eq!(f.active(), f.slow_active + f.fast_active);
}

macro_rules! reduction {
    ($name:ident, $t:ty, $tol:expr) => {
        proptest! {
            // With both elements on the same curve and c1 â_fast + â_slow = â the
            // two-element model equals the one-element model (Eq. 3-2 → Eq. 3-1).
            #[test]
            fn $name(
                l in 0.6f64..1.5, v in -8.0f64..8.0, beta in 0.0f64..1.4,
                a in 0.0f64..=1.0, share in 0.0f64..=1.0, c1 in 0.5f64..4.0,
            ) {
                type F = $t;
                let p = MuscleParameters::<F>::from_fascicle_slack_length(F_MAX as F, L0 as F).unwrap();
                let fv = HillForceVelocity::<F>::one_element();
                let one = OneElementMuscle::new(p, OttenForceLength::thesis(), QuadraticPassiveForceLength::thesis(), fv);
                let two = TwoElementMuscle::new(
                    p, OttenForceLength::thesis(), QuadraticPassiveForceLength::thesis(), fv, fv, c1 as F,
                ).unwrap();
                // Split a between the elements so that c1 a_fast + a_slow = a, each in [0, 1].
                let a_fast = (share * a / c1).min(1.0);
                let a_slow = a - c1 * a_fast;
                prop_assume!((0.0..=1.0).contains(&a_slow));
                let (fl, fvel, pen) = ((l * L0) as F, (v * L0) as F, beta as F);
                let f1 = one.force(&OneElementState {
                    fascicle_length: fl, fascicle_velocity: fvel, pennation: pen, activation: a as F,
                }).unwrap();
                let f2 = two.force(&TwoElementState {
                    fascicle_length: fl, fascicle_velocity: fvel, pennation: pen,
                    slow_activation: a_slow as F, fast_activation: a_fast as F,
                }).unwrap();
                let scale = F_MAX as F;
                prop_assert!(((f1.along_tendon - f2.along_tendon) / scale).abs() <= $tol, "{f1:?} vs {f2:?}");
                prop_assert!(((f1.active - f2.active()) / scale).abs() <= $tol);
            }
        }
    };
}

reduction!(two_element_reduces_to_one_element_f64, f64, 1e-12);
reduction!(two_element_reduces_to_one_element_f32, f32, 1e-5);

/// A synthetic crank cycle of `n` samples.
struct Cycle {
    length: Vec<f64>,
    pennation: Vec<f64>,
    total: Vec<f64>,
    slow: Vec<f64>,
    fast: Vec<f64>,
}

fn cycle(n: usize) -> Cycle {
    let ph = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / n as f64;
    Cycle {
        length: (0..n).map(|i| L0 * (1.05 + 0.12 * ph(i).sin())).collect(),
        pennation: (0..n).map(|i| 0.35 - 0.05 * ph(i).sin()).collect(),
        total: (0..n).map(|i| 0.5 * (1.0 + ph(i).cos()) * 0.7).collect(),
        slow: (0..n).map(|i| 0.25 * (1.0 + ph(i).cos())).collect(),
        fast: (0..n).map(|i| 0.1 * (1.0 + (ph(i) - 0.3).cos())).collect(),
    }
}

#[test]
fn one_element_trial_equals_state_by_state_evaluation() {
    let n = 360;
    let dt = 0.75 / n as f64;
    let Cycle { length, pennation, total: activation, .. } = cycle(n);
    let mg = OneElementMuscle::thesis(params());
    for boundary in [Boundary::Open, Boundary::Periodic] {
        let trial = OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary,
        };
        let series = mg.force_series(&trial).unwrap();
        let mut buffer = vec![0.0; n];
        mg.force_series_into(&trial, &mut buffer).unwrap();
        assert_eq!(series, buffer);
        let velocity = derivative(&length, dt, boundary).unwrap();
        for i in 0..n {
            let f = mg
                .force(&OneElementState {
                    fascicle_length: length[i],
                    fascicle_velocity: velocity[i],
                    pennation: pennation[i],
                    activation: activation[i],
                })
                .unwrap();
            assert_relative_eq!(series[i], f.along_tendon, max_relative = 1e-12, epsilon = 1e-9);
        }
    }
}

#[test]
fn two_element_trial_equals_state_by_state_evaluation() {
    let n = 200;
    let dt = 0.5 / n as f64;
    let Cycle { length, pennation, slow, fast, .. } = cycle(n);
    let mg = TwoElementMuscle::thesis(params());
    let trial = TwoElementTrial {
        fascicle_length: &length,
        pennation: &pennation,
        slow_activation: &slow,
        fast_activation: &fast,
        sample_interval: dt,
        boundary: Boundary::Periodic,
    };
    let series = mg.force_series(&trial).unwrap();
    let velocity = derivative(&length, dt, Boundary::Periodic).unwrap();
    for i in 0..n {
        let f = mg
            .force(&TwoElementState {
                fascicle_length: length[i],
                fascicle_velocity: velocity[i],
                pennation: pennation[i],
                slow_activation: slow[i],
                fast_activation: fast[i],
            })
            .unwrap();
        assert_relative_eq!(series[i], f.along_tendon, max_relative = 1e-12, epsilon = 1e-9);
    }
}

#[test]
fn periodic_and_open_differ_only_at_the_ends() {
    let n = 100;
    let dt = 0.01;
    let Cycle { length, pennation, total: activation, .. } = cycle(n);
    let mg = OneElementMuscle::thesis(params());
    let run = |boundary| {
        mg.force_series(&OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary,
        })
        .unwrap()
    };
    let (open, periodic) = (run(Boundary::Open), run(Boundary::Periodic));
    for i in 1..n - 1 {
        assert_eq!(open[i], periodic[i]);
    }
}

#[test]
fn components_can_be_chosen_at_run_time() {
    let fl: Box<dyn ForceLength<f64>> = Box::new(GaussianForceLength::thelen2003());
    let fp: Box<dyn ForceLength<f64>> = Box::new(QuadraticPassiveForceLength::thesis());
    let fv: Box<dyn ForceVelocity<f64>> = Box::new(HillForceVelocity::one_element());
    let muscle = OneElementMuscle::new(params(), fl, fp, fv);
    let f = muscle
        .force(&OneElementState {
            fascicle_length: L0,
            fascicle_velocity: 0.0,
            pennation: 0.0,
            activation: 0.5,
        })
        .unwrap();
    assert_relative_eq!(f.along_tendon, 0.5 * F_MAX, epsilon = 1e-9);
}

#[test]
fn f32_trial_tracks_f64() {
    let n = 120;
    let dt = 0.5 / n as f64;
    let Cycle { length, pennation, total: activation, .. } = cycle(n);
    let to32 = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
    let (l32, p32, a32) = (to32(&length), to32(&pennation), to32(&activation));
    let m64 = OneElementMuscle::thesis(params());
    let m32 = OneElementMuscle::thesis(
        MuscleParameters::<f32>::from_fascicle_slack_length(F_MAX as f32, L0 as f32).unwrap(),
    );
    let f64s = m64
        .force_series(&OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Periodic,
        })
        .unwrap();
    let f32s = m32
        .force_series(&OneElementTrial {
            fascicle_length: &l32,
            pennation: &p32,
            activation: &a32,
            sample_interval: dt as f32,
            boundary: Boundary::Periodic,
        })
        .unwrap();
    for (a, b) in f64s.iter().zip(&f32s) {
        // Velocity from f32 length differences carries ~1e-7 · l / Δt of error: a few N at most.
        assert!((a - *b as f64).abs() < 1e-3 * F_MAX, "{a} vs {b}");
    }
}

/// `muscle::force_series` runs any fascicle force model over a trial: for a
/// `OneElementMuscle` it is the muscle's own `force_series`, bit for bit; an
/// undamped `MillardFiber` at activations above a_min is the one-element
/// muscle of its curves; a `ThelenFiber`'s force is its normalised force at
/// the trial's velocity.
#[test]
fn any_fascicle_force_model_runs_over_a_trial() {
    use musculotendon::muscle::{FascicleForce, force_series};
    use musculotendon::opensim::{MillardFiber, ThelenFiber};
    let n = 50;
    let length: Vec<f64> = (0..n).map(|i| 0.1 * (1.0 + 0.2 * (i as f64 * 0.2).sin())).collect();
    let pennation = vec![0.2; n];
    let activation: Vec<f64> = (0..n).map(|i| 0.3 + 0.5 * (i as f64 * 0.1).cos().abs()).collect();
    let trial = OneElementTrial {
        fascicle_length: &length,
        pennation: &pennation,
        activation: &activation,
        sample_interval: 0.01,
        boundary: Boundary::Open,
    };
    let parameters = MuscleParameters::from_fascicle_slack_length(1000.0, 0.1).unwrap();
    let thesis = OneElementMuscle::thesis(parameters);
    assert_eq!(force_series(&thesis, &trial).unwrap(), thesis.force_series(&trial).unwrap());
    let millard = MillardFiber::opensim(parameters, 0.0).unwrap();
    let as_one_element = OneElementMuscle::new(
        parameters,
        *millard.active_force_length(),
        *millard.passive_force_length(),
        *millard.force_velocity(),
    );
    assert_eq!(force_series(&millard, &trial).unwrap(), as_one_element.force_series(&trial).unwrap());
    let thelen = ThelenFiber::opensim(parameters);
    let forces = force_series(&thelen, &trial).unwrap();
    let velocity = musculotendon::series::derivative(&length, 0.01, Boundary::Open).unwrap();
    for i in 0..n {
        let expected = 1000.0
            * thelen.normalized_fascicle_force(length[i] / 0.1, velocity[i] / 0.1, activation[i])
            * pennation[i].cos();
        approx::assert_relative_eq!(forces[i], expected, max_relative = 1e-12);
    }
    // Bad samples are named as for the one-element muscle.
    let mut bad = activation.clone();
    bad[7] = 1.5;
    let trial = OneElementTrial { activation: &bad, ..trial };
    assert!(matches!(
        force_series(&thelen, &trial),
        Err(musculotendon::Error::OutOfRange { series: "activation", index: 7, .. })
    ));
}

/// One `parameters` for a model that is both a fascicle force model and a unit's fibre: with
/// the prelude and the units' module both imported, the call is not ambiguous.
#[test]
fn one_parameters_method_with_every_trait_in_scope() {
    #[allow(unused_imports)]
    use musculotendon::musculotendon::*;
    use musculotendon::prelude::*;
    let p = MuscleParameters::from_fascicle_slack_length(1179.0, 0.055).unwrap();
    let one = OneElementMuscle::thesis(p);
    let two = TwoElementMuscle::thesis(p);
    assert_eq!(one.parameters(), &p);
    assert_eq!(two.parameters(), &p);
    assert_eq!(Fascicle(one).parameters(), &p);
}
