//! Calibrating the thesis's one-element model of the MG and the LG to a
//! subject: F_max, the normalising length l0, and the force-velocity v0 and
//! curvature α, fitted over the eight pedalling conditions of chapter 3
//! together, against the thesis's fixed parameters (Table 3-1 and 3.2.1),
//! with each condition's r² and RMSE (% F_max) beside Table 3-4's published
//! one-element scores.
//!
//! Run with `cargo run --release --example calibration`; it prints the tables
//! and writes `figures/calibration.svg`.
//!
//! **The data are synthetic**: the crate's synthetic lab (subject 1 of Table
//! 3-1), whose "true" muscle is a two-element model with its own force-velocity
//! constants; the reference is the lab's tendon force, the inputs its noisy
//! ultrasound fascicle lengths and pennation and its total activation. The
//! calibrated one-element model therefore absorbs what it can of the
//! two-element truth; the published scores come from real subjects.

#[path = "figures/plot.rs"]
#[allow(dead_code)] // the figures' shared helpers; this example draws lines only
mod plot;

use musculotendon::calibration::{CalibrationSettings, Measured, Parameter, Trial, calibrate, score};
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
use musculotendon::series::Boundary;
use musculotendon::synthetic::{LabSettings, Muscle, SyntheticTrial, generate};
use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1, TABLE_3_4};
use plot::{BLACK, BLUE, Line, Marker, Panel, RED};
use std::path::Path;

/// Which fascicle lengths and pennation drive the model: the lab's ultrasound
/// measurements (what a researcher has), or the lab's truth (what only a
/// synthetic lab knows).
#[derive(Clone, Copy)]
enum Inputs {
    Measured,
    True,
}

/// The one-element force of `trial` with p = [F_max (N), l0 (m), v0 (l0/s), α].
fn force(p: &[f64], trial: &SyntheticTrial, inputs: Inputs) -> musculotendon::Result<Vec<f64>> {
    let (fascicle_length, pennation) = match inputs {
        Inputs::Measured => (&trial.measured_fascicle_length, &trial.measured_pennation),
        Inputs::True => (&trial.fascicle_length, &trial.pennation),
    };
    OneElementMuscle::new(
        MuscleParameters::from_fascicle_slack_length(p[0], p[1])?,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(p[2], p[3])?,
    )
    .force_series(&OneElementTrial {
        fascicle_length,
        pennation,
        activation: &trial.activation.total,
        sample_interval: trial.sample_interval,
        boundary: Boundary::Periodic,
    })
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let subject = &TABLE_3_1[0];
    let thesis_fv = HillForceVelocity::<f64>::one_element();
    let mut panels = Vec::new();
    for (muscle, label, published) in
        [(Muscle::MedialGastrocnemius, "MG", 0usize), (Muscle::LateralGastrocnemius, "LG", 1)]
    {
        let lab: Vec<SyntheticTrial> = CHAPTER_3_CONDITIONS
            .iter()
            .map(|c| generate(subject, muscle, c, &LabSettings::default()))
            .collect::<musculotendon::Result<_>>()?;
        let f_max = lab[0].parameters.max_isometric_force();
        let l0 = lab[0].parameters.normalizing_length();
        let trials: Vec<Trial> = lab
            .iter()
            .map(|t| Trial {
                name: format!("{:.0} rpm, {:.0} N·m", t.condition.cadence_rpm, t.condition.crank_torque),
                measured: vec![Measured {
                    name: "tendon force".into(),
                    values: t.force.clone(),
                    weight: 100.0 / f_max, // residuals in % F_max
                    scale: f_max,
                }],
            })
            .collect();
        let thesis = [f_max, l0, thesis_fv.max_velocity(), thesis_fv.curvature()];
        let parameters = [
            Parameter::new("F_max (N)", thesis[0], 0.3 * f_max, 3.0 * f_max)?,
            Parameter::new("l0 (mm)", thesis[1], 0.7 * l0, 1.3 * l0)?,
            Parameter::new("v0 (l0/s)", thesis[2], 1.0, 25.0)?,
            Parameter::new("α", thesis[3], 0.05, 1.0)?,
        ];
        let predict_from = |inputs: Inputs| {
            let lab = &lab;
            move |p: &[f64], k: usize, out: &mut [Vec<f64>]| -> musculotendon::Result<()> {
                out[0] = force(p, &lab[k], inputs)?;
                Ok(())
            }
        };
        let predict = predict_from(Inputs::Measured);
        let settings = CalibrationSettings { starts: 3, ..Default::default() };
        let calibrated = calibrate(&parameters, &[], &trials, &settings, predict)?;
        // The same calibration from the lab's true fascicle lengths and pennation: what
        // the measured inputs' errors move.
        let from_truth = calibrate(&parameters, &[], &trials, &settings, predict_from(Inputs::True))?.fit;
        let at_thesis = score(&thesis, &trials, predict)?;
        let fit = &calibrated.fit;
        println!(
            "\n{label}, subject 1 of Table 3-1 (SYNTHETIC lab): one-element model, 8 conditions fitted together"
        );
        println!("  {:<12} {:>10} {:>18}", "parameter", "thesis", "calibrated ± SE");
        for (j, thesis_value) in thesis.iter().enumerate() {
            let unit = if j == 1 { 1e3 } else { 1.0 };
            println!(
                "  {:<12} {:>10.3} {:>10.3} ± {:<6.3}{}",
                fit.names[j],
                thesis_value * unit,
                fit.values[j] * unit,
                fit.standard_errors[j] * unit,
                if fit.at_bound[j] { " (at a bound)" } else { "" }
            );
        }
        let ratio = |fit: &musculotendon::calibration::Fit| fit.values[0] / thesis[0];
        let inputs_move = (from_truth.values[0] - fit.values[0]).abs() / fit.values[0];
        println!(
            "  Why F_max is {:.0} % of the thesis's (v0 {}): calibrated from the lab's TRUE fascicle lengths and\n  \
             pennation instead of its ultrasound measurements, F_max is {:.0} N ({:.0} %), so the measured inputs'\n  \
             errors move it by {:.0} %. {}",
            100.0 * ratio(fit),
            if fit.at_bound[2] { "at its bound" } else { "within its bounds" },
            from_truth.values[0],
            100.0 * ratio(&from_truth),
            100.0 * inputs_move,
            if inputs_move < 0.1 {
                "The rest is the model's structure: the lab's truth is a two-element muscle (Eq. 3-2) with\n  \
                 force-velocity constants of its own, which the one-element model matches only with a larger\n  \
                 F_max and a faster v0."
            } else {
                "The measured inputs' bias, drift and probe-site error put the fascicle elsewhere on the\n  \
                 force-length curve than the truth, and F_max absorbs it."
            },
        );
        println!(
            "  {} evaluations, {:?}; condition number {:.1e}{}",
            fit.evaluations,
            fit.termination,
            fit.condition_number,
            if fit.identifiable { "" } else { " — not every parameter is identifiable" }
        );
        println!(
            "  {:<18} {:>22} {:>22} {:>22}",
            "condition", "thesis r² (RMSE %)", "calibrated", "Table 3-4 (published)"
        );
        let mut lines = [Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (k, (t, c)) in at_thesis.iter().zip(&calibrated.scores).enumerate() {
            let row = &TABLE_3_4[k];
            let (pub_r2, pub_rmse) =
                if published == 0 { (row.mg[0], row.mg[2]) } else { (row.lg[0], row.lg[2]) };
            println!(
                "  {:<18} {:>14.2} ({:>5.1}) {:>14.2} ({:>5.1}) {:>14.2} ({:>5.1})",
                t.trial,
                t.comparison.r_squared,
                100.0 * t.comparison.normalized_rmse,
                c.comparison.r_squared,
                100.0 * c.comparison.normalized_rmse,
                pub_r2,
                pub_rmse
            );
            let x = k as f64;
            lines[0].push((x, t.comparison.r_squared));
            lines[1].push((x, c.comparison.r_squared));
            lines[2].push((x, pub_r2));
            lines[3].push((x, 100.0 * t.comparison.normalized_rmse));
            lines[4].push((x, 100.0 * c.comparison.normalized_rmse));
            lines[5].push((x, pub_rmse));
        }
        let [r2_thesis, r2_cal, r2_pub, rmse_thesis, rmse_cal, rmse_pub] = lines;
        let conditions: Vec<String> = TABLE_3_4
            .iter()
            .map(|r| format!("{:.0}\n{:.0}", r.condition.cadence_rpm, r.condition.crank_torque))
            .collect();
        let axis = "condition: cadence (r.p.m.) over crank torque (N m)";
        let panel = |what: &str, unit: &str, [thesis, calibrated, published]: [Vec<(f64, f64)>; 3]| {
            Panel::new(
                &format!("{label}: {what} per condition"),
                axis,
                unit,
                vec![
                    Line::points("thesis parameters", thesis, BLUE, Marker::Circle),
                    Line::points("calibrated", calibrated, RED, Marker::Square),
                    Line::points("published (Table 3-4)", published, BLACK, Marker::Diamond).hollow(),
                ],
            )
            .categories(conditions.clone())
        };
        panels.push(panel("r²", "r²", [r2_thesis, r2_cal, r2_pub]));
        panels.push(panel("RMSE", "RMSE (% F_max)", [rmse_thesis, rmse_cal, rmse_pub]));
    }
    std::fs::create_dir_all("figures")?;
    let path = Path::new("figures/calibration.svg");
    plot::panels(
        path,
        "One-element model calibrated to a SYNTHETIC subject vs the thesis's parameters, scored per condition beside Table 3-4's published means",
        2,
        &panels,
    )?;
    println!("\n  wrote {}", path.display());
    Ok(())
}
