//! The batch kernels agree with the scalar API on 1 M random physiological states
//! (1e-12 relative in f64, 1e-5 in f32), and validate their inputs once.

use musculotendon::batch::{OneElementBatch, TwoElementBatch};
use musculotendon::muscle::{
    MuscleParameters, OneElementMuscle, OneElementState, ThesisOneElementMuscle, TwoElementMuscle,
    TwoElementState,
};
use musculotendon::prelude::*;

/// SplitMix64 uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

const N: usize = 1_000_000;
const L0: f64 = 0.055;
const F_MAX: f64 = 1179.0;

struct States {
    length: Vec<f64>,
    velocity: Vec<f64>,
    pennation: Vec<f64>,
    slow: Vec<f64>,
    fast: Vec<f64>,
}

/// Lengths 0.4–1.8 l0, velocities −12…+6 l0/s (past −v0 of every curve), pennation 0–1.2 rad.
fn states() -> States {
    let mut rng = Rng(42);
    let mut s = States { length: vec![], velocity: vec![], pennation: vec![], slow: vec![], fast: vec![] };
    for _ in 0..N {
        s.length.push(L0 * (0.4 + 1.4 * rng.next()));
        s.velocity.push(L0 * (-12.0 + 18.0 * rng.next()));
        s.pennation.push(1.2 * rng.next());
        s.slow.push(rng.next());
        s.fast.push(rng.next());
    }
    s
}

/// |fast − scalar| relative to the force, with a floor of 1e-9 F_max for forces near zero.
fn worst_error(fast: &[f64], scalar: &[f64]) -> f64 {
    fast.iter().zip(scalar).map(|(a, b)| (a - b).abs() / b.abs().max(1e-9 * F_MAX)).fold(0.0, f64::max)
}

#[test]
fn one_element_batch_matches_scalar_f64_and_f32() {
    let s = states();
    let m = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    let mut out = vec![0.0; N];
    m.force_batch_into(
        &OneElementBatch {
            fascicle_length: &s.length,
            fascicle_velocity: &s.velocity,
            pennation: &s.pennation,
            activation: &s.slow,
        },
        &mut out,
    )
    .unwrap();
    let scalar: Vec<f64> = (0..N)
        .map(|i| {
            m.force(&OneElementState {
                fascicle_length: s.length[i],
                fascicle_velocity: s.velocity[i],
                pennation: s.pennation[i],
                activation: s.slow[i],
            })
            .unwrap()
            .along_tendon
        })
        .collect();
    let e = worst_error(&out, &scalar);
    assert!(e < 1e-12, "f64 worst relative error {e:e}");
    let kernel = m.batch_kernel();
    let (lo, hi) = kernel.table_domain().expect("the thesis curve tabulates");
    assert!(lo < 0.4 && hi > 1.8, "the test's states lie inside the table: {lo} {hi}");
    kernel
        .force_into(
            &OneElementBatch {
                fascicle_length: &s.length,
                fascicle_velocity: &s.velocity,
                pennation: &s.pennation,
                activation: &s.slow,
            },
            &mut out,
        )
        .unwrap();
    let e = worst_error(&out, &scalar);
    assert!(e < 1e-12, "f64 kernel worst relative error {e:e}");

    let to32 = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
    let (l, v, b, a) = (to32(&s.length), to32(&s.velocity), to32(&s.pennation), to32(&s.slow));
    let m32 = OneElementMuscle::thesis(
        MuscleParameters::from_fascicle_slack_length(F_MAX as f32, L0 as f32).unwrap(),
    );
    let mut out32 = vec![0.0f32; N];
    m32.force_batch_into(
        &OneElementBatch { fascicle_length: &l, fascicle_velocity: &v, pennation: &b, activation: &a },
        &mut out32,
    )
    .unwrap();
    let scalar32: Vec<f64> = (0..N)
        .map(|i| {
            m32.force(&OneElementState {
                fascicle_length: l[i],
                fascicle_velocity: v[i],
                pennation: b[i],
                activation: a[i],
            })
            .unwrap()
            .along_tendon as f64
        })
        .collect();
    // f32 relative error with a floor of 1e-4 F_max (f32 resolves about 1e-7 F_max).
    let worst32 = |out32: &[f32]| {
        out32
            .iter()
            .zip(&scalar32)
            .map(|(&a, b)| (a as f64 - b).abs() / b.abs().max(1e-4 * F_MAX))
            .fold(0.0, f64::max)
    };
    let e32 = worst32(&out32);
    assert!(e32 < 1e-5, "f32 worst relative error {e32:e}");
    m32.batch_kernel()
        .force_into(
            &OneElementBatch { fascicle_length: &l, fascicle_velocity: &v, pennation: &b, activation: &a },
            &mut out32,
        )
        .unwrap();
    let e32 = worst32(&out32);
    assert!(e32 < 1e-5, "f32 kernel worst relative error {e32:e}");
}

#[test]
fn two_element_batch_matches_scalar() {
    let s = states();
    let m = TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    let mut out = vec![0.0; N];
    m.force_batch_into(
        &TwoElementBatch {
            fascicle_length: &s.length,
            fascicle_velocity: &s.velocity,
            pennation: &s.pennation,
            slow_activation: &s.slow,
            fast_activation: &s.fast,
        },
        &mut out,
    )
    .unwrap();
    let scalar: Vec<f64> = (0..N)
        .map(|i| {
            m.force(&TwoElementState {
                fascicle_length: s.length[i],
                fascicle_velocity: s.velocity[i],
                pennation: s.pennation[i],
                slow_activation: s.slow[i],
                fast_activation: s.fast[i],
            })
            .unwrap()
            .along_tendon
        })
        .collect();
    let e = worst_error(&out, &scalar);
    assert!(e < 1e-12, "worst relative error {e:e}");
    m.batch_kernel()
        .force_into(
            &TwoElementBatch {
                fascicle_length: &s.length,
                fascicle_velocity: &s.velocity,
                pennation: &s.pennation,
                slow_activation: &s.slow,
                fast_activation: &s.fast,
            },
            &mut out,
        )
        .unwrap();
    let e = worst_error(&out, &scalar);
    assert!(e < 1e-12, "kernel worst relative error {e:e}");
}

/// Lengths far outside the physiological range (0.01–6 l0) reach the kernels'
/// fallback to the formula, sample by sample, among states inside the table.
#[test]
fn kernels_take_the_formula_outside_their_table() {
    let mut rng = Rng(5);
    let n = 100_000;
    let length: Vec<f64> = (0..n)
        .map(|i| L0 * if i % 7 == 0 { 0.01 + 4.9 * rng.next() } else { 0.6 + 0.8 * rng.next() })
        .collect();
    let velocity: Vec<f64> = (0..n).map(|_| L0 * (-5.0 + 8.0 * rng.next())).collect();
    let pennation: Vec<f64> = (0..n).map(|_| 1.2 * rng.next()).collect();
    let activation: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    let m = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    let (lo, hi) = m.batch_kernel().table_domain().unwrap();
    let outside = length.iter().filter(|&&l| l / L0 <= lo || l / L0 >= hi).count();
    assert!(outside > 1000, "{outside} samples outside the table");
    let batch = OneElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        activation: &activation,
    };
    let mut out = vec![0.0; n];
    m.batch_kernel().force_into(&batch, &mut out).unwrap();
    let scalar: Vec<f64> = (0..n)
        .map(|i| {
            m.force(&OneElementState {
                fascicle_length: length[i],
                fascicle_velocity: velocity[i],
                pennation: pennation[i],
                activation: activation[i],
            })
            .unwrap()
            .along_tendon
        })
        .collect();
    let e = worst_error(&out, &scalar);
    assert!(e < 1e-12, "worst relative error {e:e}");
}

/// A curve whose table cannot reach F̂_a = 1 within 64 octaves of l̂ = 1
/// (roundness 0.5: |l̂ − 1|^0.5 falls slowly) is evaluated by the formula.
#[test]
fn kernels_of_curves_without_a_table_use_the_formula() {
    use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
    use musculotendon::force_velocity::HillForceVelocity;
    let p = MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap();
    let m = OneElementMuscle::new(
        p,
        OttenForceLength::new(0.6, 0.3, 0.5).unwrap(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::one_element(),
    );
    let kernel = m.batch_kernel();
    assert!(kernel.table_domain().is_none());
    let s = states();
    let n = 10_000;
    let batch = OneElementBatch {
        fascicle_length: &s.length[..n],
        fascicle_velocity: &s.velocity[..n],
        pennation: &s.pennation[..n],
        activation: &s.slow[..n],
    };
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    kernel.force_into(&batch, &mut a).unwrap();
    m.force_batch_into(&batch, &mut b).unwrap();
    assert_eq!(a, b);
}

#[test]
fn activation_batch_matches_the_exact_step() {
    let mut rng = Rng(7);
    let e: Vec<f64> = (0..100_000).map(|_| rng.next()).collect();
    let z = ZajacActivation::<f64>::total();
    let mut fast = vec![0.0; e.len()];
    z.activation_batch_into(&e, 0.0005, 0.1, &mut fast).unwrap();
    let slow = activation_from_excitation(&z, &e, 0.0005, 0.1).unwrap();
    let worst = fast.iter().zip(&slow).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-13, "worst absolute error {worst:e}");
}

#[test]
fn batches_validate_once_and_name_the_sample() {
    let m = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    let good = vec![L0; 8];
    let zeros = vec![0.0; 8];
    let mut bad_pennation = vec![0.2; 8];
    bad_pennation[5] = 2.0;
    let mut out = vec![0.0; 8];
    let r = m.force_batch_into(
        &OneElementBatch {
            fascicle_length: &good,
            fascicle_velocity: &zeros,
            pennation: &bad_pennation,
            activation: &zeros,
        },
        &mut out,
    );
    assert!(matches!(r, Err(Error::OutOfRange { series: "pennation", index: 5, .. })), "{r:?}");
    let mut nan_velocity = zeros.clone();
    nan_velocity[3] = f64::NAN;
    let r = m.force_batch_into(
        &OneElementBatch {
            fascicle_length: &good,
            fascicle_velocity: &nan_velocity,
            pennation: &zeros,
            activation: &zeros,
        },
        &mut out,
    );
    assert!(matches!(r, Err(Error::NonFinite { series: "fascicle_velocity", index: 3, .. })), "{r:?}");
    let r = m.force_batch_into(
        &OneElementBatch {
            fascicle_length: &good,
            fascicle_velocity: &zeros,
            pennation: &zeros,
            activation: &zeros[..7],
        },
        &mut out,
    );
    assert!(matches!(r, Err(Error::LengthMismatch { series: "activation", .. })), "{r:?}");
    let mut short_out = vec![0.0; 7];
    let r = m.force_batch_into(
        &OneElementBatch {
            fascicle_length: &good,
            fascicle_velocity: &zeros,
            pennation: &zeros,
            activation: &zeros,
        },
        &mut short_out,
    );
    assert!(matches!(r, Err(Error::BufferLength { .. })), "{r:?}");
    let mut too_active = zeros.clone();
    too_active[0] = 1.5;
    let z = ZajacActivation::<f64>::fast();
    assert!(matches!(
        z.activation_batch_into(&too_active, 0.001, 0.0, &mut out),
        Err(Error::OutOfRange { index: 0, .. })
    ));
}

/// Bad samples anywhere in a long series (inside the vectorised validation's
/// lanes and in its remainder) are found and named, in f64 and f32.
#[test]
fn long_batches_name_every_kind_of_bad_sample() {
    fn check<T: Copy + Default, M: BatchForce<T>>(m: &M) {
        let n = 1003;
        let lit = M::lit;
        let good = [vec![lit(L0); n], vec![lit(-0.1); n], vec![lit(0.3); n], vec![lit(0.5); n]];
        let bad: [&[f64]; 4] = [
            &[0.0, -L0, f64::NAN, f64::INFINITY],
            &[f64::NAN, f64::INFINITY, f64::NEG_INFINITY],
            &[-0.01, std::f64::consts::FRAC_PI_2, f64::NAN, f64::INFINITY],
            &[-0.01, 1.01, f64::NAN, f64::NEG_INFINITY],
        ];
        let names = ["fascicle_length", "fascicle_velocity", "pennation", "activation"];
        let mut out = vec![T::default(); n];
        assert!(m.force(&good, &mut out).is_ok());
        for (series, (bad, name)) in bad.iter().zip(names).enumerate() {
            for &value in *bad {
                for index in [0, 15, 16, 517, 991, 992, 1002] {
                    let mut inputs = good.clone();
                    inputs[series][index] = lit(value);
                    let e = m.force(&inputs, &mut out).expect_err("a bad sample must be an error");
                    let (s, i) = match e {
                        Error::OutOfRange { series, index, .. } | Error::NonFinite { series, index, .. } => {
                            (series, index)
                        }
                        other => panic!("{other:?}"),
                    };
                    assert_eq!((s, i), (name, index), "{name}[{index}] = {value}");
                }
            }
        }
    }
    check(&OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap()));
    check(&OneElementMuscle::thesis(
        MuscleParameters::from_fascicle_slack_length(F_MAX as f32, L0 as f32).unwrap(),
    ));
}

/// The batch entry point for either float type.
trait BatchForce<T> {
    fn force(&self, inputs: &[Vec<T>; 4], out: &mut [T]) -> std::result::Result<(), Error>;
    fn lit(x: f64) -> T;
}

macro_rules! batch_force {
    ($t:ty) => {
        impl BatchForce<$t> for ThesisOneElementMuscle<$t> {
            fn force(&self, [l, v, b, a]: &[Vec<$t>; 4], out: &mut [$t]) -> std::result::Result<(), Error> {
                self.force_batch_into(
                    &OneElementBatch {
                        fascicle_length: l,
                        fascicle_velocity: v,
                        pennation: b,
                        activation: a,
                    },
                    out,
                )
            }
            fn lit(x: f64) -> $t {
                x as $t
            }
        }
    };
}
batch_force!(f64);
batch_force!(f32);

/// The activation kernel's two forms of the exact step (the series for Δt/τ ≤ 1/4,
/// exp and division beyond) both match the scalar step, in f64 and f32.
#[test]
fn activation_batch_matches_the_exact_step_at_every_sampling_rate() {
    let mut rng = Rng(11);
    let e: Vec<f64> = (0..20_001).map(|_| rng.next()).collect();
    let e32: Vec<f32> = e.iter().map(|&x| x as f32).collect();
    for (z, z32) in [
        (ZajacActivation::<f64>::fast(), ZajacActivation::<f32>::fast()),
        (ZajacActivation::new(0.04, 0.25).unwrap(), ZajacActivation::new(0.04f32, 0.25).unwrap()),
    ] {
        // Δt/τ from 1/80 to 2: both sides of the series' limit 1/4.
        for dt in [0.0005, 0.005, 0.01, 0.0125, 0.02, 0.05] {
            let mut fast = vec![0.0; e.len()];
            z.activation_batch_into(&e, dt, 0.3, &mut fast).unwrap();
            let slow = activation_from_excitation(&z, &e, dt, 0.3).unwrap();
            let worst = fast.iter().zip(&slow).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-13, "dt {dt}: worst absolute error {worst:e}");
            let mut fast32 = vec![0.0f32; e.len()];
            z32.activation_batch_into(&e32, dt as f32, 0.3, &mut fast32).unwrap();
            let worst32 = fast32.iter().zip(&slow).map(|(&a, b)| (a as f64 - b).abs()).fold(0.0, f64::max);
            assert!(worst32 < 1e-5, "dt {dt}: f32 worst absolute error {worst32:e}");
        }
    }
}

/// A bad excitation anywhere in a long series is named (the range is checked in
/// the pass that computes the steps).
#[test]
fn long_excitation_series_name_the_bad_sample() {
    let z = ZajacActivation::<f64>::fast();
    let mut out = vec![0.0; 1003];
    for (index, value) in [(0, -0.01), (517, f64::NAN), (999, 1.01), (1002, f64::INFINITY)] {
        let mut e = vec![0.5; 1003];
        e[index] = value;
        let r = z.activation_batch_into(&e, 0.001, 0.0, &mut out);
        let found = match r {
            Err(Error::OutOfRange { series: "excitation", index, .. })
            | Err(Error::NonFinite { series: "excitation", index, .. }) => index,
            other => panic!("{other:?}"),
        };
        assert_eq!(found, index);
    }
}

/// At the edges of the domain: pennation up to π/2 − 1 ulp (where cos β ≈ 6e-17
/// and the agreement is absolute: within 1e-12 F_max) and velocities up to
/// ±10¹⁵ l0/s (the curves' limits: 0 shortening, the plateau lengthening),
/// lengths from the least positive to 5 l0: the one- and two-element batches
/// and kernels agree with the scalar API to 1e-12 relative, or 1e-12 F_max.
#[test]
fn batches_agree_with_the_scalar_api_at_the_edges_of_the_domain() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let pennations = [0.0, 1.0, half_pi - 1e-9, f64::from_bits(half_pi.to_bits() - 1)];
    let velocities = [-1e15, -1e6, -7.5 * L0, -1e-300, 0.0, 1e-300, 7.5 * L0, 1e6, 1e15];
    let lengths = [5e-324, 0.3 * L0, L0, 2.0 * L0, 5.0 * L0];
    let (mut length, mut velocity, mut pennation, mut slow, mut fast) =
        (vec![], vec![], vec![], vec![], vec![]);
    for &l in &lengths {
        for &v in &velocities {
            for &b in &pennations {
                for &a in &[0.0, 0.37, 1.0] {
                    length.push(l);
                    velocity.push(v);
                    pennation.push(b);
                    slow.push(a);
                    fast.push(1.0 - a);
                }
            }
        }
    }
    let n = length.len();
    let p = MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap();
    let agree = |name: &str, got: &[f64], expected: &[f64]| {
        for (i, (g, e)) in got.iter().zip(expected).enumerate() {
            let error = (g - e).abs();
            assert!(
                g.is_finite() && error <= 1e-12 * e.abs().max(F_MAX),
                "{name}: {g} against {e} at l = {:e}, v = {:e}, β = {}",
                length[i],
                velocity[i],
                pennation[i]
            );
        }
    };
    let one = OneElementMuscle::thesis(p);
    let batch = OneElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        activation: &slow,
    };
    let scalar: Vec<f64> = (0..n)
        .map(|i| {
            one.force(&OneElementState {
                fascicle_length: length[i],
                fascicle_velocity: velocity[i],
                pennation: pennation[i],
                activation: slow[i],
            })
            .unwrap()
            .along_tendon
        })
        .collect();
    let mut out = vec![0.0; n];
    one.force_batch_into(&batch, &mut out).unwrap();
    agree("one-element batch", &out, &scalar);
    one.batch_kernel().force_into(&batch, &mut out).unwrap();
    agree("one-element kernel", &out, &scalar);
    let two = TwoElementMuscle::thesis(p);
    let batch = TwoElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        slow_activation: &slow,
        fast_activation: &fast,
    };
    let scalar: Vec<f64> = (0..n)
        .map(|i| {
            two.force(&TwoElementState {
                fascicle_length: length[i],
                fascicle_velocity: velocity[i],
                pennation: pennation[i],
                slow_activation: slow[i],
                fast_activation: fast[i],
            })
            .unwrap()
            .along_tendon
        })
        .collect();
    two.force_batch_into(&batch, &mut out).unwrap();
    agree("two-element batch", &out, &scalar);
    two.batch_kernel().force_into(&batch, &mut out).unwrap();
    agree("two-element kernel", &out, &scalar);
}
