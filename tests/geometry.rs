//! Geometric muscle models of chapter 4 (Eq. 4-2 to 4-12, Table 4-1) over a
//! realistic synthetic pedal cycle: conservation laws, reductions 3D → 2D → 1D,
//! gearing, convergence in Δt, feasibility and errors.

use approx::assert_relative_eq;

use musculotendon::geometry::{
    ConstantArea, ConstantThickness, ConstantVolume, FixedPennation, Geometry, GeometryOutput, GeometryTrial,
    InitialLoad, InitialState, MeasuredTrial, SolverSettings, StepProblem, gearing_at_max_belly_shortening,
    shape_change, solve_trial, sweep,
};
use musculotendon::muscle::{FascicleForce, MuscleParameters, ThesisOneElementMuscle};
use musculotendon::prelude::*;
use proptest::prelude::*;
use std::f64::consts::PI;

const L0: f64 = 0.05; // normalising fascicle length, m
const LF_I: f64 = 0.055; // initial fascicle length at 270°, m
const BETA_I_DEG: f64 = 18.0;
const BELLY_MEAN: f64 = 0.25; // m

/// A synthetic MG pedal cycle (80 r.p.m.): belly length shortening through the
/// downstroke, activation bursting at ~120° of crank angle. `n` samples, start at 270°.
struct Cycle {
    belly: Vec<f64>,
    activation: Vec<f64>,
    dt: f64,
    start: usize,
}

fn cycle(n: usize, amplitude: f64, peak_activation: f64) -> Cycle {
    let period = 0.75;
    let theta = |i: usize| 2.0 * PI * i as f64 / n as f64;
    let belly = (0..n).map(|i| BELLY_MEAN + amplitude * (theta(i) - 30f64.to_radians()).cos()).collect();
    let activation = (0..n)
        .map(|i| {
            let d = theta(i) - 120f64.to_radians();
            0.02 + (peak_activation - 0.02) * (0.5 * (1.0 + d.cos())).powi(4)
        })
        .collect();
    Cycle { belly, activation, dt: period / n as f64, start: n * 3 / 4 }
}

fn muscle() -> ThesisOneElementMuscle<f64> {
    OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, L0).unwrap())
}

/// The thesis's muscle with Otten's curve read from its table (`TabulatedOtten`).
fn tabulated_muscle() -> impl FascicleForce<f64> {
    OneElementMuscle::new(
        MuscleParameters::from_fascicle_slack_length(1000.0, L0).unwrap(),
        musculotendon::force_length::TabulatedOtten::new(OttenForceLength::thesis()),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::one_element(),
    )
}

fn trial(c: &Cycle) -> GeometryTrial<'_, f64> {
    GeometryTrial {
        belly_length: &c.belly,
        activation: &c.activation,
        sample_interval: c.dt,
        boundary: Boundary::Periodic,
        start: c.start,
        initial_fascicle_length: LF_I,
        initial_pennation: BETA_I_DEG.to_radians(),
        initial_load: InitialLoad::FascicleForce,
    }
}

fn run<G: Geometry<f64>>(g: &G, c: &Cycle) -> GeometryOutput<f64> {
    solve_trial(g, &muscle(), &trial(c), &SolverSettings::default()).unwrap()
}

fn aponeurosis_initial(c: &Cycle) -> f64 {
    c.belly[c.start] - LF_I * BETA_I_DEG.to_radians().cos()
}

#[test]
fn one_d_keeps_thickness() {
    let c = cycle(360, 0.015, 0.45);
    let out = run(&ConstantThickness, &c);
    let t = LF_I * BETA_I_DEG.to_radians().sin();
    for k in 0..out.len() {
        assert_relative_eq!(out.fascicle_length[k] * out.pennation[k].sin(), t, max_relative = 1e-10);
        assert_relative_eq!(out.muscle_thickness[k], t, max_relative = 1e-10);
        assert_relative_eq!(out.aponeurosis_length[k], aponeurosis_initial(&c), max_relative = 1e-10);
    }
    assert_eq!(out.fascicle_length[c.start], LF_I);
}

#[test]
fn two_d_keeps_area_and_stretches_the_aponeurosis_by_eq_4_6() {
    let c = cycle(360, 0.015, 0.45);
    let compliance = 0.05;
    let out = run(&ConstantArea::new(compliance).unwrap(), &c);
    let apo_i = aponeurosis_initial(&c);
    let area = LF_I * BETA_I_DEG.to_radians().sin() * apo_i;
    let mut max_stretch: f64 = 0.0;
    for k in 0..out.len() {
        let (l, b, apo) = (out.fascicle_length[k], out.pennation[k], out.aponeurosis_length[k]);
        assert_relative_eq!(l * b.sin() * apo, area, max_relative = 1e-10);
        // Eq. 4-6: l_apo/l_apo,i = (1 + C_apo F̂_f cos β) / K_i, with K_i the initial state's own stretch.
        let k_i = 1.0 + compliance * out.normalized_fascicle_force[c.start] * BETA_I_DEG.to_radians().cos();
        let expected = (1.0 + compliance * out.normalized_fascicle_force[k] * b.cos()) / k_i;
        assert_relative_eq!(apo / apo_i, expected, max_relative = 1e-10);
        max_stretch = max_stretch.max(apo / apo_i - 1.0);
        assert!(out.residual[k] <= SolverSettings::<f64>::default().residual_tolerance());
    }
    // The aponeurosis really stretched under load (the test is not vacuous).
    assert!(max_stretch > 0.005, "max stretch {max_stretch}");
}

#[test]
fn three_d_keeps_fascicle_volume() {
    let c = cycle(360, 0.015, 0.45);
    for (compliance, n) in [(0.05, 0.5), (0.1, 0.25), (0.0, 0.5), (0.15, -0.2), (0.05, 0.9)] {
        let out = run(&ConstantVolume::new(compliance, n).unwrap(), &c);
        for k in 0..out.len() {
            let stretch = out.fascicle_length[k] / LF_I;
            // Thickness ratio from the geometry (Eq. 4-10/4-11), width ratio from Eq. 4-9.
            let r_t = out.fascicle_thickness_ratio[k];
            let r_w = r_t.powf(n / (1.0 - n));
            assert_relative_eq!(stretch * r_t * r_w, 1.0, max_relative = 1e-10);
            assert_relative_eq!(out.fascicle_width_ratio[k], r_w, max_relative = 1e-10);
            // Eq. 4-12 itself.
            let lhs = stretch.powf(1.0 - n)
                * out.pennation[k].sin()
                * (out.aponeurosis_length[k] / aponeurosis_initial(&c));
            assert_relative_eq!(lhs, BETA_I_DEG.to_radians().sin(), max_relative = 1e-10);
        }
    }
}

#[test]
fn reductions_3d_to_2d_to_1d() {
    let c = cycle(360, 0.015, 0.45);
    let two = run(&ConstantArea::new(0.07).unwrap(), &c);
    let three_as_two = run(&ConstantVolume::new(0.07, 0.0).unwrap(), &c);
    for k in 0..two.len() {
        assert_relative_eq!(three_as_two.fascicle_length[k], two.fascicle_length[k], max_relative = 1e-12);
        assert_relative_eq!(three_as_two.pennation[k], two.pennation[k], max_relative = 1e-12);
    }
    let one = run(&ConstantThickness, &c);
    for g in [ConstantVolume::new(0.0, 0.0).unwrap()] {
        let three_as_one = run(&g, &c);
        for k in 0..one.len() {
            assert_relative_eq!(
                three_as_one.fascicle_length[k],
                one.fascicle_length[k],
                max_relative = 1e-10
            );
            assert_relative_eq!(three_as_one.pennation[k], one.pennation[k], max_relative = 1e-10);
        }
    }
    let two_rigid = run(&ConstantArea::new(0.0).unwrap(), &c);
    for k in 0..one.len() {
        assert_relative_eq!(two_rigid.fascicle_length[k], one.fascicle_length[k], max_relative = 1e-10);
    }
    // n = 1, C_apo = 0: pennation stays at β_i; the fixed-pennation model agrees.
    let width_only = run(&ConstantVolume::new(0.0, 1.0).unwrap(), &c);
    let fixed = run(&FixedPennation, &c);
    for k in 0..one.len() {
        assert_relative_eq!(width_only.pennation[k], BETA_I_DEG.to_radians(), max_relative = 1e-9);
        assert_relative_eq!(width_only.fascicle_length[k], fixed.fascicle_length[k], max_relative = 1e-10);
    }
}

#[test]
fn one_d_gearing_is_one_over_cos_beta_and_belly_shortening_shortens_fascicles() {
    let c = cycle(3600, 0.015, 0.45);
    let out = run(&ConstantThickness, &c);
    let v_max = out.belly_velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..out.len() {
        let v_b = out.belly_velocity[k];
        if v_b.abs() > 0.3 * v_max {
            // v_b/v_f = 1/cos β in continuous time; central differences agree to O(Δt²).
            let g = out.gearing[k].unwrap();
            assert_relative_eq!(g, 1.0 / out.pennation[k].cos(), max_relative = 1e-4);
            assert!(g > 1.0);
            // Eq. 4-2, corrected: belly and fascicles move in the same direction.
            assert_eq!(v_b.signum(), out.fascicle_velocity[k].signum());
        }
    }
    let g = out.gearing_at_max_belly_shortening().unwrap();
    assert!(g.belly_velocity < 0.0 && g.fascicle_velocity < 0.0);
    assert_relative_eq!(g.value, 1.0 / out.pennation[g.index].cos(), max_relative = 1e-4);
}

#[test]
fn force_coupled_models_shorten_with_the_belly_and_gear_above_one() {
    let c = cycle(360, 0.015, 0.45);
    for g in
        [&ConstantArea::new(0.05).unwrap() as &dyn Geometry<f64>, &ConstantVolume::new(0.05, 0.5).unwrap()]
    {
        let out = solve_trial(g, &muscle(), &trial(&c), &SolverSettings::default()).unwrap();
        let gear = out.gearing_at_max_belly_shortening().unwrap();
        assert!(gear.fascicle_velocity < 0.0, "{gear:?}");
        assert!(gear.value > 1.0, "{gear:?}");
    }
}

/// Largest difference of pennation and fascicle length between a run at `n`
/// samples and one at `2n`, at common instants.
fn refinement_change<G: Geometry<f64>>(g: &G, n: usize) -> f64 {
    let coarse = run(g, &cycle(n, 0.015, 0.45));
    let fine = run(g, &cycle(2 * n, 0.015, 0.45));
    (0..n)
        .map(|k| {
            let dl = (coarse.fascicle_length[k] - fine.fascicle_length[2 * k]).abs() / LF_I;
            let db = (coarse.pennation[k] - fine.pennation[2 * k]).abs();
            dl.max(db)
        })
        .fold(0.0, f64::max)
}

#[test]
fn halving_dt_converges_at_first_order() {
    for g in [&ConstantArea::new(0.1).unwrap() as &dyn Geometry<f64>, &ConstantVolume::new(0.1, 0.5).unwrap()]
    {
        let e1 = refinement_change(&g, 180);
        let e2 = refinement_change(&g, 360);
        let e3 = refinement_change(&g, 720);
        // Backward Euler in the velocity: each halving of Δt tends to halve the
        // change (ratios seen: 0.63, 0.56); a scheme that does not converge keeps it constant.
        assert!(e2 <= 0.7 * e1 && e3 <= 0.7 * e2 && e3 <= 0.4 * e1, "changes {e1:e}, {e2:e}, {e3:e}");
        assert!(e1 < 1e-3, "change {e1}");
    }
}

#[test]
fn one_d_needs_no_refinement() {
    // The closed form does not depend on Δt at all.
    assert!(refinement_change(&ConstantThickness, 180) < 1e-12);
}

/// Otten's curve without its local expansion: the trial runner then evaluates
/// the curve itself at every solver evaluation.
struct PlainOtten(musculotendon::force_length::OttenForceLength<f64>);

impl ForceLength<f64> for PlainOtten {
    fn force(&self, normalized_length: f64) -> f64 {
        self.0.force(normalized_length)
    }
}

#[test]
fn the_active_curve_expansion_changes_nothing_but_rounding() {
    // The runner evaluates the active curve from its local expansion within a
    // step; a muscle whose curve has none gets the direct evaluation throughout.
    let c = cycle(360, 0.015, 0.45);
    let plain = OneElementMuscle::new(
        MuscleParameters::from_fascicle_slack_length(1000.0, L0).unwrap(),
        PlainOtten(OttenForceLength::thesis()),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::one_element(),
    );
    for (compliance, n) in [(0.05, 0.5), (0.15, -0.2), (0.0, 0.9)] {
        let g = ConstantVolume::new(compliance, n).unwrap();
        let fast = run(&g, &c);
        let reference = solve_trial(&g, &plain, &trial(&c), &SolverSettings::default()).unwrap();
        for k in 0..fast.len() {
            assert_relative_eq!(fast.fascicle_length[k], reference.fascicle_length[k], max_relative = 1e-13);
            assert_relative_eq!(fast.pennation[k], reference.pennation[k], max_relative = 1e-12);
            assert_relative_eq!(
                fast.normalized_fascicle_force[k],
                reference.normalized_fascicle_force[k],
                max_relative = 1e-11,
                epsilon = 1e-14
            );
        }
    }
}

/// A muscle whose active curve is read from a table (`TabulatedOtten`, pieces
/// checked to 2e-13) solves every geometry model to the same trial as the
/// formula, to the table's tolerance.
#[test]
fn a_tabulated_active_curve_solves_the_same_trial() {
    let c = cycle(360, 0.015, 0.45);
    let tabulated = tabulated_muscle();
    for (compliance, n) in [(0.05, 0.5), (0.15, -0.2), (0.0, 0.9), (0.1, 0.0)] {
        let g = ConstantVolume::new(compliance, n).unwrap();
        let reference = run(&g, &c);
        let table = solve_trial(&g, &tabulated, &trial(&c), &SolverSettings::default()).unwrap();
        for k in 0..table.len() {
            assert_relative_eq!(table.fascicle_length[k], reference.fascicle_length[k], max_relative = 1e-12);
            assert_relative_eq!(table.pennation[k], reference.pennation[k], max_relative = 1e-11);
            assert_relative_eq!(
                table.normalized_fascicle_force[k],
                reference.normalized_fascicle_force[k],
                max_relative = 1e-10,
                epsilon = 1e-13
            );
        }
    }
}

#[test]
fn f32_tracks_f64() {
    let c = cycle(360, 0.015, 0.45);
    let out64 = run(&ConstantVolume::new(0.05, 0.5).unwrap(), &c);
    let to32 = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
    let (belly, activation) = (to32(&c.belly), to32(&c.activation));
    let m32 = OneElementMuscle::thesis(
        MuscleParameters::<f32>::from_fascicle_slack_length(1000.0, L0 as f32).unwrap(),
    );
    let out32 = solve_trial(
        &ConstantVolume::new(0.05f32, 0.5).unwrap(),
        &m32,
        &GeometryTrial {
            belly_length: &belly,
            activation: &activation,
            sample_interval: c.dt as f32,
            boundary: Boundary::Periodic,
            start: c.start,
            initial_fascicle_length: LF_I as f32,
            initial_pennation: BETA_I_DEG.to_radians() as f32,
            initial_load: InitialLoad::FascicleForce,
        },
        &SolverSettings::default(),
    )
    .unwrap();
    for k in 0..out64.len() {
        assert!((out32.fascicle_length[k] as f64 - out64.fascicle_length[k]).abs() < 1e-4 * LF_I);
        assert!((out32.pennation[k] as f64 - out64.pennation[k]).abs() < 1e-4);
    }
}

/// The f32 solve, sample by sample, against the f64 bisection of the same
/// sample (its inputs, and its previous length, as f32 gave them): within the
/// f32 tolerance (64 ε of l_f,i, margin 4). The force it returns is within 1e-5
/// of the f32 force model at its length (as the trial evaluates it: in f32 the
/// backward difference alone carries errors near 1e-5, so the f64 model is no
/// reference for it), and the pennation within 1e-5 of Eq. 4-2 at that force.
#[test]
fn f32_every_sample_is_the_root_to_f32_tolerance() {
    let c = cycle(360, 0.015, 0.45);
    let to32 = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
    let (belly, activation) = (to32(&c.belly), to32(&c.activation));
    let m32 = OneElementMuscle::thesis(
        MuscleParameters::<f32>::from_fascicle_slack_length(1000.0, L0 as f32).unwrap(),
    );
    let m64 = muscle();
    let dt = c.dt as f32;
    for (compliance, n) in [(0.05f32, 0.5f32), (0.15, -0.2), (0.1, 0.9)] {
        let t = GeometryTrial {
            belly_length: &belly,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Periodic,
            start: c.start,
            initial_fascicle_length: LF_I as f32,
            initial_pennation: (BETA_I_DEG as f32).to_radians(),
            initial_load: InitialLoad::FascicleForce,
        };
        let out =
            solve_trial(&ConstantVolume::new(compliance, n).unwrap(), &m32, &t, &SolverSettings::default())
                .unwrap();
        let (c64, n64, dt64) = (compliance as f64, n as f64, dt as f64);
        let (lf_i, beta_i) = (LF_I as f32 as f64, (BETA_I_DEG as f32).to_radians() as f64);
        let a_start = activation[c.start] as f64;
        let f_i = m64.normalized_fascicle_force(lf_i / L0, 0.0, a_start);
        let initial =
            InitialState::new(lf_i, beta_i, belly[c.start] as f64).unwrap().with_fascicle_force(f_i).unwrap();
        let apo = initial.aponeurosis_length() / (1.0 + c64 * f_i * initial.cos_pennation());
        let len = out.len();
        for k in (0..len).filter(|&k| k != c.start) {
            let l_prev = out.fascicle_length[(k + len - 1) % len] as f64;
            let a = activation[k] as f64;
            let force = |l: f64| m64.normalized_fascicle_force(l / L0, (l - l_prev) / dt64 / L0, a);
            let reference = bisect_eq_4_12(&initial, belly[k] as f64, c64, n64, &force);
            let l = out.fascicle_length[k] as f64;
            assert!(
                (l - reference).abs() <= 4.0 * 64.0 * f32::EPSILON as f64 * lf_i,
                "sample {k}: {l} vs {reference}"
            );
            let (l32, l_prev32) = (out.fascicle_length[k], out.fascicle_length[(k + len - 1) % len]);
            let inv_l0 = 1.0 / L0 as f32;
            let f32_force = m32.normalized_fascicle_force(
                l32 * inv_l0,
                (l32 - l_prev32) * (1.0 / dt) * inv_l0,
                activation[k],
            );
            assert_relative_eq!(
                out.normalized_fascicle_force[k],
                f32_force,
                max_relative = 1e-5,
                epsilon = 1e-6
            );
            let cos = (belly[k] as f64 - apo) / (l + apo * c64 * f32_force as f64);
            assert_relative_eq!(out.pennation[k] as f64, cos.acos(), max_relative = 1e-5);
        }
    }
}

#[test]
fn table_4_1() {
    // Small-strain rows for 10 % shortening: (n, Δwidth %, Δthickness %).
    for (n, dw, dt) in [(-0.2, -2.0, 12.0), (0.0, 0.0, 10.0), (0.5, 5.0, 5.0), (1.0, 10.0, 0.0)] {
        let s = shape_change(n, 0.1).unwrap();
        assert_relative_eq!(100.0 * s.width_change_small_strain, dw, epsilon = 1e-12);
        assert_relative_eq!(100.0 * s.thickness_change_small_strain, dt, epsilon = 1e-12);
        // Exact values from Eq. 4-8/4-9 keep the volume: 0.9 (1 + Δw)(1 + Δt) = 1.
        assert_relative_eq!(0.9 * (1.0 + s.width_change) * (1.0 + s.thickness_change), 1.0, epsilon = 1e-14);
    }
    let half = shape_change(0.5, 0.1).unwrap();
    assert_relative_eq!(half.width_change, 0.9f64.powf(-0.5) - 1.0, epsilon = 1e-15);
    assert_relative_eq!(100.0 * half.width_change, 5.409, epsilon = 1e-3);
    assert_relative_eq!(half.width_change, half.thickness_change, epsilon = 1e-15);
    let neg = shape_change(-0.2, 0.1).unwrap();
    assert_relative_eq!(100.0 * neg.width_change, -2.085, epsilon = 1e-3);
    assert_relative_eq!(100.0 * neg.thickness_change, 13.48, epsilon = 1e-2);
    assert!(shape_change(0.5, 1.0).is_err() && shape_change(1.5, 0.1).is_err());
}

#[test]
fn sweep_scores_every_grid_point() {
    // "Measured" data: the 3D model at (0.05, 0.5) plus nothing else, so that grid point scores perfectly.
    let c = cycle(360, 0.015, 0.45);
    let m = muscle();
    let truth = run(&ConstantVolume::new(0.05, 0.5).unwrap(), &c);
    let trials = [MeasuredTrial {
        muscle: &m,
        trial: trial(&c),
        fascicle_length: &truth.fascicle_length,
        pennation: &truth.pennation,
    }];
    let compliances = [0.0, 0.05, 0.1];
    let shapes = [0.0, 0.5, 1.0];
    let s = sweep(&compliances, &shapes, &trials, &SolverSettings::default()).unwrap();
    assert_eq!(s.points.len(), 9);
    let exact = s.at(1, 1).unwrap();
    assert_eq!((exact.compliance, exact.shape_factor), (0.05, 0.5));
    assert_relative_eq!(exact.mean.fascicle_length_r_squared, 1.0, epsilon = 1e-12);
    assert!(exact.mean.fascicle_length_rmse < 1e-12);
    assert!(exact.mean.pennation_rmse < 1e-12);
    assert!(exact.mean.gearing_difference.abs() < 1e-9);
    for p in &s.points {
        assert!(p.mean.pennation_rmse >= exact.mean.pennation_rmse);
        assert_eq!(p.per_trial.len(), 1);
    }
    // The grid point the data came from is the best in pennation RMSE, strictly so against the 1D corner.
    assert!(s.at(0, 0).unwrap().mean.pennation_rmse > 1e-4);
    assert!(s.at(3, 0).is_none() && s.at(0, 3).is_none());
    // At C_apo = 0, n = 1 Eq. 4-12 keeps β = β_i: the prediction is constant and its
    // r² undefined (NaN, not the correlation of rounding noise); every other cell is scored.
    let constant = s.at(0, 2).unwrap();
    assert!(constant.mean.pennation_r_squared.is_nan());
    assert!(constant.mean.pennation_rmse.is_finite());
    for p in s.points.iter().filter(|p| !(p.compliance == 0.0 && p.shape_factor == 1.0)) {
        assert!(p.mean.pennation_r_squared.is_finite(), "({}, {})", p.compliance, p.shape_factor);
    }
}

#[test]
fn gearing_errors() {
    assert!(gearing_at_max_belly_shortening(&[0.1, 0.2], &[0.1, 0.1]).is_err()); // never shortens
    assert!(gearing_at_max_belly_shortening(&[-0.1, 0.2], &[0.0, 0.1]).is_err()); // v_f = 0 there
    assert!(gearing_at_max_belly_shortening(&[-0.1], &[0.1, 0.2]).is_err());
}

#[test]
fn trial_errors_name_the_sample() {
    let settings = SolverSettings::default();
    let m = muscle();
    let mut c = cycle(360, 0.015, 0.45);
    // The belly dips below the initial aponeurosis at sample 10.
    c.belly[10] = aponeurosis_initial(&c) * 0.98;
    for g in [
        &ConstantThickness as &dyn Geometry<f64>,
        &ConstantArea::new(0.05).unwrap(),
        &ConstantVolume::new(0.05, 0.5).unwrap(),
    ] {
        match solve_trial(g, &m, &trial(&c), &settings) {
            Err(Error::InfeasibleGeometry { sample: 10, .. }) => {}
            other => panic!("expected infeasibility at sample 10, got {other:?}"),
        }
    }
    let c = cycle(360, 0.015, 0.45);
    let bad = |t: GeometryTrial<'_, f64>| {
        solve_trial(&ConstantArea::new(0.05).unwrap(), &m, &t, &settings).unwrap_err()
    };
    let base = trial(&c);
    assert!(matches!(
        bad(GeometryTrial { initial_pennation: 0.0, ..base }),
        Error::InvalidInput { name: "initial_pennation", .. }
    ));
    assert!(matches!(
        bad(GeometryTrial { initial_pennation: 1.6, ..base }),
        Error::InvalidInput { name: "initial_pennation", .. }
    ));
    assert!(matches!(
        bad(GeometryTrial { initial_fascicle_length: -0.05, ..base }),
        Error::InvalidInput { name: "initial_fascicle_length", .. }
    ));
    assert!(matches!(bad(GeometryTrial { sample_interval: 0.0, ..base }), Error::InvalidTimeStep { .. }));
    assert!(matches!(bad(GeometryTrial { start: 360, ..base }), Error::InvalidInput { name: "start", .. }));
    assert!(matches!(
        bad(GeometryTrial { boundary: Boundary::Open, ..base }),
        Error::InvalidInput { name: "start", .. }
    ));
    assert!(matches!(
        bad(GeometryTrial { activation: &c.activation[..100], ..base }),
        Error::LengthMismatch { series: "activation", .. }
    ));
    let mut nan_belly = c.belly.clone();
    nan_belly[42] = f64::NAN;
    let t = GeometryTrial { belly_length: &nan_belly, ..trial(&c) };
    assert!(matches!(
        solve_trial(&ConstantThickness, &m, &t, &settings),
        Err(Error::NonFinite { series: "belly_length", index: 42, .. })
    ));
    let mut act = c.activation.clone();
    act[5] = 1.5;
    let t = GeometryTrial { activation: &act, ..trial(&c) };
    assert!(matches!(
        solve_trial(&ConstantThickness, &m, &t, &settings),
        Err(Error::OutOfRange { series: "activation", index: 5, .. })
    ));
}

#[test]
fn a_tight_iteration_limit_reports_non_convergence() {
    let c = cycle(360, 0.015, 0.45);
    let settings = SolverSettings::new(1e-15, 1e-15, 1, 60).unwrap();
    match solve_trial(&ConstantVolume::new(0.1, 0.5).unwrap(), &muscle(), &trial(&c), &settings) {
        Err(Error::SolverNoConvergence { sample, iterations, lower, upper, .. }) => {
            assert_eq!(sample, c.start + 1);
            assert!(iterations >= 1 && lower <= upper);
        }
        other => panic!("expected non-convergence, got {other:?}"),
    }
}

#[test]
fn a_broken_force_model_is_an_error_not_nan() {
    struct Broken(MuscleParameters<f64>);
    impl musculotendon::muscle::Scaled<f64> for Broken {
        fn parameters(&self) -> &MuscleParameters<f64> {
            &self.0
        }
    }
    impl FascicleForce<f64> for Broken {
        fn normalized_fascicle_force(&self, l: f64, _v: f64, _a: f64) -> f64 {
            if l > 1.12 { f64::NAN } else { 0.1 }
        }
    }
    let c = cycle(360, 0.015, 0.45);
    let broken = Broken(MuscleParameters::from_fascicle_slack_length(1000.0, L0).unwrap());
    let r = solve_trial(&ConstantArea::new(0.05).unwrap(), &broken, &trial(&c), &SolverSettings::default());
    assert!(matches!(r, Err(Error::InfeasibleGeometry { .. })), "{r:?}");
    // Broken already at the initial state: the initial load is rejected.
    let t = GeometryTrial { initial_fascicle_length: 0.058, ..trial(&c) };
    let r = solve_trial(&ConstantArea::new(0.05).unwrap(), &broken, &t, &SolverSettings::default());
    assert!(matches!(r, Err(Error::InvalidInput { name: "initial_fascicle_force", .. })), "{r:?}");
}

/// Eq. 4-12 as the solver's doc writes it, by bisection to the last bit: the
/// reference the solver's answer is checked against. An initial state carrying
/// a force F̂_i has its aponeurosis unloaded by K_i = 1 + C F̂_i cos β_i and the
/// constant sin β_i K_i (both exact for F̂_i = 0, Eq. 4-12 as printed).
fn bisect_eq_4_12(
    initial: &InitialState<f64>,
    belly: f64,
    c: f64,
    n: f64,
    force: &dyn Fn(f64) -> f64,
) -> f64 {
    let k_i = 1.0 + c * initial.normalized_fascicle_force() * initial.cos_pennation();
    let (apo, sin_i) = (initial.aponeurosis_length() / k_i, initial.sin_pennation() * k_i);
    let d = belly - apo;
    let r = |l: f64| {
        let f = force(l);
        let cos = d / (l + apo * c * f);
        if !(cos < 1.0 && cos > 0.0) {
            return -sin_i;
        }
        (l / initial.fascicle_length()).powf(1.0 - n) * (1.0 - cos * cos).sqrt() * (1.0 + c * f * cos) - sin_i
    };
    let (mut lo, mut hi) = (1e-4, 1.0);
    assert!(r(lo) < 0.0 && r(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if r(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// Every sample of `out`, a solve of trial `t` by `ConstantVolume::new(c, n)`
/// with muscle `m`, against its own reference: the length against bisection of
/// Eq. 4-12 at that sample's force (velocity from the previous solved sample, as
/// the trial defines it), to the solver's 64 ε of l_f,i with a margin of 4; and
/// the force and pennation the solver returns, which it may take from its last
/// evaluations without evaluating the final step (see `SolverSettings`),
/// against the force model and Eq. 4-2 at that length, to 1e-12 relative.
fn assert_every_sample_is_the_root(
    m: &dyn FascicleForce<f64>,
    t: &GeometryTrial<'_, f64>,
    c: f64,
    n: f64,
    out: &GeometryOutput<f64>,
) {
    let l0 = m.parameters().normalizing_length();
    let (lf_i, start) = (t.initial_fascicle_length, t.start);
    let f_i = m.normalized_fascicle_force(lf_i / l0, 0.0, t.activation[start]);
    let initial = InitialState::new(lf_i, t.initial_pennation, t.belly_length[start])
        .unwrap()
        .with_fascicle_force(f_i)
        .unwrap();
    let apo = initial.aponeurosis_length() / (1.0 + c * f_i * initial.cos_pennation());
    let len = out.len();
    for k in (0..len).filter(|&k| k != start) {
        let l_prev = out.fascicle_length[(k + len - 1) % len];
        let a = t.activation[k];
        let force = |l: f64| m.normalized_fascicle_force(l / l0, (l - l_prev) / t.sample_interval / l0, a);
        let reference = bisect_eq_4_12(&initial, t.belly_length[k], c, n, &force);
        let l = out.fascicle_length[k];
        assert!((l - reference).abs() <= 4.0 * 64.0 * f64::EPSILON * lf_i, "sample {k}: {l} vs {reference}");
        let f = force(l);
        assert_relative_eq!(out.normalized_fascicle_force[k], f, max_relative = 1e-12, epsilon = 1e-15);
        let cos = (t.belly_length[k] - apo) / (l + apo * c * f);
        assert_relative_eq!(out.pennation[k], cos.acos(), max_relative = 1e-12);
    }
}

/// [`assert_every_sample_is_the_root`] over a pedal cycle, with Otten's curve
/// and with its table. Smooth data need under 3.5 evaluations per sample on
/// average (the warm start's cubic extrapolation, and the unevaluated last step).
#[test]
fn every_sample_is_the_root_with_its_own_force_and_pennation() {
    let c = cycle(360, 0.015, 0.45);
    let tabulated = tabulated_muscle();
    let formula = muscle();
    let muscles: [&dyn FascicleForce<f64>; 2] = [&formula, &tabulated];
    for m in muscles {
        for (compliance, n) in [(0.05, 0.5), (0.15, -0.2), (0.1, 0.9), (0.1, 0.0)] {
            let t = trial(&c);
            let out =
                solve_trial(&ConstantVolume::new(compliance, n).unwrap(), m, &t, &SolverSettings::default())
                    .unwrap();
            assert_every_sample_is_the_root(m, &t, compliance, n, &out);
            let evaluations: usize = out.iterations.iter().sum();
            let mean = evaluations as f64 / (out.len() - 1) as f64;
            assert!(mean < 3.5, "C = {compliance}, n = {n}: {mean} evaluations per sample");
        }
    }
}

/// A warm start far from the root with a tiny first step (a sudden change in the
/// data after smooth samples): the bracket search grows its step by the secant
/// through its last two probes, so it brackets in a few evaluations (9 here)
/// where doubling alone would take one per octave (36 here), and the root is
/// the bisection's. (Below the span, where R is continued as a constant, the
/// secant predicts nothing and the search doubles.)
#[test]
fn a_far_warm_start_with_a_tiny_step_brackets_in_few_evaluations() {
    let initial = InitialState::new(LF_I, BETA_I_DEG.to_radians(), BELLY_MEAN).unwrap();
    let force =
        |l: f64| 0.4 * (-((l / L0 - 1.0) / 0.4).powi(2)).exp() + 0.1 * (l / L0 - 1.0).max(0.0).powi(2);
    let settings = SolverSettings::default();
    let model = ConstantVolume::new(0.05, 0.5).unwrap();
    let reference = bisect_eq_4_12(&initial, 0.245, 0.05, 0.5, &force);
    for warm in [0.95 * reference, 1.25 * reference] {
        let step = model
            .solve(&StepProblem {
                sample: 0,
                initial: &initial,
                belly_length: 0.245,
                fascicle_force: &force,
                warm_start: warm,
                search_step: 1e-12,
                settings: &settings,
            })
            .unwrap();
        assert!((step.fascicle_length - reference).abs() <= 4.0 * 64.0 * f64::EPSILON * LF_I);
        assert!(step.iterations <= 15, "{} evaluations from {warm}", step.iterations);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    // One solver step lands on the root of Eq. 4-12 to its tolerance (64 ε of l_f,i,
    // checked with a margin of 4), from any warm start and search step, for a smooth force.
    #[test]
    fn a_step_finds_the_root_to_its_tolerance(
        c in 0.0f64..0.15, n in -1.0f64..0.95, belly in 0.235f64..0.262,
        warm in 0.03f64..0.08, search in 0.0f64..1e-2, gain in 0.0f64..1.5,
    ) {
        let initial = InitialState::new(LF_I, BETA_I_DEG.to_radians(), BELLY_MEAN).unwrap();
        let force = |l: f64| gain * (-((l / L0 - 1.0) / 0.4).powi(2)).exp() + 0.1 * (l / L0 - 1.0).max(0.0).powi(2);
        let settings = SolverSettings::default();
        let step = ConstantVolume::new(c, n).unwrap().solve(&StepProblem {
            sample: 0, initial: &initial, belly_length: belly, fascicle_force: &force,
            warm_start: warm, search_step: search, settings: &settings,
        }).unwrap();
        let reference = bisect_eq_4_12(&initial, belly, c, n, &force);
        prop_assert!((step.fascicle_length - reference).abs() <= 4.0 * 64.0 * f64::EPSILON * LF_I,
            "{} vs {} ({} evaluations)", step.fascicle_length, reference, step.iterations);
    }

    // Random feasible cycles: every sample converged and is the root of its own
    // Eq. 4-12 (`assert_every_sample_is_the_root`), β in (0, π/2), outputs finite.
    #[test]
    fn random_feasible_inputs_solve(
        compliance in 0.0f64..0.15, n in -0.2f64..=1.0,
        amplitude in 0.002f64..0.02, peak in 0.05f64..1.0,
        lf in 0.04f64..0.07, beta_deg in 10.0f64..35.0,
    ) {
        let c = cycle(120, amplitude, peak);
        let t = GeometryTrial { initial_fascicle_length: lf, initial_pennation: beta_deg.to_radians(), ..trial(&c) };
        let settings = SolverSettings::default();
        let out = solve_trial(&ConstantVolume::new(compliance, n).unwrap(), &muscle(), &t, &settings).unwrap();
        assert_every_sample_is_the_root(&muscle(), &t, compliance, n, &out);
        for k in 0..out.len() {
            prop_assert!(out.residual[k] <= settings.residual_tolerance());
            prop_assert!(out.pennation[k] > 0.0 && out.pennation[k] < PI / 2.0);
            for v in [out.fascicle_length[k], out.fascicle_velocity[k], out.aponeurosis_length[k],
                      out.muscle_thickness[k], out.fascicle_thickness_ratio[k], out.fascicle_width_ratio[k],
                      out.normalized_fascicle_force[k], out.force_along_line_of_action[k], out.belly_velocity[k]] {
                prop_assert!(v.is_finite());
            }
        }
    }

    // Random infeasible cycles: a belly dip below the aponeurosis at a random sample is reported there.
    #[test]
    // (The initial load stretches l_apo,i by under 1 % here, so a dip of 2 % or more is below the unloaded aponeurosis.)
    fn random_infeasible_inputs_name_the_sample(dip in 0usize..120, depth in 0.02f64..0.1, compliance in 0.0f64..0.15, n in -0.2f64..=1.0) {
        let mut c = cycle(120, 0.01, 0.4);
        prop_assume!(dip != c.start);
        let apo = aponeurosis_initial(&c);
        c.belly[dip] = apo * (1.0 - depth);
        let r = solve_trial(&ConstantVolume::new(compliance, n).unwrap(), &muscle(), &trial(&c), &SolverSettings::default());
        prop_assert!(matches!(r, Err(Error::InfeasibleGeometry { sample, .. }) if sample == dip), "{:?}", r.err());
    }
}

#[cfg(feature = "rayon")]
#[test]
fn parallel_sweep_is_identical_to_the_serial_one() {
    let c = cycle(120, 0.015, 0.45);
    let m = muscle();
    let truth = run(&ConstantVolume::new(0.05, 0.5).unwrap(), &c);
    let trials = [MeasuredTrial {
        muscle: &m,
        trial: trial(&c),
        fascicle_length: &truth.fascicle_length,
        pennation: &truth.pennation,
    }];
    let (cs, ns) = ([0.0, 0.03, 0.06, 0.09], [-0.2, 0.3, 0.8]);
    let serial = sweep(&cs, &ns, &trials, &SolverSettings::default()).unwrap();
    let parallel =
        musculotendon::geometry::sweep_parallel(&cs, &ns, &trials, &SolverSettings::default()).unwrap();
    assert_eq!(serial, parallel);
}

/// Eq. 4-6/4-7 at every sample: l_apo = l_apo,0 (1 + C F̂ cos β), with the unloaded length
/// l_apo,0 = l_apo,i / (1 + C F̂_i cos β_i) for an initial state loaded by the fascicle force,
/// and l_apo,0 = l_apo,i for one the trial says was unloaded.
#[test]
fn the_initial_load_option_fixes_the_unloaded_aponeurosis() {
    let c = cycle(360, 0.008, 0.6);
    let compliance = 0.1;
    let model = ConstantArea::new(compliance).unwrap();
    // Start where the muscle is active, so that the two readings differ.
    let active = Cycle { start: 120, ..cycle(360, 0.008, 0.6) };
    let mut differences = Vec::new();
    for cycle in [&c, &active] {
        let base = GeometryTrial { start: cycle.start, ..trial(cycle) };
        let loaded = solve_trial(&model, &muscle(), &base, &SolverSettings::default()).unwrap();
        let unloaded = solve_trial(
            &model,
            &muscle(),
            &GeometryTrial { initial_load: InitialLoad::Unloaded, ..base },
            &SolverSettings::default(),
        )
        .unwrap();
        let i = cycle.start;
        let apo_i = cycle.belly[i] - LF_I * BETA_I_DEG.to_radians().cos();
        let stretch = |out: &GeometryOutput<f64>, k: usize| {
            1.0 + compliance * out.normalized_fascicle_force[k] * out.pennation[k].cos()
        };
        for k in (0..360).step_by(7) {
            assert_relative_eq!(
                loaded.aponeurosis_length[k],
                apo_i / stretch(&loaded, i) * stretch(&loaded, k),
                max_relative = 1e-8
            );
            assert_relative_eq!(
                unloaded.aponeurosis_length[k],
                apo_i * stretch(&unloaded, k),
                max_relative = 1e-8
            );
        }
        // Both hold the measured initial state at the start sample.
        assert_eq!(unloaded.fascicle_length[i], LF_I);
        let largest = (0..360)
            .map(|k| (loaded.fascicle_length[k] - unloaded.fascicle_length[k]).abs())
            .fold(0.0, f64::max);
        differences.push(largest);
    }
    // The readings differ, and more where the initial state is active (the passive force
    // loads the aponeurosis at 270° too: l_f,i = 1.1 l_0).
    assert!(differences[0] > 1e-5 && differences[1] > 2.0 * differences[0], "{differences:?}");
    // With a rigid aponeurosis the load changes nothing.
    let rigid = ConstantArea::new(0.0).unwrap();
    let a = solve_trial(&rigid, &muscle(), &trial(&active), &SolverSettings::default()).unwrap();
    let b = solve_trial(
        &rigid,
        &muscle(),
        &GeometryTrial { initial_load: InitialLoad::Unloaded, ..trial(&active) },
        &SolverSettings::default(),
    )
    .unwrap();
    assert_eq!(a.fascicle_length, b.fascicle_length);
}

/// The force-free geometries run without a muscle, and give what `solve_trial` gives them with one.
#[test]
fn force_free_geometries_need_no_muscle() {
    use musculotendon::geometry::{KinematicTrial, solve_kinematics};
    let c = cycle(360, 0.008, 0.6);
    let kinematic = KinematicTrial {
        belly_length: &c.belly,
        sample_interval: c.dt,
        boundary: Boundary::Periodic,
        start: c.start,
        initial_fascicle_length: LF_I,
        initial_pennation: BETA_I_DEG.to_radians(),
    };
    let with_muscle =
        |g: &dyn Geometry<f64>| solve_trial(g, &muscle(), &trial(&c), &SolverSettings::default()).unwrap();
    let pairs = [
        (solve_kinematics(&ConstantThickness, &kinematic).unwrap(), with_muscle(&ConstantThickness)),
        (solve_kinematics(&FixedPennation, &kinematic).unwrap(), with_muscle(&FixedPennation)),
    ];
    for (k, full) in &pairs {
        assert_eq!(k.fascicle_length, full.fascicle_length);
        assert_eq!(k.pennation, full.pennation);
        assert_eq!(k.aponeurosis_length, full.aponeurosis_length);
        assert_eq!(k.gearing, full.gearing);
    }
    // (And the two are different models.)
    assert_ne!(pairs[0].0.pennation, pairs[1].0.pennation);
    // Its errors are solve_trial's.
    let bad = KinematicTrial { initial_pennation: 1.6, ..kinematic };
    assert!(solve_kinematics(&ConstantThickness, &bad).is_err());
    let empty = KinematicTrial { belly_length: &[], ..kinematic };
    assert!(solve_kinematics(&ConstantThickness, &empty).is_err());
}
