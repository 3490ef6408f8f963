//! Figures 1-3 / 3-1 C–D, Table 3-3, Figure 2-3 C, Figure 2-14 (and section 2.4).

use super::plot::{
    BLACK, BLUE, Better, Cell, GREEN, GREY, HeatMap, Line, Marker, ORANGE, PURPLE, Panel, RED, figure, panels,
};
use super::{FigureResult, Options, Report};
use musculotendon::achilles::{linear_onset_shift_force_change, sensitivity};
use musculotendon::activation::{ZajacActivation, activation_from_excitation};
use musculotendon::prelude::*;
use musculotendon::thesis::{CHAPTER_2_CONDITIONS, GROUP_STIFFNESS, TABLE_2_1};

/// Figure 1-3 / 3-1 C–D: force-length and force-velocity curves (exact, Eq. 3-4 to 3-8).
pub fn fig_1_3(options: &Options) -> FigureResult {
    let fl = OttenForceLength::<f64>::thesis();
    let fp = QuadraticPassiveForceLength::<f64>::thesis();
    let lengths: Vec<f64> = (0..=140).map(|i| 0.4 + i as f64 * 0.01).collect();
    let curves = [
        ("one-element (v0 7.5, α 0.235)", HillForceVelocity::<f64>::one_element(), BLACK),
        ("slow (v0 5, α 0.18)", HillForceVelocity::slow(), RED),
        ("fast (v0 10, α 0.29)", HillForceVelocity::fast(), BLUE),
    ];
    let velocities: Vec<f64> = (0..=130).map(|i| -10.0 + i as f64 * 0.1).collect();
    let file = options.out_dir.join("fig_1_3_force_length_velocity.svg");
    panels(
        &file,
        "Figure 1-3 / 3-1 C-D: force-length (Eq. 3-4 to 3-6) and force-velocity (Eq. 3-7, 3-8) - exact, from the equations",
        2,
        &[
            Panel::new(
                "A: force-length",
                "normalised fascicle length l / l0",
                "normalised force F / F_max",
                vec![
                    Line::new("active (Otten)", lengths.iter().map(|&l| (l, fl.force(l))).collect(), BLACK)
                        .dashed(),
                    Line::new(
                        "passive (quadratic)",
                        lengths.iter().map(|&l| (l, fp.force(l))).collect(),
                        BLACK,
                    ),
                ],
            ),
            Panel::new(
                "B: force-velocity",
                "normalised velocity v / l0 (1/s, shortening < 0)",
                "normalised force F / F_max",
                curves
                    .iter()
                    .map(|(name, fv, c)| {
                        Line::new(name, velocities.iter().map(|&v| (v, fv.force(v))).collect(), *c)
                    })
                    .collect(),
            ),
        ],
    )?;
    let mut lines = vec![
        format!(
            "F_a(0.5) = {:.4}, F_a(1) = {:.4}, F_a(1.5) = {:.4}",
            fl.force(0.5),
            fl.force(1.0),
            fl.force(1.5)
        ),
        format!(
            "F_p(1.0) = {:.4}, F_p(1.2) = {:.4}, F_p(1.5) = {:.4}",
            fp.force(1.0),
            fp.force(1.2),
            fp.force(1.5)
        ),
    ];
    for (name, fv, _) in &curves {
        lines.push(format!(
            "{name}: F_v(-v0/2) = {:.4}, F_v(0) = {:.1}, F_v(+1) = {:.4}, plateau {:.4}",
            fv.force(-0.5 * fv.max_velocity()),
            fv.force(0.0),
            fv.force(1.0),
            fv.eccentric_plateau()
        ));
    }
    Ok(Report {
        name: "fig_1_3",
        title: "Force-length and force-velocity curves".into(),
        file,
        lines,
        values: vec![("otten_0_5".into(), fl.force(0.5)), ("passive_1_5".into(), fp.force(1.5))],
    })
}

/// Table 3-3: activation responses of fast, slow and total elements to a step of excitation (exact, Eq. 3-10).
pub fn table_3_3(options: &Options) -> FigureResult {
    let dt = 0.0005;
    let n = 1200;
    let excitation: Vec<f64> = (0..n).map(|i| if (100..700).contains(&i) { 1.0 } else { 0.0 }).collect();
    let models = [
        ("fast (25 ms)", ZajacActivation::fast(), BLUE),
        ("slow (45 ms)", ZajacActivation::slow(), RED),
        ("total (35 ms)", ZajacActivation::total(), BLACK),
    ];
    let mut lines =
        vec!["element   τ (ms)  β    rise to 63 % (ms)  fall to 37 % (ms)   τ/β (ms)".to_string()];
    let mut series = Vec::new();
    let mut values = Vec::new();
    let mut published = Vec::new();
    for (name, z, colour) in &models {
        let a = activation_from_excitation(z, &excitation, dt, 0.0)?;
        let rise = (100..n)
            .find(|&i| a[i] >= 1.0 - (-1.0f64).exp())
            .map_or(f64::NAN, |i| (i - 100) as f64 * dt * 1e3);
        published.push((100.0 * dt + z.time_constant(), 1.0 - (-1.0f64).exp()));
        let start = a[700];
        let fall = (700..n)
            .find(|&i| a[i] <= start * (-1.0f64).exp())
            .map_or(f64::NAN, |i| (i - 700) as f64 * dt * 1e3);
        lines.push(format!(
            "{name:<13} {:>5.0}  {:.1}  {:>17.1}  {:>17.1}  {:>9.1}",
            z.time_constant() * 1e3,
            z.deactivation_ratio(),
            rise,
            fall,
            z.deactivation_time_constant() * 1e3
        ));
        values.push((format!("rise_ms_{}", &name[..4]), rise));
        series.push(Line::new(
            name,
            a.iter().enumerate().map(|(i, &v)| (i as f64 * dt, v)).collect(),
            *colour,
        ));
    }
    series.push(
        Line::new(
            "excitation",
            excitation.iter().enumerate().map(|(i, &v)| (i as f64 * dt, v)).collect(),
            GREY,
        )
        .dashed(),
    );
    series.push(Line::points("τ of Table 3-3 (63 % rise)", published, BLACK, Marker::Diamond).hollow());
    let file = options.out_dir.join("table_3_3_activation_steps.svg");
    panels(
        &file,
        "Table 3-3: Zajac activation (Eq. 3-10) of fast, slow and total elements to a step of excitation (exact), with the table's activation time constants",
        1,
        &[Panel::new("Activation after a step of excitation", "time (s)", "activation (0–1)", series)],
    )?;
    Ok(Report { name: "table_3_3", title: "Activation step responses".into(), file, lines, values })
}

/// Figure 2-3 C / Eq. 2-1: tendon force-length, subject vs group stiffness; Table 2-1's linear lengths recomputed (exact).
pub fn fig_2_3(options: &Options) -> FigureResult {
    let colours = [RED, BLUE, GREEN, PURPLE];
    let shown = [0usize, 4, 7, 9];
    let mut lines_plot = Vec::new();
    for (c, &i) in colours.iter().zip(&shown) {
        let s = &TABLE_2_1[i];
        for (k, label, dashed) in [
            (s.stiffness, format!("subject {} ({:.0} N/mm)", s.subject, s.stiffness / 1e3), false),
            (GROUP_STIFFNESS, format!("subject {} with group 165 N/mm", s.subject), true),
        ] {
            let at = PiecewiseLinearTendon::with_thesis_toe(s.slack_length, k)?;
            let pts = (0..=120).map(|j| {
                let strain = j as f64 * 0.0005;
                (100.0 * strain, at.force(s.slack_length * (1.0 + strain)))
            });
            let line = Line::new(&label, pts.collect(), *c);
            lines_plot.push(if dashed { line.dashed() } else { line });
        }
    }
    let file = options.out_dir.join("fig_2_3_tendon_force_length.svg");
    panels(
        &file,
        "Figure 2-3 C / Eq. 2-1: AT force vs strain for Table 2-1 subjects, subject vs group stiffness - exact, from the published table",
        1,
        &[Panel::new("Achilles tendon", "AT strain (l − l_s) / l_s (%)", "AT force (N)", lines_plot)],
    )?;
    let mut lines =
        vec!["subject  slack (mm)  linear, Table 2-1 (mm)  1.0103 × slack (mm)  difference (mm)".to_string()];
    let mut worst: f64 = 0.0;
    for s in &TABLE_2_1 {
        let at = PiecewiseLinearTendon::with_thesis_toe(s.slack_length, s.stiffness)?;
        let diff = (at.toe_end_length() - s.linear_length) * 1e3;
        worst = worst.max(diff.abs());
        lines.push(format!(
            "{:>7}  {:>10.1}  {:>22.1}  {:>19.2}  {:>15.2}",
            s.subject,
            s.slack_length * 1e3,
            s.linear_length * 1e3,
            at.toe_end_length() * 1e3,
            diff
        ));
    }
    lines.push(format!("largest |difference|: {worst:.3} mm (the table rounds to 0.1 mm)"));
    Ok(Report {
        name: "fig_2_3",
        title: "Tendon force-length".into(),
        file,
        lines,
        values: vec![("max_linear_length_difference_mm".into(), worst)],
    })
}

/// Figure 2-14: sensitivity of AT force to slack ±1 % and stiffness ±20 % (SYNTHETIC tendon lengths),
/// and section 2.4's force changes (exact).
pub fn fig_2_14(options: &Options) -> FigureResult {
    let slack_changes: Vec<f64> = (0..=10).map(|i| -0.01 + 0.002 * i as f64).collect();
    let stiffness_changes: Vec<f64> = (0..=8).map(|i| -0.2 + 0.05 * i as f64).collect();
    let subjects = if options.quick { 2 } else { TABLE_2_1.len() };
    let mut sum = vec![vec![0.0; stiffness_changes.len()]; slack_changes.len()];
    let mut onset = vec![0.0; slack_changes.len()];
    let mut count = 0.0;
    // SYNTHETIC AT strain shaped after Figure 2-7: zero at 315° (onset) and 185°, peak at 70°, with
    // a peak of 3 % at the lowest load rising to 5 % at the highest; below slack in the upstroke.
    let crank: Vec<f64> = (0..360).map(|i| (i as f64).to_radians()).collect();
    let half_width = 115f64.to_radians();
    for subject in &TABLE_2_1[..subjects] {
        for (l, _condition) in CHAPTER_2_CONDITIONS.iter().enumerate() {
            let peak_strain = 0.03 + 0.02 * l as f64 / 3.0;
            let length: Vec<f64> = crank
                .iter()
                .map(|&t| {
                    let strain = peak_strain * ((t - 70f64.to_radians()).cos() - half_width.cos())
                        / (1.0 - half_width.cos());
                    subject.slack_length * (1.0 + strain)
                })
                .collect();
            let tendon = PiecewiseLinearTendon::with_thesis_toe(subject.slack_length, subject.stiffness)?;
            let s = sensitivity(
                &tendon,
                &crank,
                &length,
                &slack_changes,
                &stiffness_changes,
                250f64.to_radians(),
            )?;
            for (i, row) in sum.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += s.peak_force_change_at(i, j).unwrap_or(f64::NAN);
                }
                onset[i] += s.onset_shift[i].to_degrees();
            }
            count += 1.0;
        }
    }
    let values_grid: Vec<Vec<f64>> =
        sum.iter().map(|r| r.iter().map(|v| 100.0 * v / count).collect()).collect();
    let onset: Vec<f64> = onset.iter().map(|v| v / count).collect();
    let file = options.out_dir.join("fig_2_14_sensitivity.svg");
    let slack_percent: Vec<f64> = slack_changes.iter().map(|v| 100.0 * v).collect();
    figure(
        &file,
        "Figure 2-14: sensitivity of the ultrasound-based AT force to slack length and stiffness - Table 2-1 tendons with a SYNTHETIC strain cycle shaped after Figure 2-7 (onset 315°, peak 70°); the thesis's +30° onset delay for +1 % slack marked",
        2,
        &[
            Cell::Chart(Panel::new(
                "A: shift of AT force onset",
                "slack length change (%)",
                "onset shift (° of crank angle)",
                vec![
                    Line::new(
                        "crate, mean over trials",
                        slack_percent.iter().copied().zip(onset.iter().copied()).collect(),
                        BLACK,
                    )
                    .marker(Marker::Circle),
                    Line::points("thesis, +1 % slack (section 2.4)", vec![(1.0, 30.0)], RED, Marker::Diamond)
                        .hollow(),
                ],
            )),
            Cell::Map(HeatMap {
                title: "B: change in peak AT force".into(),
                x_label: "slack length change (%)".into(),
                y_label: "stiffness change (%)".into(),
                bar_label: "peak force change (% of peak)".into(),
                xs: slack_percent.clone(),
                ys: stiffness_changes.iter().map(|v| 100.0 * v).collect(),
                values: values_grid.clone(),
                better: Better::Neither,
                masked_rows: Vec::new(),
                masked_note: "no force (tendon slack)".into(),
                marks: Vec::new(),
            }),
        ],
    )?;
    let mut lines = vec![format!(
        "mean over {count:.0} synthetic trials (Table 2-1 subjects × 4 loads); force onset (thesis: +1 % slack delays it by about +30°):"
    )];
    for (i, (s, o)) in slack_changes.iter().zip(&onset).enumerate() {
        lines.push(format!(
            "  slack {:+.1} %: onset shift {:+.1}°, peak force change at unchanged stiffness {:+.1} %",
            100.0 * s,
            o,
            values_grid[i][4]
        ));
    }
    lines.push(format!(
        "  stiffness ±10 % at unchanged slack: peak force change {:+.1} % / {:+.1} %",
        values_grid[5][2], values_grid[5][6]
    ));
    // Section 2.4: mean slack 195.1 mm, group stiffness 165 N/mm.
    let mut values = Vec::new();
    lines.push("section 2.4 (exact): shift of the linear region's start at 165 N/mm, 195.1 mm slack:".into());
    for (label, percent, quoted) in
        [("minus_0_47", -0.47, 151.0), ("plus_0_62", 0.62, -199.0), ("plus_0_10", 0.10, -32.0)]
    {
        let df = linear_onset_shift_force_change(GROUP_STIFFNESS, percent / 100.0 * 0.1951)?;
        lines.push(format!("  {percent:+.2} %: {df:+.1} N (thesis: {quoted:+.0} N)"));
        values.push((format!("section_2_4_{label}"), df));
    }
    values.push(("onset_shift_plus_1_percent_deg".into(), onset[onset.len() - 1]));
    Ok(Report { name: "fig_2_14", title: "Sensitivity of AT force".into(), file, lines, values })
}

/// The three ways Figure 2-13 compares of turning AT length into AT force (2.2.5).
pub const FIGURE_2_13_METHODS: [&str; 3] = ["subject stiffness and c_e", "group stiffness", "no c_e"];

/// One Table 2-1 subject in Figure 2-13: per method, the peak AT-moment / net-moment ratio
/// and the peak moment difference (N·m), each averaged over the two loads; and the slack
/// length the method estimated (m, mean of the loads).
pub struct Figure213Subject {
    /// Peak moment ratio per method.
    pub ratio: [f64; 3],
    /// Peak AT moment − peak net moment, N·m, per method.
    pub difference: [f64; 3],
    /// Estimated slack length, m.
    pub slack_estimate: f64,
}

/// The AT moment (N·m), force (N) and slack length (m) a chapter 2 trial gives: the slack
/// at 310° of the tracked AT length, the force from `stiffness` (N/m) scaled by `scale`
/// (c_e, or 1), the moment about the ankle with the trial's effective moment arm.
fn estimated_moment(
    trial: &musculotendon::synthetic::AchillesTrial,
    stiffness: f64,
    scale: f64,
) -> musculotendon::Result<(Vec<f64>, Vec<f64>, f64)> {
    use musculotendon::achilles::{scaled_tendon_force, slack_length_from_cycling, tendon_moment};
    let slack = slack_length_from_cycling(
        &trial.crank_angle,
        &trial.tendon_length,
        musculotendon::thesis::SLACK_CRANK_ANGLE,
    )?;
    let tendon = PiecewiseLinearTendon::with_thesis_toe(slack, stiffness)?;
    let force = scaled_tendon_force(&tendon, &trial.tendon_length, scale)?;
    Ok((tendon_moment(&force, &trial.moment_arm)?, force, slack))
}

/// The mean over a chapter 2 trial's crank cycles of 360 samples (`cycle::cycle_statistics`).
pub(super) fn cycle_mean(series: &[f64]) -> musculotendon::Result<Vec<f64>> {
    let cycles: Vec<Vec<f64>> = series.chunks_exact(360).map(<[f64]>::to_vec).collect();
    Ok(musculotendon::cycle::cycle_statistics(&cycles)?.mean)
}

/// Figure 2-13's estimates on the SYNTHETIC chapter 2 lab (`synthetic::achilles_trial`):
/// the slack at 310°, then AT force from the subject's or the group's stiffness, with or
/// without the EMG scale factor c_e, and the peak of its cycle-averaged moment against the
/// cycle-averaged net ankle moment's.
pub fn figure_2_13_estimates() -> musculotendon::Result<Vec<Figure213Subject>> {
    use musculotendon::achilles::peak_moment_ratio;
    use musculotendon::synthetic::{AchillesLoad, AchillesNoise, achilles_trial};
    let loads = [AchillesLoad::low(), AchillesLoad::high()];
    TABLE_2_1
        .iter()
        .enumerate()
        .map(|(s, subject)| {
            let mut ratio = [0.0; 3];
            let mut difference = [0.0; 3];
            let mut slack_estimate = 0.0;
            for (l, load) in loads.iter().enumerate() {
                let trial =
                    achilles_trial(subject, load, &AchillesNoise::thesis_like(), (s * 10 + l) as u64)?;
                let c_e = trial.excitation_scale;
                // Each series averaged over the trial's crank cycles, as the thesis did.
                let net = cycle_mean(&trial.net_moment)?;
                let peak_net = net.iter().fold(0.0f64, |a, &b| a.max(b));
                let methods = [(subject.stiffness, c_e), (GROUP_STIFFNESS, c_e), (subject.stiffness, 1.0)];
                for (m, (stiffness, scale)) in methods.into_iter().enumerate() {
                    let (moment, _, slack) = estimated_moment(&trial, stiffness, scale)?;
                    if m == 0 {
                        slack_estimate += slack / loads.len() as f64;
                    }
                    let r = peak_moment_ratio(&cycle_mean(&moment)?, &net)?;
                    ratio[m] += r / loads.len() as f64;
                    difference[m] += (r - 1.0) * peak_net / loads.len() as f64;
                }
            }
            Ok(Figure213Subject { ratio, difference, slack_estimate })
        })
        .collect()
}

/// Figure 2-13: how the two refinements (each subject's stiffness, the EMG scale factor
/// c_e) move the estimated peak AT moment against the net ankle moment, per subject
/// (SYNTHETIC lab), with the 91 ± 10 % criterion and Fisher's exact tests.
pub fn fig_2_13(options: &Options) -> FigureResult {
    use musculotendon::achilles::{MomentCriterion, fisher_exact};
    let estimates = figure_2_13_estimates()?;
    let criterion = MomentCriterion::thesis();
    let within: Vec<u64> =
        (0..3).map(|m| estimates.iter().filter(|e| criterion.contains(e.ratio[m])).count() as u64).collect();
    let total = estimates.len() as u64;
    let colours = [BLACK, GREY, ORANGE];
    let markers = [Marker::Circle, Marker::Square, Marker::Triangle];
    let ratio_lines: Vec<Line> = (0..3)
        .map(|m| {
            Line::points(
                &format!("{} ({}/{total} within)", FIGURE_2_13_METHODS[m], within[m]),
                estimates.iter().enumerate().map(|(s, e)| (s as f64, 100.0 * e.ratio[m])).collect(),
                colours[m],
                markers[m],
            )
        })
        .chain([
            Line::new("91 ± 10 %", vec![(-0.5, 101.0), (9.5, 101.0)], GREEN).dashed(),
            Line::new("", vec![(-0.5, 81.0), (9.5, 81.0)], GREEN).dashed(),
        ])
        .collect();
    let subjects: Vec<String> = (1..=estimates.len()).map(|s| s.to_string()).collect();
    let file = options.out_dir.join("fig_2_13_refinements.svg");
    panels(
        &file,
        "Figure 2-13: peak AT moment as % of the net ankle moment per subject, with each subject's stiffness and c_e, with the group stiffness, and without c_e - SYNTHETIC lab (Table 2-1 subjects, 14 and 44 N m)",
        1,
        &[Panel::new("", "subject (Table 2-1)", "peak AT moment (% of net moment)", ratio_lines)
            .categories(subjects)],
    )?;
    let p_group = fisher_exact(within[0], total - within[0], within[1], total - within[1])?;
    let p_ce = fisher_exact(within[0], total - within[0], within[2], total - within[2])?;
    let mut lines = vec![format!(
        "subjects within 91 ± 10 %: subject stiffness + c_e {}/{total}, group stiffness {}/{total}, no c_e {}/{total} (thesis 9/10, 4/10, 1/10)",
        within[0], within[1], within[2]
    )];
    // (A p-value below the printed precision reads as a bound, not as zero.)
    let p = |p: f64| if p < 1e-4 { "p < 0.0001".to_owned() } else { format!("p = {p:.4}") };
    lines.push(format!(
        "Fisher's exact test (two-sided): subject vs group stiffness {}; with vs without c_e {}",
        p(p_group),
        p(p_ce)
    ));
    for (s, e) in estimates.iter().enumerate() {
        lines.push(format!(
            "subject {:>2}: ΔM {:+.1} / {:+.1} / {:+.1} N m; slack {:.1} mm (true {:.1})",
            s + 1,
            e.difference[0],
            e.difference[1],
            e.difference[2],
            1e3 * e.slack_estimate,
            1e3 * TABLE_2_1[s].slack_length
        ));
    }
    let values = (0..3).map(|m| (format!("within_{m}"), within[m] as f64)).collect();
    Ok(Report { name: "fig_2_13", title: "Methodological refinements".into(), file, lines, values })
}

/// One Table 2-1 subject at one chapter 2 load: the trial and the AT moment and force the
/// method gives (each subject's stiffness with c_e), over its first crank cycle.
pub struct Chapter2Trial {
    /// The whole trial (five cycles).
    pub trial: musculotendon::synthetic::AchillesTrial,
    /// Crank angle, degrees, one cycle.
    pub crank_deg: Vec<f64>,
    /// Estimated AT moment, N·m.
    pub moment: Vec<f64>,
    /// Estimated AT force, N.
    pub force: Vec<f64>,
    /// Net ankle moment ("inverse dynamics"), N·m.
    pub net_moment: Vec<f64>,
}

/// The SYNTHETIC chapter 2 lab at the chapter's four loads (80 r.p.m., 14–44 N m), per
/// subject of Table 2-1 and load; built once per run (nine figures read it).
pub fn chapter_2_lab() -> musculotendon::Result<&'static [Vec<Chapter2Trial>]> {
    static LAB: std::sync::OnceLock<musculotendon::Result<Vec<Vec<Chapter2Trial>>>> =
        std::sync::OnceLock::new();
    LAB.get_or_init(build_chapter_2_lab).as_deref().map_err(Clone::clone)
}

fn build_chapter_2_lab() -> musculotendon::Result<Vec<Vec<Chapter2Trial>>> {
    use musculotendon::synthetic::{AchillesLoad, AchillesNoise, achilles_trial};
    TABLE_2_1
        .iter()
        .enumerate()
        .map(|(s, subject)| {
            CHAPTER_2_CONDITIONS
                .iter()
                .enumerate()
                .map(|(l, c)| {
                    let trial = achilles_trial(
                        subject,
                        &AchillesLoad::at(c.crank_torque)?,
                        &AchillesNoise::thesis_like(),
                        (100 + s * 10 + l) as u64,
                    )?;
                    let (moment, force, _) =
                        estimated_moment(&trial, subject.stiffness, trial.excitation_scale)?;
                    let cycle = 360;
                    Ok(Chapter2Trial {
                        crank_deg: trial.crank_angle[..cycle].iter().map(|t| t.to_degrees()).collect(),
                        moment: moment[..cycle].to_vec(),
                        force: force[..cycle].to_vec(),
                        net_moment: trial.net_moment[..cycle].to_vec(),
                        trial,
                    })
                })
                .collect()
        })
        .collect()
}

pub(super) fn load_labels() -> Vec<String> {
    CHAPTER_2_CONDITIONS.iter().map(|c| format!("{:.0} N m", c.crank_torque)).collect()
}

/// Figure 2-9: peak AT force by crank load, each subject (grey) and the median (SYNTHETIC).
pub fn fig_2_9(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let mut subjects = Vec::new();
    let mut medians = Vec::new();
    let mut lines = vec![
        "SYNTHETIC chapter 2 lab, 10 subjects of Table 2-1: peak AT force (N), median [range]".to_string(),
    ];
    for (l, c) in CHAPTER_2_CONDITIONS.iter().enumerate() {
        let mut peaks: Vec<f64> =
            lab.iter().map(|s| s[l].force.iter().cloned().fold(0.0, f64::max)).collect();
        subjects.extend(peaks.iter().map(|&p| (l as f64, p)));
        peaks.sort_by(f64::total_cmp);
        let median = 0.5 * (peaks[4] + peaks[5]);
        medians.push((l as f64, median));
        lines.push(format!("{:.0} N m: {median:.0} [{:.0}, {:.0}]", c.crank_torque, peaks[0], peaks[9]));
    }
    let file = options.out_dir.join("fig_2_9_force_with_load.svg");
    panels(
        &file,
        "Figure 2-9: peak AT force at four crank loads, 80 r.p.m. - SYNTHETIC lab (Table 2-1 subjects)",
        1,
        &[Panel::new(
            "",
            "crank load",
            "peak AT force (N)",
            vec![
                Line::points("subjects", subjects, GREY, Marker::Circle).hollow(),
                Line::points("median", medians, BLACK, Marker::Diamond),
            ],
        )
        .categories(load_labels())],
    )?;
    Ok(Report { name: "fig_2_9", title: "AT force with load".into(), file, lines, values: Vec::new() })
}

/// Figure 2-11: a representative subject's AT moment and net ankle moment over a crank
/// cycle at 26 and 44 N m (SYNTHETIC), with r².
pub fn fig_2_11(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let subject = &lab[0];
    let mut cells = Vec::new();
    let mut lines = vec!["SYNTHETIC subject 1 of Table 2-1: AT moment against net ankle moment".to_string()];
    for (k, l) in [1usize, 3].into_iter().enumerate() {
        let t = &subject[l];
        let r2 = musculotendon::validation::r_squared(&t.moment, &t.net_moment)?;
        let c = &CHAPTER_2_CONDITIONS[l];
        lines.push(format!("{:.0} N m: r² {r2:.3}", c.crank_torque));
        let series = |v: &[f64]| t.crank_deg.iter().cloned().zip(v.iter().cloned()).collect::<Vec<_>>();
        cells.push(
            Panel::new(
                &format!("{}: {:.0} N m (r² = {r2:.2})", ["A", "B"][k], c.crank_torque),
                "crank angle (°)",
                "ankle moment (N m)",
                vec![
                    Line::new("AT moment (ultrasound-based)", series(&t.moment), GREY),
                    Line::new("net ankle moment (inverse dynamics)", series(&t.net_moment), BLACK),
                ],
            )
            .crank_angle(),
        );
    }
    let file = options.out_dir.join("fig_2_11_moment_comparison.svg");
    panels(
        &file,
        "Figure 2-11: AT moment and net ankle moment over a crank cycle at 80 r.p.m. - SYNTHETIC subject (Table 2-1 subject 1)",
        2,
        &cells,
    )?;
    Ok(Report { name: "fig_2_11", title: "AT and net ankle moments".into(), file, lines, values: Vec::new() })
}

/// Figure 2-12: r² and RMSE between AT moment and net ankle moment by load, mean ± SE
/// over subjects (SYNTHETIC).
pub fn fig_2_12(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let mut scores = [Vec::new(), Vec::new()];
    let mut lines = vec![
        "SYNTHETIC chapter 2 lab: AT moment against net ankle moment, mean ± SE over 10 subjects".to_string(),
    ];
    for (l, c) in CHAPTER_2_CONDITIONS.iter().enumerate() {
        let mut per = [Vec::new(), Vec::new()];
        for s in lab {
            per[0].push(musculotendon::validation::r_squared(&s[l].moment, &s[l].net_moment)?);
            per[1].push(musculotendon::validation::rmse(&s[l].moment, &s[l].net_moment)?);
        }
        let stats = [super::mean_se(&per[0])?, super::mean_se(&per[1])?];
        lines.push(format!(
            "{:.0} N m: r² {:.3} ± {:.3}, RMSE {:.2} ± {:.2} N m",
            c.crank_torque, stats[0].0, stats[0].1, stats[1].0, stats[1].1
        ));
        for k in 0..2 {
            scores[k].push((l as f64, stats[k]));
        }
    }
    let line = |k: usize, name: &str| {
        Line::points(name, scores[k].iter().map(|(x, (m, _))| (*x, *m)).collect(), BLACK, Marker::Square)
            .errors(scores[k].iter().map(|(_, (_, e))| *e).collect())
    };
    let file = options.out_dir.join("fig_2_12_moment_scores.svg");
    panels(
        &file,
        "Figure 2-12: r² (A) and RMSE (B) between AT moment and net ankle moment at four crank loads - SYNTHETIC lab (mean ± SE over Table 2-1 subjects)",
        2,
        &[
            Panel::new("A: r²", "crank load", "r²", vec![line(0, "r² ± SE")]).categories(load_labels()),
            Panel::new("B: RMSE", "crank load", "RMSE (N m)", vec![line(1, "RMSE ± SE")])
                .categories(load_labels()),
        ],
    )?;
    Ok(Report { name: "fig_2_12", title: "Moment scores by load".into(), file, lines, values: Vec::new() })
}

/// Figure 2-15: the net ankle moment over a crank cycle at four loads, mean ± SE over
/// subjects (SYNTHETIC).
pub fn fig_2_15(options: &Options) -> FigureResult {
    let (panel, means) =
        super::chapter2::by_load_panel("", "net ankle moment (N m)", |t| Ok(t.net_moment.clone()))?;
    let mut lines =
        vec!["SYNTHETIC chapter 2 lab: peak of the mean net ankle moment (N m) per load".to_string()];
    for (c, mean) in CHAPTER_2_CONDITIONS.iter().zip(&means) {
        lines.push(format!("{:.0} N m: {:.1}", c.crank_torque, mean.iter().cloned().fold(0.0, f64::max)));
    }
    let file = options.out_dir.join("fig_2_15_net_moment_with_load.svg");
    panels(
        &file,
        "Figure 2-15: net ankle moment over a crank cycle at four loads, 80 r.p.m. - SYNTHETIC lab (mean, dotted ± SE, over Table 2-1 subjects)",
        1,
        &[panel],
    )?;
    Ok(Report {
        name: "fig_2_15",
        title: "Net ankle moment with load".into(),
        file,
        lines,
        values: Vec::new(),
    })
}
