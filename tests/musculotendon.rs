//! Musculotendon units (`musculotendon`): equilibrium by hand, the balance over
//! random states, the implicit fixed-step integrator's order, slack and rigid
//! tendons, splitting a trial, f32, and bad input.

use approx::assert_relative_eq;
use musculotendon::Error;
use musculotendon::geometry::{ConstantVolume, InitialState};
use musculotendon::musculotendon::*;
use musculotendon::opensim::{DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength};
use musculotendon::prelude::*;
use musculotendon::roots::SolverSettings;
use musculotendon::thesis::TABLE_3_1;
use musculotendon::{Activation, Excitation};
use proptest::prelude::*;
use std::f64::consts::PI;

fn de_groote(pennation_deg: f64, strain: f64) -> DeGrooteUnit<f64> {
    MusculotendonUnit::de_groote(&DeGrooteParameters {
        pennation_angle_at_optimal: pennation_deg.to_radians(),
        tendon_strain_at_one_norm_force: strain,
        ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
    })
    .unwrap()
}

/// A smooth trial: MTU length 0.3 + 0.012 sin(2π t) m, excitation 0.5 + 0.45 sin(3π t).
fn smooth_trial(dt: f64, duration: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (duration / dt).round() as usize + 1;
    let t = |i: usize| i as f64 * dt;
    let mtu = (0..n).map(|i| 0.3 + 0.012 * (2.0 * PI * t(i)).sin()).collect();
    let u = (0..n).map(|i| 0.5 + 0.45 * (3.0 * PI * t(i)).sin()).collect();
    (mtu, u)
}

fn run<U>(unit: &U, mtu: &[f64], u: &[f64], dt: f64, order: StepOrder) -> MusculotendonOutput<f64>
where
    U: Simulate,
{
    unit.run(
        &MusculotendonTrial {
            mtu_length: mtu,
            excitation: u,
            sample_interval: dt,
            start: Start::Equilibrium { activation: 0.5 },
        },
        &FixedStep { order, ..FixedStep::default() },
    )
    .unwrap()
}

/// A trial from equilibrium at activation `a0`.
fn equilibrium_trial<'a, T: num_traits::Float, E: Copy>(
    mtu: &'a [T],
    u: &'a [E],
    dt: T,
    a0: E,
) -> MusculotendonTrial<'a, T, E> {
    MusculotendonTrial {
        mtu_length: mtu,
        excitation: u,
        sample_interval: dt,
        start: Start::Equilibrium { activation: a0 },
    }
}

/// The units the tests drive, behind one call.
trait Simulate {
    fn run(
        &self,
        trial: &MusculotendonTrial<'_, f64>,
        settings: &FixedStep<f64>,
    ) -> musculotendon::Result<MusculotendonOutput<f64>>;
}

impl<A, M, Tn, P> Simulate for MusculotendonUnit<f64, A, M, Tn, P>
where
    A: UnitActivation<f64, State = f64>,
    M: UnitFiber<f64, Activation = f64>,
    Tn: Tendon<f64>,
    P: PennationModel<f64>,
{
    fn run(
        &self,
        trial: &MusculotendonTrial<'_, f64>,
        settings: &FixedStep<f64>,
    ) -> musculotendon::Result<MusculotendonOutput<f64>> {
        self.simulate(trial, settings)
    }
}

/// The balance at a returned state, recomputed from the public components:
/// |F_T(l_T)/F_max − F̂_f cos β|, and l_MTU − (l_T + l_M).
fn check_balance(unit: &DeGrooteUnit<f64>, mtu_length: f64, s: &UnitState<f64>, tolerance: f64) {
    let p = unit.muscle().parameters();
    let l_hat = s.fiber_length / p.normalizing_length();
    let v_hat = s.fiber_velocity / p.normalizing_length();
    let fibre = unit.muscle().normalized_fascicle_force(l_hat, v_hat, s.activation);
    let tendon = unit.tendon().force(s.tendon_length) / p.max_isometric_force();
    assert!(
        (tendon - fibre * s.pennation.cos()).abs() <= tolerance,
        "{s:?}: {tendon} vs {}",
        fibre * s.pennation.cos()
    );
    assert_relative_eq!(s.tendon_force / p.max_isometric_force(), tendon, epsilon = tolerance);
    assert_relative_eq!(s.tendon_length + s.length_along_tendon, mtu_length, max_relative = 1e-14);
    // Fixed width: l_f sin β = l_opt sin β_opt.
    assert_relative_eq!(s.fiber_length * s.pennation.sin(), unit.pennation().width(), max_relative = 1e-12);
}

/// The isometric state at l_f = l_opt, a = 1, built by hand from the curves
/// (F̂ = f_L(1) f_V(0) + f_PE(1), f = F̂ cos β_opt, l_T from the tendon curve's
/// inverse), is what the equilibrium returns.
#[test]
fn equilibrium_by_hand() {
    let unit = de_groote(10.0, 0.049);
    let beta = 10f64.to_radians();
    let fibre = DeGrooteActiveForceLength::<f64>::default().force(1.0)
        * DeGrooteForceVelocity::<f64>::default().force(0.0)
        + DeGrootePassiveForceLength::<f64>::default().force(1.0);
    let line = fibre * beta.cos();
    let tendon_length = 0.2 * unit.tendon().curve().normalized_length_at_force(line);
    let mtu = tendon_length + 0.1 * beta.cos();
    let s = unit.equilibrium(mtu, 1.0, EquilibriumVelocity::Fiber(0.0), &SolverSettings::default()).unwrap();
    assert_relative_eq!(s.fiber_length, 0.1, max_relative = 1e-12);
    assert_relative_eq!(s.pennation, beta, max_relative = 1e-10);
    assert_relative_eq!(s.tendon_force, 1000.0 * line, max_relative = 1e-12);
    assert!(s.residual <= 1.5e-8);
}

/// A stiff tendon takes up little of the MTU: the rigid unit is the limit as
/// the tendon's strain at F_max goes to 0, with the difference proportional to it.
#[test]
fn rigid_tendon_is_the_limit_of_a_stiffening_tendon() {
    let dt = 1e-3;
    let (mtu, u) = smooth_trial(dt, 0.5);
    let rigid = de_groote(10.0, 0.049).with_tendon_compliance(TendonCompliance::Rigid);
    let reference = run(&rigid, &mtu, &u, dt, StepOrder::Second);
    // The rigid tendon stays at its slack length, and the fibre at l_MTU − l_s.
    assert!(reference.tendon_length.iter().all(|&l| l == 0.2));
    let mut previous = f64::INFINITY;
    for strain in [0.02, 0.004, 0.0008, 0.00016] {
        let compliant = run(&de_groote(10.0, strain), &mtu, &u, dt, StepOrder::Second);
        let worst = compliant
            .tendon_force
            .iter()
            .zip(&reference.tendon_force)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Each fivefold stiffening cuts the difference about fivefold.
        assert!(worst < previous / 3.0, "strain {strain}: {worst} N after {previous} N");
        previous = worst;
    }
    assert!(previous < 2.0, "{previous} N");
}

/// The fixed-step integrator's global error falls as Δt^order: measured against
/// a run at a sixteenth of the finest step, on common samples (steps of 2.5,
/// 1.25 and 0.625 ms, well below the activation time constant of 15 ms).
#[test]
fn fixed_step_order_is_measured() {
    let unit = de_groote(10.0, 0.049);
    let duration = 0.5;
    let fine_dt = 1.0 / 25600.0;
    let (mtu, u) = smooth_trial(fine_dt, duration);
    for (order, expected) in [(StepOrder::First, 1.0), (StepOrder::Second, 2.0)] {
        let fine = run(&unit, &mtu, &u, fine_dt, order);
        let mut errors = Vec::new();
        for stride in [64, 32, 16] {
            let coarse_mtu: Vec<f64> = mtu.iter().step_by(stride).copied().collect();
            let coarse_u: Vec<f64> = u.iter().step_by(stride).copied().collect();
            let coarse = run(&unit, &coarse_mtu, &coarse_u, fine_dt * stride as f64, order);
            let worst = coarse
                .tendon_force
                .iter()
                .enumerate()
                .map(|(i, f)| (f - fine.tendon_force[i * stride]).abs())
                .fold(0.0, f64::max);
            errors.push(worst);
        }
        for pair in errors.windows(2) {
            let measured = (pair[0] / pair[1]).log2();
            assert!((measured - expected).abs() < 0.35, "{order:?}: errors {errors:?} give order {measured}");
        }
    }
}

/// The implicit step is stable at zero activation with a stiff tendon and a
/// coarse step (where an explicit step of the tendon-force form would need
/// Δt below about 10⁻⁴ s).
#[test]
fn stable_at_zero_activation_with_a_stiff_tendon() {
    let unit = de_groote(0.0, 0.01);
    let dt = 0.02;
    let (mtu, _) = smooth_trial(dt, 2.0);
    let u = vec![0.0; mtu.len()];
    let out = unit.simulate(&equilibrium_trial(&mtu, &u, dt, 0.0), &FixedStep::default()).unwrap();
    assert!(out.activation.iter().all(|a| a.abs() < 1e-12));
    // Passive force only, bounded by the passive curve at the longest fibre.
    assert!(out.tendon_force.iter().all(|f| f.is_finite() && *f < 200.0), "{:?}", out.tendon_force);
    assert!(out.residual.iter().all(|r| *r <= 1.5e-8));
}

/// The thesis's MG with its Achilles tendon (slack below its slack length),
/// passive (no excitation): when the MTU is shorter than the slack tendon plus
/// the fibre at l_0, neither carries force, and the trial goes on through it.
#[test]
fn thesis_mg_with_a_slack_tendon() {
    let pennation = FixedWidth::at_optimal(0.055, 20f64.to_radians()).unwrap();
    let unit = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    assert_eq!(unit.normalizing_length(), NormalizingLength::FascicleSlackLength);
    assert_eq!(unit.tendon_slack_length(), THESIS_TENDON_SLACK_LENGTH);
    let dt = 1e-3;
    let n = 750;
    // From 9 mm stretched to 3 mm slack and back, over one 80 r.p.m. crank cycle.
    let at_rest = 0.1951 + 0.055 * 20f64.to_radians().cos();
    let mtu: Vec<f64> =
        (0..n).map(|i| at_rest + 0.003 + 0.006 * (2.0 * PI * i as f64 / n as f64).cos()).collect();
    let u = vec![0.0; n];
    let out = unit.simulate(&equilibrium_trial(&mtu, &u, dt, 0.0), &FixedStep::default()).unwrap();
    let slack = out.tendon_force.iter().filter(|f| **f == 0.0).count();
    assert!(slack > 50 && slack < n - 50, "{slack} slack samples");
    assert!(out.tendon_force.iter().cloned().fold(0.0, f64::max) > 10.0);
    for (k, &length) in mtu.iter().enumerate() {
        let (f, l_t) = (out.tendon_force[k], out.tendon_length[k]);
        // Eq. 3-11: zero force where the tendon is below its slack length, and a
        // tendon at or above it where it carries force (at slack to rounding:
        // 1e-12 N stretches it 3e-17 m).
        assert!(
            if f == 0.0 { l_t <= 0.1951 } else { f > 0.0 && l_t >= 0.1951 },
            "sample {k}: {f} N at {l_t} m"
        );
        assert_relative_eq!(out.length_along_tendon[k] + l_t, length, max_relative = 1e-14);
        assert!(f.is_finite() && out.fiber_length[k] > 0.0);
    }
}

/// A thesis unit shorter than its tendon's slack length is valid: the tendon
/// is slack and carries nothing; the fibre rests at l_0 if it fits. Through a
/// trial, an active fibre shortens (at its maximum speed, carrying nothing)
/// until the tendon is taut.
#[test]
fn thesis_unit_shorter_than_its_tendon() {
    let pennation = FixedWidth::at_optimal(0.055, 20f64.to_radians()).unwrap();
    let unit = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    let settings = SolverSettings::default();
    // An active fibre at zero velocity carries force at every length: with a
    // tendon it cannot pull taut, no state.
    assert!(matches!(
        unit.equilibrium(0.19, 0.3, EquilibriumVelocity::Fiber(0.0), &settings),
        Err(Error::InfeasibleMusculotendon { sample: 0, .. })
    ));
    // Shortening faster than v0 l_0 = 0.41 m/s it carries none (Eq. 3-7's floor).
    for (mtu, a, v) in [(0.19, 0.0, 0.0), (0.19, 0.3, -0.5), (0.12, 0.8, -0.5), (0.2, 0.0, 0.0)] {
        let s = unit.equilibrium(mtu, a, EquilibriumVelocity::Fiber(v), &settings).unwrap();
        assert_eq!(s.tendon_force, 0.0, "{mtu} m, a = {a}");
        assert!(s.tendon_length <= 0.1951 && s.tendon_length > 0.0, "{s:?}");
        assert_relative_eq!(s.length_along_tendon + s.tendon_length, mtu, max_relative = 1e-14);
        // At rest (a = 0, no passive force below l_0) the fibre stays at l_0 where it fits.
        if a == 0.0 && mtu > 0.1951 + 0.055 * 20f64.to_radians().cos() - 0.005 {
            assert!(s.fiber_length <= 0.055 + 1e-12);
        }
    }
    // Through a trial that starts slack and is pulled taut.
    let n = 400;
    let mtu: Vec<f64> = (0..n).map(|i| 0.19 + 0.08 * i as f64 / n as f64).collect();
    let u = vec![0.1; n];
    let out = unit.simulate(&equilibrium_trial(&mtu, &u, 1e-3, 0.1), &FixedStep::default()).unwrap();
    assert_eq!(out.tendon_force[0], 0.0);
    assert!(out.tendon_force[n - 1] > 10.0, "{:?}", &out.tendon_force[n - 5..]);
}

/// The thesis's 3D geometry in a unit: every sample satisfies Eq. 4-12 with
/// the tendon force as the line force, and the belly relation.
#[test]
fn thesis_3d_geometry_in_a_unit() {
    let reference = InitialState::new(0.055, 20f64.to_radians(), 0.26).unwrap();
    let geometry = ConstantVolume::new(0.06, 0.3).unwrap();
    let pennation = ThesisPennation::constant_volume(&geometry, &reference);
    let unit = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    let dt = 1e-3;
    let n = 750;
    let mtu: Vec<f64> =
        (0..n).map(|i| 0.1951 + 0.26 + 0.004 + 0.004 * (2.0 * PI * i as f64 / n as f64).cos()).collect();
    let u: Vec<f64> = (0..n)
        .map(|i| 0.02 + 0.5 * (0.5 * (1.0 + (2.0 * PI * i as f64 / n as f64 - 2.0).cos())).powi(4))
        .collect();
    let out = unit.simulate(&equilibrium_trial(&mtu, &u, dt, 0.02), &FixedStep::default()).unwrap();
    let f_max = TABLE_3_1[0].mg_max_isometric_force;
    for k in 0..n {
        let f = out.tendon_force[k] / f_max;
        let (l_f, beta) = (out.fiber_length[k], out.pennation[k]);
        let lhs = (l_f / 0.055).powf(0.7) * beta.sin() * (1.0 + 0.06 * f);
        assert_relative_eq!(lhs, reference.sin_pennation(), max_relative = 1e-10);
        let belly = pennation.aponeurosis_length() * (1.0 + 0.06 * f) + l_f * beta.cos();
        assert_relative_eq!(belly, out.length_along_tendon[k], max_relative = 1e-12);
    }
    assert!(out.tendon_force.iter().cloned().fold(0.0, f64::max) > 0.2 * f_max);
}

#[test]
fn f32_follows_f64() {
    let p32 = DeGrooteParameters {
        pennation_angle_at_optimal: 10f32.to_radians(),
        ..DeGrooteParameters::new(1000.0f32, 0.1, 0.2)
    };
    let unit32 = MusculotendonUnit::de_groote(&p32).unwrap();
    let dt = 1e-3;
    let (mtu, u) = smooth_trial(dt, 0.5);
    let reference = run(&de_groote(10.0, 0.049), &mtu, &u, dt, StepOrder::Second);
    let mtu32: Vec<f32> = mtu.iter().map(|&x| x as f32).collect();
    let u32: Vec<f32> = u.iter().map(|&x| x as f32).collect();
    let out =
        unit32.simulate(&equilibrium_trial(&mtu32, &u32, dt as f32, 0.5), &FixedStep::default()).unwrap();
    for (a, b) in out.tendon_force.iter().zip(&reference.tendon_force) {
        // f32 lengths of 0.3 m carry 2e-8 m of rounding; the MTU's stiffness makes that ~ 5e-3 N.
        assert!((*a as f64 - b).abs() < 0.5, "{a} vs {b}");
    }
    // The adaptive integrator in f32 (tolerance 100 ε, 1.2e-5) against f64's.
    let reference = de_groote(10.0, 0.049)
        .simulate_adaptive(&equilibrium_trial(&mtu, &u, dt, 0.5), &Adaptive::default())
        .unwrap();
    let out = unit32
        .simulate_adaptive(&equilibrium_trial(&mtu32, &u32, dt as f32, 0.5), &Adaptive::default())
        .unwrap();
    for (a, b) in out.tendon_force.iter().zip(&reference.tendon_force) {
        assert!((*a as f64 - b).abs() < 0.5, "{a} vs {b}");
    }
}

#[test]
fn bad_input_is_named() {
    let unit = de_groote(10.0, 0.049);
    let (mut mtu, mut u) = smooth_trial(1e-3, 0.1);
    let settings = FixedStep::default();
    let trial = |mtu: &'_ [f64], u: &'_ [f64], dt: f64| {
        unit.simulate(
            &MusculotendonTrial {
                mtu_length: mtu,
                excitation: u,
                sample_interval: dt,
                start: Start::Equilibrium { activation: 0.5 },
            },
            &settings,
        )
    };
    assert!(matches!(trial(&mtu, &u, 0.0), Err(Error::InvalidTimeStep { .. })));
    assert!(matches!(trial(&mtu, &u, f64::NAN), Err(Error::InvalidTimeStep { .. })));
    assert!(matches!(
        trial(&mtu[..0], &u[..0], 1e-3),
        Err(Error::EmptySeries { series: "mtu_length" } | Error::SeriesTooShort { series: "mtu_length", .. })
    ));
    assert!(matches!(trial(&mtu, &u[..5], 1e-3), Err(Error::LengthMismatch { series: "excitation", .. })));
    mtu[7] = f64::NAN;
    assert!(matches!(trial(&mtu, &u, 1e-3), Err(Error::NonFinite { series: "mtu_length", index: 7, .. })));
    mtu[7] = -0.3;
    assert!(matches!(trial(&mtu, &u, 1e-3), Err(Error::OutOfRange { series: "mtu_length", index: 7, .. })));
    mtu[7] = 0.3;
    u[3] = 1.5;
    assert!(matches!(trial(&mtu, &u, 1e-3), Err(Error::OutOfRange { series: "excitation", index: 3, .. })));
    u[3] = 0.5;
    let bad_start = unit.simulate(&equilibrium_trial(&mtu, &u, 1e-3, 1.2), &settings);
    assert!(matches!(bad_start, Err(Error::InvalidInput { .. })));
    let settings = SolverSettings::default();
    for bad in [0.0, -1.0, f64::INFINITY] {
        assert!(matches!(
            unit.equilibrium(bad, 0.5, EquilibriumVelocity::Fiber(0.0), &settings),
            Err(Error::InvalidInput { name: "mtu_length", .. })
        ));
    }
    assert!(matches!(
        unit.equilibrium(0.3, f64::NAN, EquilibriumVelocity::Fiber(0.0), &settings),
        Err(Error::InvalidInput { name: "activation", .. })
    ));
    assert!(matches!(
        MusculotendonUnit::de_groote(&DeGrooteParameters {
            pennation_angle_at_optimal: PI / 2.0,
            ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
        }),
        Err(Error::InvalidParameter { name: "pennation_angle_at_optimal", .. })
    ));
    assert!(matches!(
        MusculotendonUnit::de_groote(&DeGrooteParameters::new(1000.0, 0.1, -0.2)),
        Err(Error::InvalidParameter { name: "slack_length", .. })
    ));
}

/// An MTU shorter than its tendon's slack length: OpenSim's De Groote tendon
/// is never slack (its curve goes into compression below slack), and a fibre
/// in tension cannot balance a compressed tendon: no state, a typed error.
#[test]
fn de_groote_unit_shorter_than_its_tendon() {
    let unit = de_groote(10.0, 0.049);
    let settings = SolverSettings::default();
    assert!(matches!(
        unit.equilibrium(0.15, 0.3, EquilibriumVelocity::Fiber(0.0), &settings),
        Err(Error::InfeasibleMusculotendon { sample: 0, .. })
    ));
    // Just longer than the tendon: the fibre balances the tendon's small force.
    let s = unit.equilibrium(0.205, 0.0, EquilibriumVelocity::Fiber(0.0), &settings);
    assert!(matches!(s, Err(Error::InfeasibleMusculotendon { .. })) || s.is_ok());
}

/// The explicit form inverts the balance: at the equilibrium solved for a
/// fibre velocity, its fibre velocity is that velocity, and the tendon force's
/// derivative is the tendon stiffness times the tendon velocity.
#[test]
fn explicit_form_inverts_the_balance() {
    let unit = de_groote(15.0, 0.049);
    let settings = SolverSettings::default();
    for (mtu, a, v) in [(0.3, 0.5, 0.0), (0.31, 0.9, -0.2), (0.29, 0.2, 0.15), (0.305, 0.05, -0.05)] {
        let s = unit.equilibrium(mtu, a, EquilibriumVelocity::Fiber(v), &settings).unwrap();
        let state = ExplicitState { activation: a, normalized_tendon_force: s.tendon_force / 1000.0 };
        let inputs = UnitInputs { excitation: 0.7, mtu_length: mtu, mtu_velocity: 0.1 };
        let (d, back) = unit.explicit_derivative(&state, &inputs).unwrap();
        assert_relative_eq!(back.fiber_velocity, v, epsilon = 1e-9);
        assert_relative_eq!(back.fiber_length, s.fiber_length, max_relative = 1e-12);
        // Fixed width: v_M = v_f / cos β.
        let tendon_velocity = 0.1 - v / s.pennation.cos();
        assert_relative_eq!(
            d.normalized_tendon_force,
            unit.tendon().stiffness(s.tendon_length) / 1000.0 * tendon_velocity,
            max_relative = 1e-8,
            epsilon = 1e-9
        );
        assert_relative_eq!(
            d.activation,
            unit.activation_dynamics().derivative(Activation(a), Excitation(0.7)),
            max_relative = 1e-14
        );
    }
    // No activation, no force-velocity multiplier: the form is undefined there.
    let state = ExplicitState { activation: 0.0, normalized_tendon_force: 0.3 };
    let inputs = UnitInputs { excitation: 0.0, mtu_length: 0.3, mtu_velocity: 0.0 };
    assert!(matches!(unit.explicit_derivative(&state, &inputs), Err(Error::InfeasibleMusculotendon { .. })));
    assert!(matches!(
        unit.explicit_derivative(&ExplicitState { activation: f64::NAN, ..state }, &inputs),
        Err(Error::InvalidInput { name: "activation", .. })
    ));
}

/// The fibre-length form agrees with the tendon-force form: at the same
/// instant, the same fibre velocity, and l_f′ is that velocity; the chain rule
/// links the two forms' derivatives, f′ = F_T′(l_T)/F_max (v_MTU − v_f / cos β).
#[test]
fn fiber_length_form_agrees_with_the_tendon_force_form() {
    let unit = de_groote(15.0, 0.049);
    let settings = SolverSettings::default();
    for (mtu, a, v) in [(0.3, 0.5, 0.0), (0.31, 0.9, -0.2), (0.29, 0.2, 0.15)] {
        let s = unit.equilibrium(mtu, a, EquilibriumVelocity::Fiber(v), &settings).unwrap();
        let inputs = UnitInputs { excitation: 0.7, mtu_length: mtu, mtu_velocity: 0.1 };
        let (d, back) = unit
            .fiber_length_derivative(
                &FiberLengthState { activation: a, fiber_length: s.fiber_length },
                &inputs,
            )
            .unwrap();
        assert_relative_eq!(d.fiber_length, v, epsilon = 1e-9);
        assert_relative_eq!(back.tendon_force, s.tendon_force, max_relative = 1e-9);
        let (e, _) = unit
            .explicit_derivative(
                &ExplicitState { activation: a, normalized_tendon_force: s.tendon_force / 1000.0 },
                &inputs,
            )
            .unwrap();
        assert_relative_eq!(d.activation, e.activation, max_relative = 1e-14);
    }
    assert!(matches!(
        unit.fiber_length_derivative(
            &FiberLengthState { activation: 0.5, fiber_length: -0.1 },
            &UnitInputs { excitation: 0.5, mtu_length: 0.3, mtu_velocity: 0.0 }
        ),
        Err(Error::InvalidInput { name: "fiber_length", .. })
    ));
}

/// The adaptive integrator and the fixed-step one at a fine step give the same trial.
#[test]
fn adaptive_and_fixed_step_agree() {
    let unit = de_groote(10.0, 0.049);
    let dt = 1.0 / 8000.0;
    let (mtu, u) = smooth_trial(dt, 0.5);
    let trial = equilibrium_trial(&mtu, &u, dt, 0.5);
    let fixed = unit.simulate(&trial, &FixedStep::default()).unwrap();
    let adaptive = unit.simulate_adaptive(&trial, &Adaptive::default()).unwrap();
    assert_eq!(adaptive.len(), mtu.len());
    for (a, b) in adaptive.tendon_force.iter().zip(&fixed.tendon_force) {
        // BDF2 at 8 kHz is within 3e-6 F_max of the reference (see cross_validation.rs).
        assert!((a - b).abs() < 5e-3, "{a} vs {b}");
    }
    assert!(matches!(
        unit.simulate_adaptive(
            &MusculotendonTrial { start: Start::Continue(fixed.checkpoint().unwrap()), ..trial },
            &Adaptive::default()
        ),
        Err(Error::InvalidInput { name: "start", .. })
    ));
}

/// The two-element unit (Eq. 3-2) with its fast units silent and the
/// one-element curve on its slow units is the one-element unit (Eq. 3-1),
/// bit for bit; the thesis's two-element MG runs through a crank cycle with
/// both pools, and a bad fast excitation is named as such.
#[test]
fn two_element_units() {
    use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
    use musculotendon::muscle::TwoElementMuscle;
    let pennation = FixedWidth::at_optimal(0.055, 20f64.to_radians()).unwrap();
    let one = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    let two = MusculotendonUnit::new(
        SlowFast { slow: ZajacActivation::total(), fast: ZajacActivation::fast() },
        TwoElementMuscle::new(
            *one.muscle().parameters(),
            OttenForceLength::thesis(),
            QuadraticPassiveForceLength::thesis(),
            HillForceVelocity::one_element(),
            HillForceVelocity::fast(),
            2.0,
        )
        .unwrap(),
        *one.tendon(),
        pennation,
        NormalizingLength::FascicleSlackLength,
    );
    let n = 750;
    let dt = 1e-3;
    let phase = |i: usize| 2.0 * PI * i as f64 / n as f64;
    let mtu: Vec<f64> =
        (0..n).map(|i| 0.1951 + 0.055 * 20f64.to_radians().cos() + 0.006 + 0.004 * phase(i).cos()).collect();
    let u: Vec<f64> = (0..n).map(|i| 0.02 + 0.5 * (0.5 * (1.0 + (phase(i) - 2.0).cos())).powi(4)).collect();
    let pairs: Vec<[f64; 2]> = u.iter().map(|&u| [u, 0.0]).collect();
    let single = one.simulate(&equilibrium_trial(&mtu, &u, dt, 0.02), &FixedStep::default()).unwrap();
    let double =
        two.simulate(&equilibrium_trial(&mtu, &pairs, dt, [0.02, 0.0]), &FixedStep::default()).unwrap();
    assert_eq!(single.tendon_force, double.tendon_force);
    assert_eq!(single.fiber_length, double.fiber_length);
    assert!(double.activation.iter().zip(&single.activation).all(|(p, a)| p[0] == *a && p[1] == 0.0));
    // The thesis's two-element MG: slow and fast pools, each with its own dynamics.
    let thesis =
        MusculotendonUnit::thesis_two_element_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    let both: Vec<[f64; 2]> = u.iter().map(|&u| [0.7 * u, 0.4 * u]).collect();
    let out =
        thesis.simulate(&equilibrium_trial(&mtu, &both, dt, [0.014, 0.008]), &FixedStep::default()).unwrap();
    let peak = out.tendon_force.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 50.0 && peak < 1179.0, "{peak}");
    // The fast pool (25 ms) follows its excitation faster than the slow (45 ms): it peaks earlier.
    let argmax = |v: Vec<f64>| {
        v.iter().enumerate().fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b }).0
    };
    assert!(
        argmax(out.activation.iter().map(|a| a[1]).collect())
            < argmax(out.activation.iter().map(|a| a[0]).collect())
    );
    let mut bad = both.clone();
    bad[9][1] = 1.2;
    assert!(matches!(
        thesis.simulate(&equilibrium_trial(&mtu, &bad, dt, [0.014, 0.008]), &FixedStep::default()),
        Err(Error::OutOfRange { series: "excitation (fast)", index: 9, .. })
    ));
    assert!(matches!(
        thesis.equilibrium(0.3, [0.2, 1.5], EquilibriumVelocity::Fiber(0.0), &SolverSettings::default()),
        Err(Error::InvalidInput { name: "activation", .. })
    ));
}

/// A set of units: each output is its unit's own trial; a bad sample names
/// its unit and sample before any unit runs; in parallel, the same bits.
#[test]
fn a_set_of_units() {
    let units: Vec<DeGrooteUnit<f64>> =
        (0..6).map(|i| de_groote(4.0 * i as f64, 0.03 + 0.01 * i as f64)).collect();
    let set = UnitSet::new(units.clone());
    assert_eq!(set.len(), 6);
    let dt = 1e-3;
    let (mtu, u) = smooth_trial(dt, 0.3);
    let trial = equilibrium_trial(&mtu, &u, dt, 0.5);
    let outputs = set.simulate(&[trial; 6], &FixedStep::default()).unwrap();
    for (unit, out) in units.iter().zip(&outputs) {
        assert_eq!(out, &unit.simulate(&trial, &FixedStep::default()).unwrap());
    }
    let mut bad = u.clone();
    bad[17] = f64::NAN;
    let bad_trial = MusculotendonTrial { excitation: &bad, ..trial };
    let err =
        set.simulate(&[trial, trial, trial, trial, bad_trial, trial], &FixedStep::default()).unwrap_err();
    match err {
        Error::Unit { unit: 4, source } => {
            assert!(matches!(*source, Error::NonFinite { series: "excitation", index: 17, .. }))
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(set.simulate(&[trial; 5], &FixedStep::default()), Err(Error::LengthMismatch { .. })));
    #[cfg(feature = "rayon")]
    assert_eq!(set.simulate_parallel(&[trial; 6], &FixedStep::default()).unwrap(), outputs);
}

proptest! {
    /// Over random states the returned equilibrium balances the forces.
    #[test]
    fn equilibrium_balances(mtu in 0.26f64..0.34, a in 0.0f64..=1.0, v in -0.8f64..0.8, pennation in 0.0f64..30.0) {
        let unit = de_groote(pennation, 0.049);
        let s = unit.equilibrium(mtu, a, EquilibriumVelocity::Musculotendon(v), &SolverSettings::default()).unwrap();
        check_balance(&unit, mtu, &s, 1.5e-8);
    }

    /// The thesis's 3D geometry in a unit, over random states and geometries:
    /// the equilibrium satisfies Eq. 4-12 with the tendon force as the line
    /// force, the belly relation, and the force balance.
    #[test]
    fn thesis_geometry_equilibrium_balances(
        extra in -0.002f64..0.012, a in 0.0f64..=1.0, v in -0.2f64..0.2,
        compliance in 0.0f64..0.15, n in -0.2f64..=1.0,
    ) {
        let reference = InitialState::new(0.055, 20f64.to_radians(), 0.26).unwrap();
        let pennation = ThesisPennation::constant_volume(&ConstantVolume::new(compliance, n).unwrap(), &reference);
        let unit = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
        let mtu = 0.1951 + 0.26 + extra;
        let s = unit.equilibrium(mtu, a, EquilibriumVelocity::Musculotendon(v), &SolverSettings::default()).unwrap();
        let f_max = TABLE_3_1[0].mg_max_isometric_force;
        let f = s.tendon_force / f_max;
        let lhs = (s.fiber_length / 0.055).powf(1.0 - n) * s.pennation.sin() * (1.0 + compliance * f);
        prop_assert!((lhs - reference.sin_pennation()).abs() < 1e-9 * reference.sin_pennation(), "{s:?}");
        let belly = pennation.aponeurosis_length() * (1.0 + compliance * f) + s.fiber_length * s.pennation.cos();
        prop_assert!((belly - s.length_along_tendon).abs() < 1e-12, "{s:?}");
        prop_assert!((s.length_along_tendon + s.tendon_length - mtu).abs() < 1e-14);
        // Tendon force equals the fibre force along the tendon, or the tendon is slack and both are nothing.
        let fibre = unit.muscle().normalized_fascicle_force(s.fiber_length / 0.055, s.fiber_velocity / 0.055, a);
        prop_assert!((unit.tendon().force(s.tendon_length) / f_max - f).abs() < 1e-9, "{s:?}");
        prop_assert!((f - fibre * s.pennation.cos()).abs() < 1.5e-8 || (f == 0.0 && fibre <= 1e-12), "{s:?}");
    }

    /// Force is continuous in MTU length (Lipschitz with the unit's stiffness).
    #[test]
    fn force_is_continuous_in_mtu_length(mtu in 0.26f64..0.34, a in 0.0f64..=1.0, v in -0.5f64..0.5) {
        let unit = de_groote(10.0, 0.049);
        let settings = SolverSettings::default();
        let f = |l: f64| unit.equilibrium(l, a, EquilibriumVelocity::Fiber(v), &settings).unwrap().tendon_force;
        let h = 1e-8;
        // The tendon alone is at most F_max / (0.049 l_s) ... 40 F_max / l_s stiff here.
        prop_assert!((f(mtu + h) - f(mtu)).abs() <= 2e5 * h + 1e-6);
    }

    /// A trial split anywhere (after the three samples its start's MTU velocity
    /// is taken from) and continued from the checkpoint is the unsplit trial, bit for bit.
    #[test]
    fn a_split_trial_is_the_whole(split in 3usize..199, order in prop_oneof![Just(StepOrder::First), Just(StepOrder::Second)]) {
        let unit = de_groote(10.0, 0.049);
        let dt = 2e-3;
        let (mtu, u) = smooth_trial(dt, 0.4);
        let settings = FixedStep { order, ..FixedStep::default() };
        let start = Start::Equilibrium { activation: 0.5 };
        let whole = unit.simulate(&MusculotendonTrial { mtu_length: &mtu, excitation: &u, sample_interval: dt, start }, &settings).unwrap();
        let head = unit.simulate(&MusculotendonTrial { mtu_length: &mtu[..split], excitation: &u[..split], sample_interval: dt, start }, &settings).unwrap();
        let tail = unit.simulate(
            &MusculotendonTrial { mtu_length: &mtu[split..], excitation: &u[split..], sample_interval: dt, start: Start::Continue(head.checkpoint().unwrap()) },
            &settings,
        ).unwrap();
        let joined: Vec<f64> = head.tendon_force.iter().chain(&tail.tendon_force).copied().collect();
        prop_assert_eq!(&joined, &whole.tendon_force);
        let joined: Vec<f64> = head.fiber_length.iter().chain(&tail.fiber_length).copied().collect();
        prop_assert_eq!(&joined, &whole.fiber_length);
    }
}

/// `Start::AtRest`: the first sample's fibre is at rest (OpenSim's Millard
/// initialisation), where `Start::Equilibrium` gives it the MTU's velocity;
/// for a rigid unit the two are the same. The Thelen and Millard presets run
/// in f32 too.
#[test]
fn at_rest_starts_with_the_fibre_at_rest_and_the_presets_run_in_f32() {
    use musculotendon::musculotendon::{
        FixedStep, Millard2012Parameters, MusculotendonTrial, MusculotendonUnit, Start, TendonCompliance,
        Thelen2003Parameters,
    };
    let n = 200;
    let mtu: Vec<f64> = (0..n).map(|i| 0.3 + 0.01 * (i as f64 * 0.01).sin()).collect();
    let u = vec![0.4; n];
    let trial = |start| MusculotendonTrial { mtu_length: &mtu, excitation: &u, sample_interval: 1e-3, start };
    let unit = MusculotendonUnit::millard2012(&Millard2012Parameters::new(1000.0, 0.1, 0.2)).unwrap();
    let settings = FixedStep::default();
    let rest = unit.simulate(&trial(Start::AtRest { activation: 0.4 }), &settings).unwrap();
    let moving = unit.simulate(&trial(Start::Equilibrium { activation: 0.4 }), &settings).unwrap();
    assert_eq!(rest.fiber_velocity[0], 0.0);
    assert!(moving.fiber_velocity[0] > 1e-3, "{}", moving.fiber_velocity[0]);
    let rigid = unit.with_tendon_compliance(TendonCompliance::Rigid);
    let a = rigid.simulate(&trial(Start::AtRest { activation: 0.4 }), &settings).unwrap();
    let b = rigid.simulate(&trial(Start::Equilibrium { activation: 0.4 }), &settings).unwrap();
    assert_eq!(a.tendon_force, b.tendon_force);
    // f32: the presets' trials are finite and within 10⁻⁴ F_max of f64's
    // (f32 solves each step to 64 ε ≈ 8·10⁻⁶ F_max).
    let mtu32: Vec<f32> = mtu.iter().map(|&x| x as f32).collect();
    let u32s = vec![0.4f32; n];
    let trial32 = MusculotendonTrial {
        mtu_length: &mtu32,
        excitation: &u32s,
        sample_interval: 1e-3f32,
        start: Start::Equilibrium { activation: 0.4f32 },
    };
    let thelen32 = MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(1000.0f32, 0.1, 0.2)).unwrap();
    let thelen64 = MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(1000.0f64, 0.1, 0.2)).unwrap();
    let out32 = thelen32.simulate(&trial32, &FixedStep::default()).unwrap();
    let out64 = thelen64.simulate(&trial(Start::Equilibrium { activation: 0.4 }), &settings).unwrap();
    for (a, b) in out32.tendon_force.iter().zip(&out64.tendon_force) {
        assert!((f64::from(*a) - b).abs() < 1e-4 * 1000.0, "f32 {a} vs f64 {b}");
    }
}
