//! Figure 4-7, Figure 4-9 (and 4-8) on the SYNTHETIC lab; Table 4-1 (exact).

use super::plot::{
    BLACK_, BLUE_, GREEN_, GREY, HeatMap, Line, ORANGE, PURPLE, Panel, RED_, heat_maps, panels,
};
use super::{FigureResult, Options, Report, smoothed};
use musculotendon::geometry::{
    ConstantArea, ConstantThickness, ConstantVolume, Geometry, GeometryTrial, MeasuredTrial, SolverSettings,
    shape_change, solve_trial, sweep,
};
use musculotendon::muscle::ThesisOneElementMuscle;
use musculotendon::prelude::*;
use musculotendon::synthetic::{LabSettings, Muscle, Noise, SyntheticTrial, generate};
use musculotendon::thesis::{CHAPTER_4_CONDITIONS, PedallingCondition, TABLE_3_1, TABLE_4_1};
use musculotendon::validation::{r_squared, rmse};

fn lab(seed: u64) -> LabSettings {
    LabSettings { noise: Noise::thesis_like(), seed, ..LabSettings::default() }
}

fn geometry_trial(trial: &SyntheticTrial) -> musculotendon::Result<GeometryTrial<'_, f64>> {
    // The initial state as measured at 270° (with its noise, as in the thesis).
    trial.geometry_trial()
}

/// Figure 4-7: 1D, 2D and 3D predictions of pennation and fascicle length over a cycle (SYNTHETIC).
pub fn fig_4_7(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[0];
    let conditions = [CHAPTER_4_CONDITIONS[0], CHAPTER_4_CONDITIONS[3], CHAPTER_4_CONDITIONS[8]];
    let models: Vec<(&str, Box<dyn Geometry<f64>>, plotters::style::RGBColor)> = vec![
        ("1D", Box::new(ConstantThickness), RED_),
        ("2D C 0.05", Box::new(ConstantArea::new(0.05)?), ORANGE),
        ("2D C 0.10", Box::new(ConstantArea::new(0.10)?), GREEN_),
        ("3D C 0.05 n 0.25", Box::new(ConstantVolume::new(0.05, 0.25)?), BLUE_),
        ("3D C 0.10 n 0.50", Box::new(ConstantVolume::new(0.10, 0.5)?), PURPLE),
        ("3D C 0.10 n 0.05", Box::new(ConstantVolume::new(0.10, 0.05)?), GREY),
    ];
    let mut pennation_panels = Vec::new();
    let mut length_panels = Vec::new();
    let mut lines = vec!["SYNTHETIC lab, MG of Table 3-1 subject 1; r² (RMSE) against the measured series (Fourier-fitted, H = 2)".to_string()];
    let mut values = Vec::new();
    for (ci, condition) in conditions.iter().enumerate() {
        let trial =
            smoothed(generate(subject, Muscle::MedialGastrocnemius, condition, &lab(40 + ci as u64))?)?;
        let muscle = OneElementMuscle::thesis(trial.parameters);
        let deg = |i: usize| trial.crank_angle[i].to_degrees();
        let mut beta_lines = vec![
            Line::new(
                "measured",
                trial.measured_pennation.iter().enumerate().map(|(i, b)| (deg(i), b.to_degrees())).collect(),
                BLACK_,
            )
            .dashed(),
        ];
        let mut length_lines = vec![
            Line::new(
                "measured",
                trial.measured_fascicle_length.iter().enumerate().map(|(i, l)| (deg(i), 1e3 * l)).collect(),
                BLACK_,
            )
            .dashed(),
        ];
        for (name, model, colour) in &models {
            let out =
                solve_trial(model.as_ref(), &muscle, &geometry_trial(&trial)?, &SolverSettings::default())?;
            let (r2b, eb) = (
                r_squared(&out.pennation, &trial.measured_pennation)?,
                rmse(&out.pennation, &trial.measured_pennation)?.to_degrees(),
            );
            let (r2l, el) = (
                r_squared(&out.fascicle_length, &trial.measured_fascicle_length)?,
                100.0 * rmse(&out.fascicle_length, &trial.measured_fascicle_length)?
                    / trial.parameters.normalizing_length(),
            );
            lines.push(format!(
                "{:.0} r.p.m. {:.0} N m, {name:<17}: β {:.2} ({:.2}°), l_f {:.2} ({:.2} % l0)",
                condition.cadence_rpm, condition.crank_torque, r2b, eb, r2l, el
            ));
            if ci == 0 {
                values.push((format!("r2_pennation_{}", name.replace(' ', "_")), r2b));
            }
            beta_lines.push(Line::new(
                name,
                out.pennation.iter().enumerate().map(|(i, b)| (deg(i), b.to_degrees())).collect(),
                *colour,
            ));
            length_lines.push(Line::new(
                name,
                out.fascicle_length.iter().enumerate().map(|(i, l)| (deg(i), 1e3 * l)).collect(),
                *colour,
            ));
        }
        let label = format!("{:.0} r.p.m. at {:.0} N m", condition.cadence_rpm, condition.crank_torque);
        pennation_panels.push(Panel {
            title: format!("pennation, {label}"),
            x_label: "crank angle (°)".into(),
            y_label: "β (°)".into(),
            lines: beta_lines,
        });
        length_panels.push(Panel {
            title: format!("fascicle length, {label}"),
            x_label: "crank angle (°)".into(),
            y_label: "l_f (mm)".into(),
            lines: length_lines,
        });
    }
    pennation_panels.extend(length_panels);
    let file = options.out_dir.join("fig_4_7_geometric_models.svg");
    panels(
        &file,
        "Figure 4-7: measured vs 1D, 2D and 3D predicted pennation and fascicle length - SYNTHETIC lab (truth: 3D, C_apo 0.06, n 0.3)",
        2,
        3,
        &pennation_panels,
    )?;
    Ok(Report { name: "fig_4_7", title: "Geometric model predictions".into(), file, lines, values })
}

/// Figure 4-9 (and 4-8): contours over C_apo × n of r², RMSE and gearing difference (SYNTHETIC).
pub fn fig_4_9(options: &Options) -> FigureResult {
    let (subjects, conditions): (usize, &[PedallingCondition]) =
        if options.quick { (2, &CHAPTER_4_CONDITIONS[..2]) } else { (10, &CHAPTER_4_CONDITIONS[..]) };
    let compliances: Vec<f64> =
        if options.quick { vec![0.0, 0.05, 0.1, 0.15] } else { (0..16).map(|i| 0.01 * i as f64).collect() };
    let shapes: Vec<f64> = if options.quick {
        vec![-0.2, 0.2, 0.6, 0.9]
    } else {
        (0..13).map(|i| (i as f64 - 2.0) / 10.0).collect()
    };
    let mut trials_data = Vec::new();
    for (s, subject) in TABLE_3_1.iter().take(subjects).enumerate() {
        for (ci, condition) in conditions.iter().enumerate() {
            trials_data.push(smoothed(generate(
                subject,
                Muscle::MedialGastrocnemius,
                condition,
                &lab(1000 + (s * 20 + ci) as u64),
            )?)?);
        }
    }
    let muscles: Vec<ThesisOneElementMuscle<f64>> =
        trials_data.iter().map(|t| OneElementMuscle::thesis(t.parameters)).collect();
    let trials: Vec<MeasuredTrial<'_, f64, ThesisOneElementMuscle<f64>>> = trials_data
        .iter()
        .zip(&muscles)
        .map(|(t, m)| {
            Ok(MeasuredTrial {
                muscle: m,
                trial: geometry_trial(t)?,
                fascicle_length: &t.measured_fascicle_length,
                pennation: &t.measured_pennation,
            })
        })
        .collect::<musculotendon::Result<_>>()?;
    let result = sweep(&compliances, &shapes, &trials, &SolverSettings::default())?;
    let grid = |f: fn(&musculotendon::geometry::TrialScore<f64>) -> f64| -> Vec<Vec<f64>> {
        (0..compliances.len())
            .map(|i| (0..shapes.len()).map(|j| result.at(i, j).map_or(f64::NAN, |p| f(&p.mean))).collect())
            .collect()
    };
    let map = |title: &str, values: Vec<Vec<f64>>| HeatMap {
        title: title.into(),
        x_label: "aponeurosis compliance C_apo".into(),
        y_label: "shape factor n".into(),
        xs: compliances.clone(),
        ys: shapes.clone(),
        values,
    };
    let file = options.out_dir.join("fig_4_9_sweep.svg");
    heat_maps(
        &file,
        &format!(
            "Figure 4-9: mean over {} SYNTHETIC MG trials (truth: C_apo 0.06, n 0.3) of fit quality over C_apo × n",
            trials.len()
        ),
        2,
        3,
        &[
            map("A: r² pennation", grid(|s| s.pennation_r_squared)),
            map("B: RMSE pennation (°)", grid(|s| s.pennation_rmse.to_degrees())),
            map("C: r² fascicle length", grid(|s| s.fascicle_length_r_squared)),
            map("D: RMSE fascicle length (% l0)", grid(|s| 100.0 * s.fascicle_length_rmse)),
            map("E: gearing difference (measured - predicted)", grid(|s| s.gearing_difference)),
        ],
    )?;
    // Best grid point by pennation RMSE; and Figure 4-8's three models.
    let best = result
        .points
        .iter()
        .min_by(|a, b| a.mean.pennation_rmse.total_cmp(&b.mean.pennation_rmse))
        .map(|p| (p.compliance, p.shape_factor));
    let mut lines = vec![format!("{} trials × {} grid points", trials.len(), result.points.len())];
    if let Some((c, n)) = best {
        lines.push(format!("lowest pennation RMSE at C_apo = {c:.2}, n = {n:.1} (truth 0.06, 0.3)"));
    }
    lines.push(
        "Figure 4-8 (mean over trials): r² β, r² l_f, RMSE β (°), RMSE l_f (% l0), gearing difference".into(),
    );
    let mut values = Vec::new();
    for (name, c, n) in [("1D", 0.0, 0.0), ("2D", 0.05, 0.0), ("3D", 0.05, 0.5)] {
        let single = sweep(&[c], &[n], &trials, &SolverSettings::default())?;
        let m = single.points[0].mean;
        lines.push(format!(
            "  {name} (C_apo {c}, n {n}): {:.3}, {:.3}, {:.2}, {:.2}, {:+.3}",
            m.pennation_r_squared,
            m.fascicle_length_r_squared,
            m.pennation_rmse.to_degrees(),
            100.0 * m.fascicle_length_rmse,
            m.gearing_difference
        ));
        values.push((format!("{name}_pennation_r2"), m.pennation_r_squared));
    }
    lines.push("thesis (Figure 4-8): r² β 0.73 / 0.70 / 0.72, r² l_f 0.70 / 0.62 / 0.63, gearing difference 0.158-0.165".into());
    Ok(Report { name: "fig_4_9", title: "Sweep over C_apo and n".into(), file, lines, values })
}

/// Table 4-1: exact and small-strain width and thickness changes for 10 % shortening (exact, Eq. 4-8, 4-9).
pub fn table_4_1(options: &Options) -> FigureResult {
    let mut lines =
        vec!["    n  | Table 4-1 Δw  Δt (%) | small strain Δw  Δt (%) | exact Δw  Δt (%)".to_string()];
    let mut values = Vec::new();
    for row in &TABLE_4_1 {
        let c = shape_change(row.shape_factor, 0.1)?;
        lines.push(format!(
            "{:>6.3} | {:>12.2} {:>5.2} {} | {:>15.2} {:>5.2} | {:>8.2} {:>5.2}",
            row.shape_factor,
            row.width_change_percent,
            row.thickness_change_percent,
            if row.quoted { "*" } else { " " },
            100.0 * c.width_change_small_strain,
            100.0 * c.thickness_change_small_strain,
            100.0 * c.width_change,
            100.0 * c.thickness_change
        ));
        if !row.quoted {
            values.push((
                format!("small_strain_width_{}", row.shape_factor),
                100.0 * c.width_change_small_strain,
            ));
            values.push((
                format!("small_strain_thickness_{}", row.shape_factor),
                100.0 * c.thickness_change_small_strain,
            ));
            values.push((format!("published_width_{}", row.shape_factor), row.width_change_percent));
            values.push((format!("published_thickness_{}", row.shape_factor), row.thickness_change_percent));
        }
    }
    lines.push("* rows quoting other studies (Randhawa and Wakeling 2015; Rahemi 2015)".into());
    let ns: Vec<f64> = (0..=60).map(|i| -0.2 + 0.02 * i as f64).collect();
    let curve = |f: fn(&musculotendon::geometry::ShapeChange<f64>) -> f64| -> Vec<(f64, f64)> {
        ns.iter().filter_map(|&n| shape_change(n, 0.1).ok().map(|c| (n, 100.0 * f(&c)))).collect()
    };
    let file = options.out_dir.join("table_4_1_shape_factor.svg");
    panels(
        &file,
        "Table 4-1: fascicle width and thickness change for 10 % shortening vs shape factor n - exact (Eq. 4-8, 4-9) and small-strain",
        1,
        1,
        &[Panel {
            title: "10 % fascicle shortening".into(),
            x_label: "shape factor n".into(),
            y_label: "change (%)".into(),
            lines: vec![
                Line::new("width, exact", curve(|c| c.width_change), BLUE_),
                Line::new("width, small strain", curve(|c| c.width_change_small_strain), BLUE_).dashed(),
                Line::new("thickness, exact", curve(|c| c.thickness_change), RED_),
                Line::new("thickness, small strain", curve(|c| c.thickness_change_small_strain), RED_)
                    .dashed(),
            ],
        }],
    )?;
    Ok(Report { name: "table_4_1", title: "Shape factor".into(), file, lines, values })
}
