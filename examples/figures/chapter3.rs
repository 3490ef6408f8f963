//! Figure 3-2, Table 3-4 / Figure 3-6, Figure 3-8 on the SYNTHETIC lab.

use super::plot::{BLACK, BLUE, GREEN, GREY, Line, Marker, ORANGE, Panel, RED, panels};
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

/// The tendon a force estimate uses: the slack at 310° of the tracked tendon length (2.2.5)
/// and the measured (Table 3-1) stiffness.
pub(super) fn in_vivo_tendon(trial: &SyntheticTrial) -> musculotendon::Result<PiecewiseLinearTendon<f64>> {
    let slack =
        slack_length_from_cycling(&trial.crank_angle, &trial.measured_tendon_length, 310f64.to_radians())?;
    PiecewiseLinearTendon::with_thesis_toe(slack, trial.measured_tendon_stiffness)
}

/// The ultrasound-based force estimate of a synthetic trial (Eq. 3-11 with the slack at 310°).
pub(super) fn in_vivo_force(trial: &SyntheticTrial) -> musculotendon::Result<Vec<f64>> {
    let tendon = in_vivo_tendon(trial)?;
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
        activation: &trial.measured_activation.total,
        sample_interval: trial.sample_interval,
        boundary: Boundary::Periodic,
    })?;
    let slow: Vec<f64> = trial.measured_activation.slow.iter().map(|a| (scale * a).min(1.0)).collect();
    let fast: Vec<f64> = trial.measured_activation.fast.iter().map(|a| (scale * a).min(1.0)).collect();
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
    let trial = smoothed(generate(subject, Muscle::MedialGastrocnemius, condition, &settings(4))?)?;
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
        &[
            Panel::new(
                "A: fascicle length",
                "crank angle (°)",
                "fascicle length l_f (mm)",
                vec![Line::new("", series(&trial.measured_fascicle_length, 1e3), BLACK)],
            )
            .crank_angle(),
            Panel::new(
                "B: pennation",
                "crank angle (°)",
                "pennation β (°)",
                vec![Line::new("", series(&trial.measured_pennation, 180.0 / std::f64::consts::PI), BLACK)],
            )
            .crank_angle(),
            Panel::new(
                "C: activation",
                "crank angle (°)",
                "normalised activation (0–1)",
                vec![
                    Line::new("total", series(&trial.measured_activation.total, 1.0), BLACK),
                    Line::new("slow", series(&trial.measured_activation.slow, scale), RED).dashed(),
                    Line::new("fast", series(&trial.measured_activation.fast, scale), BLUE).dotted(),
                ],
            )
            .crank_angle(),
            Panel::new(
                "D: force",
                "crank angle (°)",
                "force F_m / F_max",
                vec![
                    Line::new("ultrasound-based estimate", series(&estimate, 1.0 / f_max), GREY),
                    Line::new("one-element model", series(&f1, 1.0 / f_max), RED),
                ],
            )
            .crank_angle(),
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

/// Mean and standard error over subjects of r² and RMSE (% F_max): [r² one, r² two, RMSE one, RMSE two].
fn condition_scores(
    muscle: Muscle,
    condition: &PedallingCondition,
    subjects: &[ChapterThreeSubject],
    scales: &[f64],
    one_fv: HillForceVelocity<f64>,
) -> musculotendon::Result<([f64; 4], [f64; 4])> {
    let mut samples: [Vec<f64>; 4] = Default::default();
    for (s, (subject, &scale)) in subjects.iter().zip(scales).enumerate() {
        let trial = smoothed(generate(subject, muscle, condition, &settings(100 + s as u64))?)?;
        let estimate = in_vivo_force(&trial)?;
        let (f1, f2) = predictions(&trial, scale, one_fv)?;
        let f_max = trial.parameters.max_isometric_force();
        let (c1, c2) = (Comparison::new(&f1, &estimate, f_max)?, Comparison::new(&f2, &estimate, f_max)?);
        for (acc, v) in samples.iter_mut().zip([
            c1.r_squared,
            c2.r_squared,
            100.0 * c1.normalized_rmse,
            100.0 * c2.normalized_rmse,
        ]) {
            acc.push(v);
        }
    }
    let mut means = [0.0; 4];
    let mut errors = [0.0; 4];
    for (k, values) in samples.iter().enumerate() {
        (means[k], errors[k]) = super::mean_se(values)?;
    }
    Ok((means, errors))
}

fn subjects(options: &Options) -> &'static [ChapterThreeSubject] {
    if options.quick { &TABLE_3_1[..3] } else { &TABLE_3_1[..] }
}

/// A condition as a two-line category: cadence over crank torque.
pub(super) fn condition_label(c: &PedallingCondition) -> String {
    format!("{:.0}\n{:.0}", c.cadence_rpm, c.crank_torque)
}

pub(super) const CONDITION_AXIS: &str = "condition: cadence (r.p.m.) over crank torque (N m)";

/// Table 3-4 / Figure 3-6: one- vs two-element r² and RMSE for LG and MG across the eight conditions
/// (SYNTHETIC), with the table's published means.
pub fn table_3_4(options: &Options) -> FigureResult {
    let subjects = subjects(options);
    let mut lines = vec![
        format!("SYNTHETIC lab, {} subjects of Table 3-1, thesis-like noise, fascicle data Fourier-fitted (H = 2); reference = ultrasound-based estimate (Eq. 3-11)", subjects.len()),
        "cadence load |  LG r² one  two | LG RMSE one   two |  MG r² one  two | MG RMSE one   two || thesis LG r² one/two, MG r² one/two".into(),
    ];
    // [muscle][score] → (means, standard errors) per condition.
    let mut means: [[Vec<(f64, f64)>; 4]; 2] = Default::default();
    let mut errors: [[Vec<f64>; 4]; 2] = Default::default();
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
        let (lg, lg_se) = condition_scores(
            Muscle::LateralGastrocnemius,
            condition,
            subjects,
            &per_muscle_scales[0],
            HillForceVelocity::one_element(),
        )?;
        let (mg, mg_se) = condition_scores(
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
        for (m, (scores, se)) in [(lg, lg_se), (mg, mg_se)].iter().enumerate() {
            for k in 0..4 {
                means[m][k].push((ci as f64, scores[k]));
                errors[m][k].push(se[k]);
            }
        }
        for (muscle, scores) in [("lg", lg), ("mg", mg)] {
            for (k, score) in ["r2_one", "r2_two", "rmse_one", "rmse_two"].iter().enumerate() {
                values.push((format!("{muscle}_{score}_{ci}"), scores[k]));
            }
        }
    }
    let file = options.out_dir.join("table_3_4_fig_3_6_one_vs_two_element.svg");
    let conditions: Vec<String> = CHAPTER_3_CONDITIONS.iter().map(condition_label).collect();
    let published = |m: usize, k: usize| -> Vec<(f64, f64)> {
        TABLE_3_4
            .iter()
            .enumerate()
            .map(|(ci, row)| (ci as f64, if m == 0 { row.lg[k] } else { row.mg[k] }))
            .collect()
    };
    let make = |title: &str, m: usize, k: usize, y: &str| {
        Panel::new(
            title,
            CONDITION_AXIS,
            y,
            vec![
                Line::points("one-element ± SE", means[m][k].clone(), GREY, Marker::Circle)
                    .errors(errors[m][k].clone()),
                Line::points("two-element ± SE", means[m][k + 1].clone(), BLACK, Marker::Square)
                    .errors(errors[m][k + 1].clone()),
                Line::points("Table 3-4, one-element", published(m, k), BLUE, Marker::Circle).hollow(),
                Line::points("Table 3-4, two-element", published(m, k + 1), BLUE, Marker::Square).hollow(),
            ],
        )
        .categories(conditions.clone())
    };
    panels(
        &file,
        "Table 3-4 / Figure 3-6: one- vs two-element models against the ultrasound-based force, by pedalling condition - SYNTHETIC lab (filled: the crate, mean ± SE over subjects; hollow: the thesis's published means)",
        2,
        &[
            make("A: LG r²", 0, 0, "r²"),
            make("B: LG RMSE", 0, 2, "RMSE (% F_max)"),
            make("C: MG r²", 1, 0, "r²"),
            make("D: MG RMSE", 1, 2, "RMSE (% F_max)"),
        ],
    )?;
    Ok(Report { name: "table_3_4", title: "One- vs two-element models".into(), file, lines, values })
}

/// Figure 3-8: sensitivity of the one-element model's r² to α and v0 (SYNTHETIC), mean ± SE over subjects.
pub fn fig_3_8(options: &Options) -> FigureResult {
    let subjects = subjects(options);
    let alphas =
        [(0.155, RED, Marker::Triangle), (0.235, BLACK, Marker::Circle), (0.315, BLUE, Marker::Square)];
    let v0s = [(5.0, ORANGE, Marker::Triangle), (7.5, BLACK, Marker::Circle), (10.0, GREEN, Marker::Square)];
    let mut lines = vec![format!(
        "SYNTHETIC lab, {} subjects; one-element model, mean r² (RMSE % F_max) per condition",
        subjects.len()
    )];
    let mut plots: Vec<Panel> = Vec::new();
    let mut values = Vec::new();
    let conditions: Vec<String> = CHAPTER_3_CONDITIONS.iter().map(condition_label).collect();
    for (letter, (param, set)) in ["A", "B"].iter().zip([("α", &alphas[..]), ("v0", &v0s[..])]) {
        for muscle in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius] {
            let scales = vec![1.0; subjects.len()];
            let name = if muscle == Muscle::LateralGastrocnemius { "LG" } else { "MG" };
            let mut panel_lines = Vec::new();
            for &(value, colour, marker) in set {
                let fv = if param == "α" {
                    HillForceVelocity::new(7.5, value)?
                } else {
                    HillForceVelocity::new(value, 0.235)?
                };
                let mut pts = Vec::new();
                let mut se = Vec::new();
                let mut text = format!("{name} {param} = {value}:");
                let mut mean_r2 = 0.0;
                for (ci, condition) in CHAPTER_3_CONDITIONS.iter().enumerate() {
                    let (s, e) = condition_scores(muscle, condition, subjects, &scales, fv)?;
                    pts.push((ci as f64, s[0]));
                    se.push(e[0]);
                    text.push_str(&format!(" {:.2} ({:.1})", s[0], s[2]));
                    mean_r2 += s[0] / CHAPTER_3_CONDITIONS.len() as f64;
                }
                values.push((format!("{name}_{param}_{value}_mean_r2"), mean_r2));
                lines.push(text);
                let unit = if param == "v0" { " l0/s" } else { "" };
                panel_lines
                    .push(Line::points(&format!("{param} = {value}{unit}"), pts, colour, marker).errors(se));
            }
            plots.push(
                Panel::new(&format!("{letter}: {name}, r² vs {param}"), CONDITION_AXIS, "r²", panel_lines)
                    .categories(conditions.clone()),
            );
        }
    }
    let file = options.out_dir.join("fig_3_8_force_velocity_sensitivity.svg");
    panels(
        &file,
        "Figure 3-8: sensitivity of the one-element model's r² to the force-velocity curvature α (A) and maximum intrinsic speed v0 (B), mean ± SE over subjects - SYNTHETIC lab",
        2,
        &plots,
    )?;
    Ok(Report { name: "fig_3_8", title: "Force-velocity sensitivity".into(), file, lines, values })
}

/// The conditions of Figures 3-5 (60/44, 80/44, 100/26, 140/13) and 3-7 (60/44, 140/13),
/// as indices into `CHAPTER_3_CONDITIONS`.
const FIGURE_3_5_CONDITIONS: [usize; 4] = [0, 4, 5, 7];

/// Figure 3-5: LG and MG force profiles at four conditions for one representative
/// SYNTHETIC subject: the ultrasound-based estimate and the one-element model.
pub fn fig_3_5(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[8];
    let mut cells = Vec::new();
    let mut lines = vec![
        "SYNTHETIC subject (Table 3-1 subject 9); one-element model vs ultrasound-based estimate".to_string(),
    ];
    let mut values = Vec::new();
    for (m, muscle) in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius].into_iter().enumerate() {
        let scale = activation_scale(subject, muscle)?;
        let name = if m == 0 { "LG" } else { "MG" };
        for (k, &ci) in FIGURE_3_5_CONDITIONS.iter().enumerate() {
            let condition = &CHAPTER_3_CONDITIONS[ci];
            let trial = smoothed(generate(subject, muscle, condition, &settings(4))?)?;
            let (f1, _) = predictions(&trial, scale, HillForceVelocity::one_element())?;
            let estimate = in_vivo_force(&trial)?;
            let f_max = trial.parameters.max_isometric_force();
            let series = |v: &[f64]| -> Vec<(f64, f64)> {
                v.iter().enumerate().map(|(i, f)| (trial.crank_angle[i].to_degrees(), f / f_max)).collect()
            };
            let c = Comparison::new(&f1, &estimate, f_max)?;
            lines.push(format!(
                "{name} {:.0} r.p.m. {:.0} N m: r² {:.2}, RMSE {:.1} % F_max, peak difference {:+.1} % F_max",
                condition.cadence_rpm,
                condition.crank_torque,
                c.r_squared,
                100.0 * c.normalized_rmse,
                100.0 * c.peak_difference / f_max
            ));
            values.push((format!("{}_r2_{ci}", name.to_lowercase()), c.r_squared));
            cells.push(
                Panel::new(
                    &format!(
                        "{}: {name}, {:.0} r.p.m. at {:.0} N m",
                        ["A", "B", "C", "D"][k],
                        condition.cadence_rpm,
                        condition.crank_torque
                    ),
                    "crank angle (°)",
                    "force F_m / F_max",
                    vec![
                        Line::new("ultrasound-based estimate", series(&estimate), BLACK),
                        Line::new("one-element model", series(&f1), GREY).dashed(),
                    ],
                )
                .crank_angle(),
            );
        }
    }
    let file = options.out_dir.join("fig_3_5_force_profiles.svg");
    panels(
        &file,
        "Figure 3-5: LG (top) and MG (bottom) force profiles at four pedalling conditions - SYNTHETIC subject (synthetic lab, Table 3-1 subject 9)",
        4,
        &cells,
    )?;
    Ok(Report { name: "fig_3_5", title: "Force profiles".into(), file, lines, values })
}

/// Figure 3-7: raw EMG and the EMG-derived total, slow and fast activations of a
/// representative SYNTHETIC subject at 60 r.p.m./44 N m and 140 r.p.m./13 N m, and the
/// mean activations over subjects at every condition (the recruitment trends of 3.3).
pub fn fig_3_7(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[8];
    let mut cells = Vec::new();
    for muscle in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius] {
        let name = if muscle == Muscle::LateralGastrocnemius { "LG" } else { "MG" };
        for ci in [0, 7] {
            let condition = &CHAPTER_3_CONDITIONS[ci];
            let trial = generate(subject, muscle, condition, &settings(4))?;
            let rate = 2000.0;
            let emg = musculotendon::synthetic::emg_trace(&trial, rate, 1, 11, false)?;
            let period = trial.sample_interval * trial.crank_angle.len() as f64;
            let raw: Vec<(f64, f64)> =
                emg.iter().enumerate().map(|(i, v)| (360.0 * (i as f64 / rate) / period, 1e3 * v)).collect();
            let deg = |i: usize| trial.crank_angle[i].to_degrees();
            let series = |v: &[f64]| v.iter().enumerate().map(|(i, a)| (deg(i), *a)).collect::<Vec<_>>();
            let title =
                format!("{name}, {:.0} r.p.m. at {:.0} N m", condition.cadence_rpm, condition.crank_torque);
            cells.push(
                Panel::new(
                    &format!("raw EMG: {title}"),
                    "crank angle (°)",
                    "EMG (mV)",
                    vec![Line::new("", raw, GREY)],
                )
                .crank_angle(),
            );
            cells.push(
                Panel::new(
                    &format!("activation: {title}"),
                    "crank angle (°)",
                    "activation (0–1)",
                    vec![
                        Line::new("total", series(&trial.measured_activation.total), BLACK),
                        Line::new("slow", series(&trial.measured_activation.slow), RED).dashed(),
                        Line::new("fast", series(&trial.measured_activation.fast), BLUE).dotted(),
                    ],
                )
                .crank_angle()
                .y_range(0.0, 0.8),
            );
        }
    }
    // The trends: mean EMG-derived activation over the cycle and over subjects.
    let subjects = subjects(options);
    let mut lines = vec![format!(
        "mean EMG-derived activation over the cycle, {} SYNTHETIC subjects: slow / fast / total",
        subjects.len()
    )];
    let mut values = Vec::new();
    for muscle in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius] {
        let name = if muscle == Muscle::LateralGastrocnemius { "lg" } else { "mg" };
        for (ci, condition) in CHAPTER_3_CONDITIONS.iter().enumerate() {
            let mut sums = [0.0; 3];
            for (s, subject) in subjects.iter().enumerate() {
                let t = generate(subject, muscle, condition, &settings(100 + s as u64))?;
                let a = &t.measured_activation;
                for (sum, series) in sums.iter_mut().zip([&a.slow, &a.fast, &a.total]) {
                    *sum += series.iter().sum::<f64>() / series.len() as f64 / subjects.len() as f64;
                }
            }
            lines.push(format!(
                "{} {:>3.0} r.p.m. {:>2.0} N m: {:.3} / {:.3} / {:.3}",
                name.to_uppercase(),
                condition.cadence_rpm,
                condition.crank_torque,
                sums[0],
                sums[1],
                sums[2]
            ));
            for (what, v) in ["slow", "fast", "total"].iter().zip(sums) {
                values.push((format!("{name}_{what}_{ci}"), v));
            }
        }
    }
    let file = options.out_dir.join("fig_3_7_recruitment.svg");
    panels(
        &file,
        "Figure 3-7: raw EMG and EMG-derived total, slow and fast activation, LG and MG at 60 r.p.m./44 N m and 140 r.p.m./13 N m - SYNTHETIC subject (synthetic lab, Table 3-1 subject 9)",
        4,
        &cells,
    )?;
    Ok(Report { name: "fig_3_7", title: "Recruitment of slow and fast fibres".into(), file, lines, values })
}

/// Figure 3-4: the LG's and MG's optimised wavelets. Thick: the wavelets of Table 3-2
/// (exact) and those the crate's 3.2.4 pipeline fits (PCA of the intensity spectra of
/// SYNTHETIC EMG, extreme spectra, Eq. 3-9); thin: the reconstructed extreme spectra.
pub fn fig_3_4(options: &Options) -> FigureResult {
    use musculotendon::emg::{
        IntensityAnalysis, OptimizedWavelets, extreme_spectra, fit_wavelet, principal_components,
    };
    let rate = 2000.0;
    let mut cells = Vec::new();
    let mut lines = vec![
        "f_c (Hz) / scale of the low and high wavelets: fitted to SYNTHETIC EMG, and Table 3-2".to_string(),
    ];
    let subjects = if options.quick { &TABLE_3_1[..2] } else { &TABLE_3_1[..6] };
    for (m, muscle) in [Muscle::LateralGastrocnemius, Muscle::MedialGastrocnemius].into_iter().enumerate() {
        let mut analysis = IntensityAnalysis::von_tscharner(rate)?;
        let frequencies: Vec<f64> = analysis.wavelets().iter().map(|w| w.centre_frequency()).collect();
        let mut spectra = Vec::new();
        for (s, subject) in subjects.iter().enumerate() {
            for condition in &CHAPTER_3_CONDITIONS {
                let trial = generate(subject, muscle, condition, &settings(300 + s as u64))?;
                let emg = musculotendon::synthetic::emg_trace(&trial, rate, 2, 17 + s as u64, false)?;
                let intensities = analysis.analyze(&emg)?;
                let total = intensities.total();
                let peak = total.iter().cloned().fold(0.0, f64::max);
                // The active part of the cycle, every 20th sample, each spectrum normalised to unit sum.
                for i in (0..intensities.len()).step_by(20).filter(|&i| total[i] > 0.2 * peak) {
                    if let Some(spectrum) = intensities.spectrum_at(i) {
                        let sum: f64 = spectrum.iter().sum();
                        spectra.push(spectrum.iter().map(|v| v / sum).collect::<Vec<f64>>());
                    }
                }
            }
        }
        let pcs = principal_components(&spectra)?;
        let (low, high) = extreme_spectra(&pcs, &frequencies)?;
        let (fit_low, fit_high) = (fit_wavelet(&frequencies, &low)?, fit_wavelet(&frequencies, &high)?);
        let published = if m == 0 {
            OptimizedWavelets::lateral_gastrocnemius()
        } else {
            OptimizedWavelets::medial_gastrocnemius()
        };
        let name = if m == 0 { "LG" } else { "MG" };
        lines.push(format!(
            "{name}: low {:.1} / {:.3} (Table 3-2 {:.2} / {:.3}); high {:.1} / {:.3} (Table 3-2 {:.2} / {:.3}); {} spectra",
            fit_low.wavelet.centre_frequency(),
            fit_low.wavelet.scale(),
            published.low.centre_frequency(),
            published.low.scale(),
            fit_high.wavelet.centre_frequency(),
            fit_high.wavelet.scale(),
            published.high.centre_frequency(),
            published.high.scale(),
            spectra.len()
        ));
        let grid: Vec<f64> = (0..=200).map(|k| 10.0 + 2.2 * k as f64).collect();
        let unit = |v: &[f64]| {
            let peak = v.iter().cloned().fold(f64::MIN_POSITIVE, f64::max);
            frequencies.iter().zip(v).map(|(f, x)| (*f, x / peak)).collect::<Vec<_>>()
        };
        let response = |w: &musculotendon::emg::Wavelet<f64>| {
            grid.iter().map(|&f| (f, w.response(f))).collect::<Vec<_>>()
        };
        cells.push(
            Panel::new(
                &format!("{}: {name}", ["A", "B"][m]),
                "frequency (Hz)",
                "intensity (normalised)",
                vec![
                    Line::new("low, reconstructed", unit(&low), RED).dotted(),
                    Line::new("high, reconstructed", unit(&high), BLUE).dotted(),
                    Line::new("low, fitted", response(&fit_low.wavelet), RED),
                    Line::new("high, fitted", response(&fit_high.wavelet), BLUE),
                    Line::new("low, Table 3-2", response(&published.low), RED).dashed(),
                    Line::new("high, Table 3-2", response(&published.high), BLUE).dashed(),
                ],
            )
            .x_range(0.0, 450.0),
        );
    }
    let file = options.out_dir.join("fig_3_4_optimised_wavelets.svg");
    panels(
        &file,
        "Figure 3-4: optimised low- (red) and high-frequency (blue) wavelets of the LG (A) and MG (B): Table 3-2's (dashed, exact) and those fitted to SYNTHETIC EMG (solid) with its reconstructed extreme spectra (dotted)",
        2,
        &cells,
    )?;
    Ok(Report { name: "fig_3_4", title: "Optimised wavelets".into(), file, lines, values: Vec::new() })
}
