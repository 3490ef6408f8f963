//! Figure 4-7, Figure 4-9 (and 4-8) on the SYNTHETIC lab; Table 4-1 (exact).

use super::chapter3::CONDITION_AXIS;
use super::plot::{
    BLACK, BLUE, Better, Cell, Colour, GREEN, GREY, HeatMap, Line, Mark, Marker, ORANGE, PURPLE, Panel, RED,
    figure, panels,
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
    // The initial state digitised in the one frame at 270° (with its noise, as in the thesis).
    trial.geometry_trial()
}

/// Figure 4-7: 1D, 2D and 3D predictions of pennation and fascicle length over a cycle (SYNTHETIC).
pub fn fig_4_7(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[0];
    let conditions = [CHAPTER_4_CONDITIONS[0], CHAPTER_4_CONDITIONS[3], CHAPTER_4_CONDITIONS[8]];
    let models: Vec<(&str, Box<dyn Geometry<f64>>, Colour)> = vec![
        ("1D", Box::new(ConstantThickness), RED),
        ("2D C 0.05", Box::new(ConstantArea::new(0.05)?), ORANGE),
        ("2D C 0.10", Box::new(ConstantArea::new(0.10)?), GREEN),
        ("3D C 0.05 n 0.25", Box::new(ConstantVolume::new(0.05, 0.25)?), BLUE),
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
                BLACK,
            )
            .dashed(),
        ];
        let mut length_lines = vec![
            Line::new(
                "measured",
                trial.measured_fascicle_length.iter().enumerate().map(|(i, l)| (deg(i), 1e3 * l)).collect(),
                BLACK,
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
        pennation_panels.push(
            Panel::new(&format!("pennation, {label}"), "crank angle (°)", "pennation β (°)", beta_lines)
                .crank_angle(),
        );
        length_panels.push(
            Panel::new(
                &format!("fascicle length, {label}"),
                "crank angle (°)",
                "fascicle length l_f (mm)",
                length_lines,
            )
            .crank_angle(),
        );
    }
    pennation_panels.extend(length_panels);
    let file = options.out_dir.join("fig_4_7_geometric_models.svg");
    panels(
        &file,
        "Figure 4-7: measured vs 1D, 2D and 3D predicted pennation and fascicle length at three pedalling conditions - SYNTHETIC lab (truth: 3D, C_apo 0.06, n 0.3)",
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
    with_trials(subjects, conditions, |trials| sweep_figure(options, &compliances, &shapes, trials))
}

/// The SYNTHETIC MG trials of the sweep (the first `subjects` of Table 3-1 at each of
/// `conditions`), as the sweep takes them, passed to `f`.
fn with_trials<R, E: From<musculotendon::Error>>(
    subjects: usize,
    conditions: &[PedallingCondition],
    f: impl FnOnce(&[MeasuredTrial<'_, f64, ThesisOneElementMuscle<f64>>]) -> Result<R, E>,
) -> Result<R, E> {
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
    f(&trials)
}

/// Figure 4-8's three models: 1D (C_apo 0, n 0), 2D (0.05, 0), 3D (0.05, 0.5).
pub const FIGURE_4_8_MODELS: [(&str, f64, f64); 3] = [("1D", 0.0, 0.0), ("2D", 0.05, 0.0), ("3D", 0.05, 0.5)];

/// Figure 4-8: the mean scores of the three models over `trials`.
fn figure_4_8_of(
    trials: &[MeasuredTrial<'_, f64, ThesisOneElementMuscle<f64>>],
) -> musculotendon::Result<[musculotendon::geometry::TrialScore<f64>; 3]> {
    let score = |(_, c, n): (&str, f64, f64)| -> musculotendon::Result<_> {
        Ok(sweep(&[c], &[n], trials, &SolverSettings::default())?.points[0].mean)
    };
    Ok([score(FIGURE_4_8_MODELS[0])?, score(FIGURE_4_8_MODELS[1])?, score(FIGURE_4_8_MODELS[2])?])
}

/// Figure 4-8's scores of the SYNTHETIC lab: the first `subjects` of Table 3-1 at `conditions`.
pub fn figure_4_8(
    subjects: usize,
    conditions: &[PedallingCondition],
) -> musculotendon::Result<[musculotendon::geometry::TrialScore<f64>; 3]> {
    with_trials(subjects, conditions, figure_4_8_of)
}

fn sweep_figure(
    options: &Options,
    compliances: &[f64],
    shapes: &[f64],
    trials: &[MeasuredTrial<'_, f64, ThesisOneElementMuscle<f64>>],
) -> FigureResult {
    let result = sweep(compliances, shapes, trials, &SolverSettings::default())?;
    let grid = |f: fn(&musculotendon::geometry::TrialScore<f64>) -> f64| -> Vec<Vec<f64>> {
        (0..compliances.len())
            .map(|i| (0..shapes.len()).map(|j| result.at(i, j).map_or(f64::NAN, |p| f(&p.mean))).collect())
            .collect()
    };
    // Best grid point by pennation RMSE; and Figure 4-8's three models.
    let best = result
        .points
        .iter()
        .filter(|p| p.mean.pennation_rmse.is_finite())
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
    let mut figure_4_8 = [Vec::new(), Vec::new()];
    let scores = figure_4_8_of(trials)?;
    for (k, ((name, c, n), m)) in FIGURE_4_8_MODELS.into_iter().zip(scores).enumerate() {
        lines.push(format!(
            "  {name} (C_apo {c}, n {n}): {:.3}, {:.3}, {:.2}, {:.2}, {:+.3}",
            m.pennation_r_squared,
            m.fascicle_length_r_squared,
            m.pennation_rmse.to_degrees(),
            100.0 * m.fascicle_length_rmse,
            m.gearing_difference
        ));
        figure_4_8[0].push((k as f64, m.pennation_r_squared));
        figure_4_8[1].push((k as f64, m.fascicle_length_r_squared));
        values.push((format!("{name}_pennation_r2"), m.pennation_r_squared));
    }
    lines.push("thesis (Figure 4-8): r² β 0.73 / 0.70 / 0.72, r² l_f 0.70 / 0.62 / 0.63, gearing difference 0.158-0.165".into());
    // n = 1 is the limit where fascicles bulge only in width: with a stiff aponeurosis β stays at
    // β_i, so r² of pennation is undefined and the row's scores dwarf the rest of the grid.
    let masked_rows: Vec<usize> =
        shapes.iter().enumerate().filter(|(_, n)| (**n - 1.0).abs() < 1e-9).map(|(j, _)| j).collect();
    let mut marks = Vec::new();
    if let Some((c, n)) = best {
        marks.push(Mark {
            label: format!("lowest RMSE of β ({c:.2}, {n:.1})"),
            x: c,
            y: n,
            marker: Marker::Star,
        });
    }
    marks.push(Mark { label: "truth (0.06, 0.3)".into(), x: 0.06, y: 0.3, marker: Marker::Ring });
    let map = |title: &str, bar: &str, better: Better, values: Vec<Vec<f64>>| {
        Cell::Map(HeatMap {
            title: title.into(),
            x_label: "aponeurosis compliance C_apo".into(),
            y_label: "fascicle shape factor n".into(),
            bar_label: bar.into(),
            xs: compliances.to_vec(),
            ys: shapes.to_vec(),
            values,
            better,
            masked_rows: masked_rows.clone(),
            masked_note: "n = 1: degenerate (β fixed), off the scale".into(),
            marks: marks.clone(),
        })
    };
    let published = |values: [f64; 3]| -> Vec<(f64, f64)> {
        values.iter().enumerate().map(|(k, v)| (k as f64, *v)).collect()
    };
    let file = options.out_dir.join("fig_4_9_sweep.svg");
    figure(
        &file,
        &format!(
            "Figure 4-9 and 4-8: mean over {} SYNTHETIC MG trials (truth: 3D, C_apo 0.06, n 0.3) of the fit of 1D, 2D and 3D predictions over C_apo × n; bright = better fit in every map",
            trials.len()
        ),
        3,
        &[
            map("A: r² of pennation", "r²", Better::Higher, grid(|s| s.pennation_r_squared)),
            map("B: RMSE of pennation", "RMSE (°)", Better::Lower, grid(|s| s.pennation_rmse.to_degrees())),
            map("C: r² of fascicle length", "r²", Better::Higher, grid(|s| s.fascicle_length_r_squared)),
            map(
                "D: RMSE of fascicle length",
                "RMSE (% l0)",
                Better::Lower,
                grid(|s| 100.0 * s.fascicle_length_rmse),
            ),
            map(
                "E: gearing difference |measured − predicted|",
                "gearing difference",
                Better::Lower,
                grid(|s| s.gearing_difference.abs()),
            ),
            Cell::Chart(
                Panel::new(
                    "F (Figure 4-8): 1D, 2D and 3D models",
                    "model",
                    "r²",
                    vec![
                        Line::points("pennation β", figure_4_8[0].clone(), BLACK, Marker::Circle),
                        Line::points("fascicle length", figure_4_8[1].clone(), GREY, Marker::Square),
                        Line::points("β, Figure 4-8", published([0.73, 0.70, 0.72]), BLUE, Marker::Circle)
                            .hollow(),
                        Line::points("l_f, Figure 4-8", published([0.70, 0.62, 0.63]), BLUE, Marker::Square)
                            .hollow(),
                    ],
                )
                .categories(vec![
                    "1D".into(),
                    "2D\nC_apo 0.05".into(),
                    "3D\nC_apo 0.05, n 0.5".into(),
                ]),
            ),
        ],
    )?;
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
    let published = |f: fn(&musculotendon::thesis::Table41Row) -> f64| -> Vec<(f64, f64)> {
        TABLE_4_1.iter().map(|r| (r.shape_factor, f(r))).collect()
    };
    let file = options.out_dir.join("table_4_1_shape_factor.svg");
    panels(
        &file,
        "Table 4-1: fascicle width and thickness change for 10 % shortening vs shape factor n - exact (Eq. 4-8, 4-9) and small-strain, with the table's published values (hollow)",
        1,
        &[Panel::new(
            "10 % fascicle shortening",
            "shape factor n",
            "change in fascicle size (%)",
            vec![
                Line::new("width, exact", curve(|c| c.width_change), BLUE),
                Line::new("width, small strain", curve(|c| c.width_change_small_strain), BLUE).dashed(),
                Line::new("thickness, exact", curve(|c| c.thickness_change), RED),
                Line::new("thickness, small strain", curve(|c| c.thickness_change_small_strain), RED)
                    .dashed(),
                Line::points("width, Table 4-1", published(|r| r.width_change_percent), BLUE, Marker::Circle)
                    .hollow(),
                Line::points(
                    "thickness, Table 4-1",
                    published(|r| r.thickness_change_percent),
                    RED,
                    Marker::Square,
                )
                .hollow(),
            ],
        )],
    )?;
    Ok(Report { name: "table_4_1", title: "Shape factor".into(), file, lines, values })
}

/// Figure 4-3: one representative SYNTHETIC subject's MG at 80 r.p.m. and 44 N m over one
/// crank cycle: activation with the raw EMG, MTU, tendon, belly and fascicle lengths, pennation.
pub fn fig_4_3(options: &Options) -> FigureResult {
    let subject = &TABLE_3_1[0];
    let condition = &CHAPTER_4_CONDITIONS[3];
    let trial = smoothed(generate(subject, Muscle::MedialGastrocnemius, condition, &lab(40))?)?;
    let deg = |i: usize| trial.crank_angle[i].to_degrees();
    let mm = |v: &[f64]| v.iter().enumerate().map(|(i, x)| (deg(i), 1e3 * x)).collect::<Vec<_>>();
    let rate = 2000.0;
    let emg = musculotendon::synthetic::emg_trace(&trial, rate, 1, 7, false)?;
    let period = trial.sample_interval * trial.crank_angle.len() as f64;
    // The raw EMG drawn to the activation's scale (its largest excursion at 0.4).
    let peak = emg.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    let raw: Vec<(f64, f64)> =
        emg.iter().enumerate().map(|(i, v)| (360.0 * (i as f64 / rate) / period, 0.4 * v / peak)).collect();
    let activation: Vec<(f64, f64)> =
        trial.measured_activation.total.iter().enumerate().map(|(i, a)| (deg(i), *a)).collect();
    let panel =
        |title: &str, y: &str, lines: Vec<Line>| Panel::new(title, "crank angle (°)", y, lines).crank_angle();
    let file = options.out_dir.join("fig_4_3_pedalling_data.svg");
    panels(
        &file,
        "Figure 4-3: MG data over one crank cycle at 80 r.p.m. and 44 N m - SYNTHETIC subject (synthetic lab, Table 3-1 subject 1)",
        3,
        &[
            panel(
                "A: activation and raw EMG",
                "activation (0–1); EMG (scaled)",
                vec![Line::new("raw EMG (scaled)", raw, GREY), Line::new("activation", activation, BLACK)],
            ),
            panel("B: MTU length", "length (mm)", vec![Line::new("", mm(&trial.mtu_length), BLACK)]),
            panel(
                "C: Achilles tendon length",
                "length (mm)",
                vec![Line::new("", mm(&trial.measured_tendon_length), BLACK)],
            ),
            panel("D: belly length", "length (mm)", vec![Line::new("", mm(&trial.belly_length), BLACK)]),
            panel(
                "E: fascicle length",
                "length (mm)",
                vec![Line::new("", mm(&trial.measured_fascicle_length), BLACK)],
            ),
            panel(
                "F: pennation",
                "pennation β (°)",
                vec![Line::new(
                    "",
                    trial
                        .measured_pennation
                        .iter()
                        .enumerate()
                        .map(|(i, b)| (deg(i), b.to_degrees()))
                        .collect(),
                    BLACK,
                )],
            ),
        ],
    )?;
    Ok(Report {
        name: "fig_4_3",
        title: "Pedalling data".into(),
        file,
        lines: vec![format!(
            "SYNTHETIC MG, 80 r.p.m. at 44 N m: peak activation {:.2}; fascicle length {:.1}–{:.1} mm; pennation {:.1}–{:.1}°",
            trial.measured_activation.total.iter().cloned().fold(0.0, f64::max),
            1e3 * trial.measured_fascicle_length.iter().cloned().fold(f64::MAX, f64::min),
            1e3 * trial.measured_fascicle_length.iter().cloned().fold(0.0, f64::max),
            trial.measured_pennation.iter().cloned().fold(f64::MAX, f64::min).to_degrees(),
            trial.measured_pennation.iter().cloned().fold(0.0, f64::max).to_degrees()
        )],
        values: Vec::new(),
    })
}

/// Per-trial quantities of Figures 4-4 to 4-6, in this order.
const QUANTITIES: [&str; 8] = [
    "max belly shortening velocity (m/s)",
    "max fascicle shortening velocity (m/s)",
    "max rate of pennation change (°/s)",
    "change in thickness (mm)",
    "peak activation",
    "gearing v_b/v_f",
    "peak tendon strain (%)",
    "peak tendon force (F_max)",
];

/// Mean and standard error over the first `subjects` of Table 3-1 (SYNTHETIC MG) of each
/// of `QUANTITIES`, per chapter 4 condition.
fn condition_stats(subjects: usize) -> musculotendon::Result<Vec<[(f64, f64); 8]>> {
    use musculotendon::series::{Boundary, derivative};
    CHAPTER_4_CONDITIONS
        .iter()
        .enumerate()
        .map(|(ci, condition)| {
            let mut samples: [Vec<f64>; 8] = Default::default();
            for (s, subject) in TABLE_3_1.iter().take(subjects).enumerate() {
                let t = smoothed(generate(
                    subject,
                    Muscle::MedialGastrocnemius,
                    condition,
                    &lab(2000 + (s * 20 + ci) as u64),
                )?)?;
                let dt = t.sample_interval;
                let v_belly = derivative(&t.belly_length, dt, Boundary::Periodic)?;
                let v_fascicle = derivative(&t.measured_fascicle_length, dt, Boundary::Periodic)?;
                let rotation = derivative(&t.measured_pennation, dt, Boundary::Periodic)?;
                let thickness: Vec<f64> = t
                    .measured_fascicle_length
                    .iter()
                    .zip(&t.measured_pennation)
                    .map(|(l, b)| l * b.sin())
                    .collect();
                let tendon = super::chapter3::in_vivo_tendon(&t)?;
                let force = super::chapter3::in_vivo_force(&t)?;
                let max = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
                let min = |v: &[f64]| v.iter().cloned().fold(f64::MAX, f64::min);
                let gearing =
                    musculotendon::geometry::gearing_at_max_belly_shortening(&v_belly, &v_fascicle)?;
                let values = [
                    min(&v_belly),
                    min(&v_fascicle),
                    max(&rotation).to_degrees(),
                    1e3 * (max(&thickness) - min(&thickness)),
                    max(&t.measured_activation.total),
                    gearing.value,
                    100.0 * (max(&t.measured_tendon_length) / tendon.slack_length() - 1.0),
                    max(&force) / t.parameters.max_isometric_force(),
                ];
                for (acc, v) in samples.iter_mut().zip(values) {
                    acc.push(v);
                }
            }
            let mut stats = [(0.0, 0.0); 8];
            for (s, values) in stats.iter_mut().zip(&samples) {
                *s = super::mean_se(values)?;
            }
            Ok(stats)
        })
        .collect()
}

fn chapter_4_subjects(options: &Options) -> usize {
    if options.quick { 3 } else { 10 }
}

/// One panel of a quantity per condition, mean ± SE.
fn by_condition(stats: &[[(f64, f64); 8]], k: usize, colour: Colour, marker: Marker) -> Line {
    Line::points(
        QUANTITIES[k],
        stats.iter().enumerate().map(|(ci, s)| (ci as f64, s[k].0)).collect(),
        colour,
        marker,
    )
    .errors(stats.iter().map(|s| s[k].1).collect())
}

fn chapter_4_labels() -> Vec<String> {
    CHAPTER_4_CONDITIONS.iter().map(super::chapter3::condition_label).collect()
}

fn stat_lines(stats: &[[(f64, f64); 8]], quantities: &[usize]) -> Vec<String> {
    let mut lines = vec![format!(
        "SYNTHETIC MG, mean ± SE per condition: {}",
        quantities.iter().map(|&k| QUANTITIES[k]).collect::<Vec<_>>().join("; ")
    )];
    for (c, s) in CHAPTER_4_CONDITIONS.iter().zip(stats) {
        lines.push(format!(
            "{:>3.0} r.p.m. {:>2.0} N m: {}",
            c.cadence_rpm,
            c.crank_torque,
            quantities
                .iter()
                .map(|&k| format!("{:.3} ± {:.3}", s[k].0, s[k].1))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    lines
}

/// Figure 4-4: maximum belly and fascicle shortening velocities, rate of pennation change
/// and change in thickness per condition (SYNTHETIC, mean ± SE over subjects).
pub fn fig_4_4(options: &Options) -> FigureResult {
    let stats = condition_stats(chapter_4_subjects(options))?;
    let labels = chapter_4_labels();
    let file = options.out_dir.join("fig_4_4_belly_and_fascicle.svg");
    panels(
        &file,
        &format!(
            "Figure 4-4: MG belly and fascicle behaviour by pedalling condition - SYNTHETIC lab (mean ± SE over {} subjects)",
            chapter_4_subjects(options)
        ),
        3,
        &[
            Panel::new(
                "A: maximum shortening velocity",
                CONDITION_AXIS,
                "velocity (m/s)",
                vec![
                    by_condition(&stats, 0, GREY, Marker::Circle).dashed(),
                    by_condition(&stats, 1, BLACK, Marker::Diamond),
                ],
            )
            .categories(labels.clone()),
            Panel::new(
                "B: rate of pennation change",
                CONDITION_AXIS,
                "dβ/dt (°/s)",
                vec![by_condition(&stats, 2, BLACK, Marker::Circle)],
            )
            .categories(labels.clone()),
            Panel::new(
                "C: change in muscle thickness",
                CONDITION_AXIS,
                "Δ thickness (mm)",
                vec![by_condition(&stats, 3, BLACK, Marker::Square)],
            )
            .categories(labels),
        ],
    )?;
    Ok(Report {
        name: "fig_4_4",
        title: "Belly and fascicle behaviour".into(),
        file,
        lines: stat_lines(&stats, &[0, 1, 2, 3]),
        values: Vec::new(),
    })
}

/// Figure 4-5: peak activation, belly gearing, peak tendon strain and peak tendon force
/// per condition (SYNTHETIC, mean ± SE over subjects).
pub fn fig_4_5(options: &Options) -> FigureResult {
    let stats = condition_stats(chapter_4_subjects(options))?;
    let labels = chapter_4_labels();
    let file = options.out_dir.join("fig_4_5_activation_gearing_tendon.svg");
    let panel = |title: &str, y: &str, k: usize| {
        Panel::new(title, CONDITION_AXIS, y, vec![by_condition(&stats, k, BLACK, Marker::Circle)])
            .categories(labels.clone())
    };
    panels(
        &file,
        &format!(
            "Figure 4-5: MG activation, belly gearing, tendon strain and tendon force by pedalling condition - SYNTHETIC lab (mean ± SE over {} subjects)",
            chapter_4_subjects(options)
        ),
        2,
        &[
            panel("A: peak activation", "activation (0–1)", 4),
            panel("B: belly gearing", "v_b / v_f", 5),
            panel("C: peak tendon strain", "strain (%)", 6),
            panel("D: peak tendon force", "F / F_max", 7),
        ],
    )?;
    Ok(Report {
        name: "fig_4_5",
        title: "Activation, gearing, tendon strain and force".into(),
        file,
        lines: stat_lines(&stats, &[4, 5, 6, 7]),
        values: stats
            .iter()
            .enumerate()
            .flat_map(|(ci, s)| [(format!("activation_{ci}"), s[4].0), (format!("force_{ci}"), s[7].0)])
            .collect(),
    })
}

/// Figure 4-6: peak tendon force against peak activation per condition, with the
/// least-squares lines of the 80 r.p.m. load series and the 13–14 N m cadence series.
pub fn fig_4_6(options: &Options) -> FigureResult {
    let stats = condition_stats(chapter_4_subjects(options))?;
    // Load series: 80 r.p.m. at 14, 26, 35, 44 N m; cadence series: 80, 100, 120, 140 r.p.m. at 13-14 N m.
    let groups: [(&str, [usize; 4], Colour); 2] =
        [("80 r.p.m., load rising", [0, 1, 2, 3], BLACK), ("13–14 N m, cadence rising", [0, 4, 6, 8], GREY)];
    let mut lines = vec![
        "SYNTHETIC MG: peak activation against peak tendon force (F_max); slope and r² per group".to_string(),
    ];
    let mut plot = Vec::new();
    let mut values = Vec::new();
    for (g, (name, members, colour)) in groups.iter().enumerate() {
        let x: Vec<f64> = members.iter().map(|&i| stats[i][7].0).collect();
        let y: Vec<f64> = members.iter().map(|&i| stats[i][4].0).collect();
        let fit = musculotendon::achilles::line_fit(&x, &y)?;
        let r2 = musculotendon::validation::r_squared(
            &x.iter().map(|v| fit.slope * v + fit.intercept).collect::<Vec<_>>(),
            &y,
        )?;
        lines.push(format!("{name}: slope {:.2}, r² {:.2}", fit.slope, r2));
        values.push((format!("slope_{g}"), fit.slope));
        plot.push(
            Line::points(
                &format!("{name} ± SE"),
                x.iter().cloned().zip(y.iter().cloned()).collect(),
                *colour,
                if g == 0 { Marker::Circle } else { Marker::Square },
            )
            .errors(members.iter().map(|&i| stats[i][4].1).collect()),
        );
        let (lo, hi) =
            (x.iter().cloned().fold(f64::MAX, f64::min), x.iter().cloned().fold(f64::MIN, f64::max));
        plot.push(
            Line::new(
                &format!("fit, slope {:.2}", fit.slope),
                vec![(lo, fit.slope * lo + fit.intercept), (hi, fit.slope * hi + fit.intercept)],
                *colour,
            )
            .dashed(),
        );
    }
    let file = options.out_dir.join("fig_4_6_activation_force.svg");
    panels(
        &file,
        &format!(
            "Figure 4-6: peak MG activation against peak tendon force, two series of conditions - SYNTHETIC lab (mean ± SE over {} subjects)",
            chapter_4_subjects(options)
        ),
        1,
        &[Panel::new("", "peak tendon force (F / F_max)", "peak activation (0–1)", plot)],
    )?;
    Ok(Report { name: "fig_4_6", title: "Activation against force".into(), file, lines, values })
}
