//! Figure 4-8 on synthetic data: the 1D, 2D (C_apo = 0.05) and 3D (C_apo = 0.05,
//! n = 0.5) geometric models driven by belly length and activation through a
//! pedal cycle, scored against "measured" fascicle length, pennation and gearing.
//!
//! Run with `cargo run --release --example geometry_models`.
//!
//! **The data are synthetic.** The "measurements" come from a 3D model with
//! other parameters (C_apo = 0.08, n = 0.25) plus a deterministic digitising
//! error (±0.4° and ±0.2 mm ripples), for an MG-like muscle (l0 = 50 mm,
//! l_f,i = 55 mm, β_i = 18° at 270° of the crank cycle, belly ≈ 250 mm) at the
//! three conditions of Figure 4-7. The printed numbers show what the crate
//! computes; they are not the thesis's results.

use musculotendon::geometry::InitialLoad;
use musculotendon::geometry::{
    ConstantArea, ConstantThickness, ConstantVolume, Geometry, GeometryTrial, SolverSettings, solve_trial,
};
use musculotendon::prelude::*;
use musculotendon::series::derivative;
use std::f64::consts::PI;

struct Condition {
    cadence_rpm: f64,
    torque_nm: f64,
    peak_activation: f64,
    belly_amplitude: f64,
}

fn main() -> musculotendon::Result<()> {
    let conditions = [
        Condition { cadence_rpm: 80.0, torque_nm: 14.0, peak_activation: 0.32, belly_amplitude: 0.011 },
        Condition { cadence_rpm: 80.0, torque_nm: 44.0, peak_activation: 0.45, belly_amplitude: 0.008 },
        Condition { cadence_rpm: 140.0, torque_nm: 13.0, peak_activation: 0.45, belly_amplitude: 0.010 },
    ];
    let n = 360;
    let muscle = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1100.0, 0.05)?);
    let settings = SolverSettings::default();
    let models: [(&str, Box<dyn Geometry<f64>>); 3] = [
        ("1D (C_apo = 0, n = 0)", Box::new(ConstantThickness)),
        ("2D (C_apo = 0.05, n = 0)", Box::new(ConstantArea::new(0.05)?)),
        ("3D (C_apo = 0.05, n = 0.5)", Box::new(ConstantVolume::new(0.05, 0.5)?)),
    ];
    let truth_model = ConstantVolume::new(0.08, 0.25)?;

    println!(
        "Figure 4-8 on SYNTHETIC data (see the example's doc comment); MG-like muscle, {n} samples per cycle"
    );
    let mut totals = vec![[0.0f64; 5]; models.len()];
    for c in &conditions {
        let period = 60.0 / c.cadence_rpm;
        let dt = period / n as f64;
        let theta = |i: usize| 2.0 * PI * i as f64 / n as f64;
        let belly: Vec<f64> = (0..n).map(|i| 0.25 + c.belly_amplitude * (theta(i) - 0.5).cos()).collect();
        let activation: Vec<f64> = (0..n)
            .map(|i| 0.02 + (c.peak_activation - 0.02) * (0.5 * (1.0 + (theta(i) - 2.1).cos())).powi(4))
            .collect();
        let trial = GeometryTrial {
            belly_length: &belly,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Periodic,
            start: 3 * n / 4, // 270° of the crank cycle
            initial_fascicle_length: 0.055,
            initial_pennation: 18f64.to_radians(),
            initial_load: InitialLoad::FascicleForce,
        };
        let truth = solve_trial(&truth_model, &muscle, &trial, &settings)?;
        let measured_length: Vec<f64> =
            (0..n).map(|i| truth.fascicle_length[i] + 0.0002 * (7.0 * theta(i)).sin()).collect();
        let measured_pennation: Vec<f64> =
            (0..n).map(|i| truth.pennation[i] + 0.4f64.to_radians() * (5.0 * theta(i) + 1.0).sin()).collect();
        let v_b = derivative(&belly, dt, Boundary::Periodic)?;
        let v_f = derivative(&measured_length, dt, Boundary::Periodic)?;
        let measured_gearing = musculotendon::geometry::gearing_at_max_belly_shortening(&v_b, &v_f)?;

        println!();
        println!(
            "{} r.p.m. at {} N m: measured gearing {:.3} at crank angle {}°",
            c.cadence_rpm, c.torque_nm, measured_gearing.value, measured_gearing.index
        );
        println!(
            "  {:<28} {:>8} {:>8} {:>11} {:>12} {:>10} {:>9}",
            "model", "r² β", "r² l_f", "RMSE β (°)", "RMSE l_f (%)", "gearing Δ", "max iter"
        );
        for (m, (name, model)) in models.iter().enumerate() {
            let out = solve_trial(model.as_ref(), &muscle, &trial, &settings)?;
            let predicted_gearing = out.gearing_at_max_belly_shortening()?.value;
            let row = [
                r_squared(&out.pennation, &measured_pennation)?,
                r_squared(&out.fascicle_length, &measured_length)?,
                rmse(&out.pennation, &measured_pennation)?.to_degrees(),
                100.0 * rmse(&out.fascicle_length, &measured_length)? / 0.05,
                measured_gearing.value - predicted_gearing,
            ];
            println!(
                "  {:<28} {:>8.3} {:>8.3} {:>11.2} {:>12.2} {:>10.3} {:>9}",
                name,
                row[0],
                row[1],
                row[2],
                row[3],
                row[4],
                out.iterations.iter().max().unwrap_or(&0)
            );
            for (t, v) in totals[m].iter_mut().zip(row) {
                *t += v / conditions.len() as f64;
            }
        }
    }
    println!();
    println!("Mean over conditions (Figure 4-8 A–E layout):");
    println!(
        "  {:<28} {:>8} {:>8} {:>11} {:>12} {:>10}",
        "model", "r² β", "r² l_f", "RMSE β (°)", "RMSE l_f (%)", "gearing Δ"
    );
    for ((name, _), t) in models.iter().zip(&totals) {
        println!("  {:<28} {:>8.3} {:>8.3} {:>11.2} {:>12.2} {:>10.3}", name, t[0], t[1], t[2], t[3], t[4]);
    }
    Ok(())
}
