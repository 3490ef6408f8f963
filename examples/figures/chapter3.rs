//! Figure 3-2, Table 3-4 / Figure 3-6, Figure 3-8 on the SYNTHETIC lab.

use super::plot::{BLACK_, BLUE_, GREEN_, GREY, Line, ORANGE, Panel, RED_, panels};
use super::{FigureResult, Options, Report, smoothed};
use musculotendon::achilles::slack_length_from_cycling;
use musculotendon::activation::summed_activation_scale;
use musculotendon::prelude::*;
use musculotendon::synthetic::{LabSettings, Muscle, Noise, SyntheticTrial, generate};
use musculotendon::thesis::{
    CHAPTER_3_CONDITIONS, ChapterThreeSubject, PedallingCondition, TABLE_3_1, TABLE_3_4,
};
use musculotendon::validation::Comparison;

/// The "maximum-effort" condition whose activations scale slow + fast to total (3.2.4).
const MAX_EFFORT: PedallingCondition =
    PedallingCondition { cadence_rpm: 140.0, crank_torque: 44.0, power: None };

fn settings(seed: u64) -> LabSettings {
    LabSettings { noise: Noise::thesis_like(), seed, ..LabSettings::default() }
}

/// The ultrasound-based force estimate of a synthetic trial (Eq. 3-11 with the slack at 310°).
fn in_vivo_force(trial: &SyntheticTrial) -> musculotendon::Result<Vec<f64>> {
    let slack =
        slack_length_from_cycling(&trial.crank_angle, &trial.measured_tendon_length, 310f64.to_radians())?;
    let tendon = PiecewiseLinearTendon::with_thesis_toe(slack, trial.tendon.linear_stiffness())?;
    Ok(trial.measured_tendon_length.iter().map(|&l| tendon.force(l)).collect())
}

/// One- and two-element predictions for a trial, with α and v0 of the one-element model given.
fn predictions(
    trial: &SyntheticTrial,
    scale: f64,
    one_element_fv: HillForceVelocity<f64>,
) -> musculotendon::Result<(Vec<f64>, Vec<f64>)> {
    let one = OneElementMuscle::new(
        trial.parameters,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        one_element_fv,
    );
    let f1 = one.force_series(&OneElementTrial {
        fascicle_length: &trial.measured_fascicle_length,
        pennation: &trial.measured_pennation,
        activation: &trial.activation.total,
        sample_interval: trial.sample_interval,
        boundary: Boundary::Periodic,
    })?;
    let slow: Vec<f64> = trial.activation.slow.iter().map(|a| (scale * a).min(1.0)).collect();
    let fast: Vec<f64> = trial.activation.fast.iter().map(|a| (scale * a).min(1.0)).collect();
    let f2 = TwoElementMuscle::thesis(trial.parameters).force_series(&TwoElementTrial {
        fascicle_length: &trial.measured_fascicle_length,
        pennation: &trial.measured_pennation,
        slow_activation: &slow,
        fast_activation: &fast,
        sample_interval: trial.sample_interval,
        boundary: Boundary::Periodic,
    })?;
    Ok((f1, f2))
}

/// The 3.2.4 scale of slow + fast for a subject and muscle, from its maximum-effort trial.
fn activation_scale(subject: &ChapterThreeSubject, muscle: Muscle) -> musculotendon::Result<f64> {
    let reference = generate(subject, muscle, &MAX_EFFORT, &LabSettings::default())?;
    summed_activation_scale(
        &reference.activation.slow,
        &reference.activation.fast,
        &reference.activation.total,
    )
}

/// Figure 3-2: model inputs and outputs for a representative SYNTHETIC subject.
pub fn fig_3_2(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[8];
    let condition = &CHAPTER_3_CONDITIONS[1]; // 80 r.p.m. at 14 N m
    let trial = smoothed(generate(subject, Muscle::MedialGastrocnemius, condition, &settings(9))?)?;
    let scale = activation_scale(subject, Muscle::MedialGastrocnemius)?;
    let (f1, _) = predictions(&trial, scale, HillForceVelocity::one_element())?;
    let estimate = in_vivo_force(&trial)?;
    let f_max = trial.parameters.max_isometric_force();
    let deg = |i: usize| trial.crank_angle[i].to_degrees();
    let series = |v: &[f64], k: f64| v.iter().enumerate().map(|(i, x)| (deg(i), k * x)).collect::<Vec<_>>();
    let file = options.out_dir.join("fig_3_2_model_inputs_outputs.svg");
    panels(
        &file,
        "Figure 3-2: inputs and outputs of the one-element model, MG, 80 r.p.m. at 14 N m - SYNTHETIC subject (synthetic lab, Table 3-1 subject 9)",
        2,
        2,
        &[
            Panel {
                title: "A: fascicle length".into(),
                x_label: "crank angle (°)".into(),
                y_label: "l_f (mm)".into(),
                lines: vec![Line::new("", series(&trial.measured_fascicle_length, 1e3), BLACK_)],
            },
            Panel {
                title: "B: pennation".into(),
                x_label: "crank angle (°)".into(),
                y_label: "β (°)".into(),
                lines: vec![Line::new(
                    "",
                    series(&trial.measured_pennation, 180.0 / std::f64::consts::PI),
                    BLACK_,
                )],
            },
            Panel {
                title: "C: activation".into(),
                x_label: "crank angle (°)".into(),
                y_label: "normalised activation".into(),
                lines: vec![
                    Line::new("total", series(&trial.activation.total, 1.0), BLACK_),
                    Line::new("slow", series(&trial.activation.slow, scale), RED_),
                    Line::new("fast", series(&trial.activation.fast, scale), BLUE_),
                ],
            },
            Panel {
                title: "D: force".into(),
                x_label: "crank angle (°)".into(),
                y_label: "F_m / F_max".into(),
                lines: vec![
                    Line::new("one-element model", series(&f1, 1.0 / f_max), GREY),
                    Line::new("ultrasound-based estimate", series(&estimate, 1.0 / f_max), BLACK_),
                ],
            },
        ],
    )?;
    let c = Comparison::new(&f1, &estimate, f_max)?;
    Ok(Report {
        name: "fig_3_2",
        title: "Model inputs and outputs".into(),
        file,
        lines: vec![format!("one-element vs ultrasound-based estimate: {c}")],
        values: vec![("r_squared".into(), c.r_squared)],
    })
}

/// Mean r² and RMSE (% F_max) over subjects: [r² one, r² two, RMSE one, RMSE two].
fn condition_scores(
    muscle: Muscle,
    condition: &PedallingCondition,
    subjects: &[ChapterThreeSubject],
    scales: &[f64],
    one_fv: HillForceVelocity<f64>,
) -> musculotendon::Result<[f64; 4]> {
    let mut sums = [0.0; 4];
    for (s, (subject, &scale)) in subjects.iter().zip(scales).enumerate() {
        let trial = smoothed(generate(subject, muscle, condition, &settings(100 + s as u64))?)?;
        let estimate = in_vivo_force(&trial)?;
        let (f1, f2) = predictions(&trial, scale, one_fv)?;
        let f_max = trial.parameters.max_isometric_force();
        let (c1, c2) = (Comparison::new(&f1, &estimate, f_max)?, Comparison::new(&f2, &estimate, f_max)?);
        for (acc, v) in sums.iter_mut().zip([
            c1.r_squared,
            c2.r_squared,
            100.0 * c1.normalized_rmse,
            100.0 * c2.normalized_rmse,
        ]) {
            *acc += v / subjects.len() as f64;
        }
    }
    Ok(sums)
}

fn subjects(options: &Options) -> &'static [ChapterThreeSubject] {
    if options.quick { &TABLE_3_1[..3] } else { &TABLE_3_1[..] }
}

fn condition_label(c: &PedallingCondition) -> String {
    format!("{:.0}/{:.0}", c.cadence_rpm, c.crank_torque)
}

/// Table 3-4 / Figure 3-6: one- vs two-element r² and RMSE for LG and MG across the eight conditions (SYNTHETIC).
pub fn table_3_4(options: &Options) -> FigureResult {
    let subjects = subjects(options);
    let mut lines = vec![
        format!("SYNTHETIC lab, {} subjects of Table 3-1, thesis-like noise, fascicle data Fourier-fitted (H = 2); reference = ultrasound-based estimate (Eq. 3-11)", subjects.len()),
        "cadence load |  LG r² one  two | LG RMSE one   two |  MG r² one  two | MG RMSE one   two || thesis LG r² one/two, MG r² one/two".into(),
    ];
    let mut panels_data: Vec<[Vec<(f64, f64)>; 4]> = vec![Default::default(), Default::default()];
    let mut values = Vec::new();
    let mut per_muscle_scales = Vec::new();
    for muscle in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius] {
        per_muscle_scales.push(
            subjects
                .iter()
                .map(|s| activation_scale(s, muscle))
                .collect::<musculotendon::Result<Vec<f64>>>()?,
        );
    }
    for (ci, condition) in CHAPTER_3_CONDITIONS.iter().enumerate() {
        let lg = condition_scores(
            Muscle::LateralGastrocnemius,
            condition,
            subjects,
            &per_muscle_scales[0],
            HillForceVelocity::one_element(),
        )?;
        let mg = condition_scores(
            Muscle::MedialGastrocnemius,
            condition,
            subjects,
            &per_muscle_scales[1],
            HillForceVelocity::one_element(),
        )?;
        let thesis = &TABLE_3_4[ci];
        lines.push(format!(
            "{:>7} {:>4} |  {:>9.2} {:>4.2} | {:>11.2} {:>5.2} |  {:>9.2} {:>4.2} | {:>11.2} {:>5.2} || {:.2}/{:.2}, {:.2}/{:.2}",
            condition.cadence_rpm, condition.crank_torque, lg[0], lg[1], lg[2], lg[3], mg[0], mg[1], mg[2], mg[3], thesis.lg[0], thesis.lg[1], thesis.mg[0], thesis.mg[1]
        ));
        for (m, scores) in [lg, mg].iter().enumerate() {
            for k in 0..4 {
                panels_data[m][k].push((ci as f64, scores[k]));
            }
        }
        values.push((format!("mg_r2_one_{ci}"), mg[0]));
    }
    let file = options.out_dir.join("table_3_4_fig_3_6_one_vs_two_element.svg");
    let conditions: Vec<String> = CHAPTER_3_CONDITIONS.iter().map(condition_label).collect();
    let x_label = format!("condition ({})", conditions.join(", "));
    let make = |title: &str, m: usize, k: usize, y: &str| Panel {
        title: title.into(),
        x_label: x_label.clone(),
        y_label: y.into(),
        lines: vec![
            Line::new("one-element", panels_data[m][k].clone(), GREY),
            Line::new("two-element", panels_data[m][k + 1].clone(), BLACK_),
        ],
    };
    panels(
        &file,
        "Table 3-4 / Figure 3-6: one- vs two-element models against ultrasound-based force, by condition - SYNTHETIC lab",
        2,
        2,
        &[
            make("LG r²", 0, 0, "r²"),
            make("LG RMSE", 0, 2, "RMSE (% F_max)"),
            make("MG r²", 1, 0, "r²"),
            make("MG RMSE", 1, 2, "RMSE (% F_max)"),
        ],
    )?;
    Ok(Report { name: "table_3_4", title: "One- vs two-element models".into(), file, lines, values })
}

/// Figure 3-8: sensitivity of the one-element model's r² and RMSE to α and v0 (SYNTHETIC).
pub fn fig_3_8(options: &Options) -> FigureResult {
    let subjects = subjects(options);
    let alphas = [(0.155, RED_), (0.235, BLACK_), (0.315, BLUE_)];
    let v0s = [(5.0, ORANGE), (7.5, BLACK_), (10.0, GREEN_)];
    let mut lines = vec![format!(
        "SYNTHETIC lab, {} subjects; one-element model, mean r² (RMSE % F_max) per condition",
        subjects.len()
    )];
    let mut plots: Vec<Panel> = Vec::new();
    let mut values = Vec::new();
    for muscle in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius] {
        let scales = vec![1.0; subjects.len()];
        let name = if muscle == Muscle::LateralGastrocnemius { "LG" } else { "MG" };
        for (param, set) in [("α", &alphas[..]), ("v0", &v0s[..])] {
            let mut panel_lines = Vec::new();
            for &(value, colour) in set {
                let fv = if param == "α" {
                    HillForceVelocity::new(7.5, value)?
                } else {
                    HillForceVelocity::new(value, 0.235)?
                };
                let mut pts = Vec::new();
                let mut text = format!("{name} {param} = {value}:");
                let mut mean_r2 = 0.0;
                for (ci, condition) in CHAPTER_3_CONDITIONS.iter().enumerate() {
                    let s = condition_scores(muscle, condition, subjects, &scales, fv)?;
                    pts.push((ci as f64, s[0]));
                    text.push_str(&format!(" {:.2} ({:.1})", s[0], s[2]));
                    mean_r2 += s[0] / CHAPTER_3_CONDITIONS.len() as f64;
                }
                values.push((format!("{name}_{param}_{value}_mean_r2"), mean_r2));
                lines.push(text);
                panel_lines.push(Line::new(&format!("{param} = {value}"), pts, colour));
            }
            plots.push(Panel {
                title: format!("{name}: r² vs {param}"),
                x_label: "condition (Table 3-4 order)".into(),
                y_label: "r²".into(),
                lines: panel_lines,
            });
        }
    }
    let file = options.out_dir.join("fig_3_8_force_velocity_sensitivity.svg");
    panels(
        &file,
        "Figure 3-8: sensitivity of one-element r² to force-velocity curvature α and v0 - SYNTHETIC lab",
        2,
        2,
        &plots,
    )?;
    Ok(Report { name: "fig_3_8", title: "Force-velocity sensitivity".into(), file, lines, values })
}
