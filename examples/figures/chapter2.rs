//! Figures 2-2, 2-4 to 2-8 and 2-10: the SYNTHETIC chapter 2 lab's kinematics,
//! muscle paths (OpenSim's Rajagopal model scaled to Table 2-1's subjects), AT
//! strains and EMG.

use super::chapter1_2::{chapter_2_lab, cycle_mean, load_labels};
use super::plot::{BLACK, BLUE, GREEN, GREY, Line, Marker, ORANGE, PURPLE, Panel, RED, SKY, panels};
use super::{FigureResult, Options, Report, mean_se};
use musculotendon::achilles::{THESIS_TOE_FORCE_THRESHOLD, TricepsSurae, two_segment_fit};
use musculotendon::synthetic::{
    ACHILLES_CADENCE_RPM, AnkleMuscle, ScaledLeg, THESIS_SPECIFIC_TENSION, achilles_emg,
};
use musculotendon::thesis::{CHAPTER_2_CONDITIONS, TABLE_2_1};

const LOAD_COLOURS: [super::plot::Colour; 4] = [BLUE, GREEN, ORANGE, RED];
const CYCLE: usize = 360;

/// Mean (solid) and ± SE (dotted) over subjects of one series per subject, against crank angle.
fn mean_se_lines(
    label: &str,
    per_subject: &[Vec<f64>],
    colour: super::plot::Colour,
) -> musculotendon::Result<(Vec<Line>, Vec<f64>)> {
    let stats = musculotendon::cycle::cycle_statistics(per_subject)?;
    let mean = stats.mean;
    let se = stats.standard_error.unwrap_or_else(|| vec![0.0; mean.len()]);
    let series = |f: &dyn Fn(usize) -> f64| (0..mean.len()).map(|i| (i as f64, f(i))).collect::<Vec<_>>();
    Ok((
        vec![
            Line::new(label, series(&|i| mean[i]), colour),
            Line::new("", series(&|i| mean[i] + se[i]), colour).dotted(),
            Line::new("", series(&|i| mean[i] - se[i]), colour).dotted(),
        ],
        mean,
    ))
}

/// A quantity's first crank cycle per load and subject of the chapter 2 lab: `[load][subject]`.
fn by_load(
    quantity: impl Fn(&musculotendon::synthetic::AchillesTrial) -> musculotendon::Result<Vec<f64>>,
) -> musculotendon::Result<Vec<Vec<Vec<f64>>>> {
    let lab = chapter_2_lab()?;
    (0..CHAPTER_2_CONDITIONS.len())
        .map(|l| lab.iter().map(|s| Ok(quantity(&s[l].trial)?[..CYCLE].to_vec())).collect())
        .collect()
}

/// One panel of `[load][subject]` series: mean ± SE over subjects at each load, against
/// crank angle; and the means.
fn load_panel(
    title: &str,
    y_label: &str,
    data: &[Vec<Vec<f64>>],
) -> musculotendon::Result<(Panel, Vec<Vec<f64>>)> {
    let mut plot = Vec::new();
    let mut means = Vec::new();
    for ((c, per), colour) in CHAPTER_2_CONDITIONS.iter().zip(data).zip(LOAD_COLOURS) {
        let (lines, mean) = mean_se_lines(&format!("{:.0} N m", c.crank_torque), per, colour)?;
        plot.extend(lines);
        means.push(mean);
    }
    Ok((Panel::new(title, "crank angle (°)", y_label, plot).crank_angle(), means))
}

/// [`load_panel`] of [`by_load`]`(quantity)`.
pub(super) fn by_load_panel(
    title: &str,
    y_label: &str,
    quantity: impl Fn(&musculotendon::synthetic::AchillesTrial) -> musculotendon::Result<Vec<f64>>,
) -> musculotendon::Result<(Panel, Vec<Vec<f64>>)> {
    load_panel(title, y_label, &by_load(quantity)?)
}

fn degrees(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

fn extremes(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)))
}

/// Figure 2-2: a representative subject's raw EMG, normalised intensities, pedal forces
/// and joint angles over five crank cycles at the low and high loads (SYNTHETIC).
pub fn fig_2_2(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let rate = 2000.0;
    let period = 60.0 / ACHILLES_CADENCE_RPM;
    let mut cells: Vec<Panel> = Vec::new();
    let mut lines = vec!["SYNTHETIC subject 1 of Table 2-1, five crank cycles at 80 r.p.m.".to_string()];
    let mut rows: [Vec<Panel>; 4] = Default::default();
    for (k, l) in [0usize, 3].into_iter().enumerate() {
        let t = &lab[0][l].trial;
        let c = &CHAPTER_2_CONDITIONS[l];
        let side = ["low", "high"][k];
        let time: Vec<f64> = (0..t.crank_angle.len()).map(|i| i as f64 * period / CYCLE as f64).collect();
        let along = |v: &[f64]| time.iter().cloned().zip(v.iter().cloned()).collect::<Vec<_>>();
        // Raw EMG, 2 kHz, each muscle offset by 2 mV (every 4th sample drawn).
        let muscles = [
            ("TA", AnkleMuscle::TibialisAnterior, ORANGE),
            ("SOL", AnkleMuscle::Soleus, GREY),
            ("MG", AnkleMuscle::MedialGastrocnemius, RED),
            ("LG", AnkleMuscle::LateralGastrocnemius, BLUE),
        ];
        let mut emg = Vec::new();
        for (m, (name, muscle, colour)) in muscles.iter().enumerate() {
            let raw = achilles_emg(t, *muscle, rate, 7 + m as u64)?;
            let offset = 6.0 - 2.0 * m as f64;
            emg.push(Line::new(
                &format!("{name} (+{offset:.0} mV)"),
                raw.iter().enumerate().step_by(4).map(|(i, v)| (i as f64 / rate, v * 1e3 + offset)).collect(),
                *colour,
            ));
            let rms = (raw.iter().map(|v| v * v).sum::<f64>() / raw.len() as f64).sqrt();
            lines.push(format!(
                "{side} load ({:.0} N m): {name} EMG r.m.s. {:.3} mV",
                c.crank_torque,
                rms * 1e3
            ));
        }
        rows[0].push(
            Panel::new(
                &format!("{}: raw EMG, {side} load ({:.0} N m)", ["A", "B"][k], c.crank_torque),
                "time (s)",
                "EMG (mV, offset)",
                emg,
            )
            .y_range(-3.0, 9.0),
        );
        rows[1].push(
            Panel::new(
                "normalised EMG intensity",
                "time (s)",
                "intensity (max effort = 1)",
                vec![
                    Line::new("MG", along(&t.intensity.medial_gastrocnemius), RED),
                    Line::new("LG", along(&t.intensity.lateral_gastrocnemius), BLUE),
                    Line::new("SOL", along(&t.intensity.soleus), GREY),
                ],
            )
            .y_range(0.0, 1.0),
        );
        rows[2].push(
            Panel::new(
                "pedal reaction forces",
                "time (s)",
                "force (N)",
                vec![
                    Line::new("effective (normal to the crank)", along(&t.effective_pedal_force), RED),
                    Line::new("ineffective (radial)", along(&t.radial_pedal_force), BLUE),
                ],
            )
            .y_range(-200.0, 600.0),
        );
        let knee: Vec<f64> = t.knee_flexion.iter().map(|k| -k.to_degrees()).collect();
        rows[3].push(
            Panel::new(
                "joint angles (extension and dorsiflexion positive)",
                "time (s)",
                "angle (°)",
                vec![
                    Line::new("knee (−flexion)", along(&knee), BLACK),
                    Line::new("ankle (dorsiflexion)", along(&degrees(&t.ankle_dorsiflexion)), PURPLE),
                ],
            )
            .y_range(-130.0, 20.0),
        );
        let peak = extremes(&t.effective_pedal_force).1;
        lines.push(format!(
            "{side} load: peak effective pedal force {peak:.0} N; knee flexion {:.0}–{:.0}°, ankle {:.0} to {:.0}°",
            extremes(&degrees(&t.knee_flexion)).0,
            extremes(&degrees(&t.knee_flexion)).1,
            extremes(&degrees(&t.ankle_dorsiflexion)).0,
            extremes(&degrees(&t.ankle_dorsiflexion)).1
        ));
    }
    for row in rows {
        cells.extend(row);
    }
    let file = options.out_dir.join("fig_2_2_experimental_data.svg");
    panels(
        &file,
        "Figure 2-2: raw EMG (TA, SOL, MG, LG), normalised EMG intensities, pedal reaction forces and knee and ankle angles over five crank cycles at the low (14 N m, left) and high (44 N m, right) loads - SYNTHETIC subject (Table 2-1 subject 1)",
        2,
        &cells,
    )?;
    Ok(Report {
        name: "fig_2_2",
        title: "Experimental data, low and high load".into(),
        file,
        lines,
        values: Vec::new(),
    })
}

/// Figure 2-4: plantarflexion moment arms of MG, LG and SOL against ankle angle, and MG's
/// during cycling, for the subjects with the shortest and longest (OpenSim's Rajagopal
/// model scaled to Table 2-1; the cycling part SYNTHETIC).
pub fn fig_2_4(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    // Each subject's peak moment arms during cycling, averaged over loads.
    let peak = |s: usize, pick: &dyn Fn(&TricepsSurae<Vec<f64>>) -> &Vec<f64>| -> f64 {
        (0..CHAPTER_2_CONDITIONS.len()).map(|l| extremes(pick(&lab[s][l].trial.moment_arms)).1).sum::<f64>()
            / CHAPTER_2_CONDITIONS.len() as f64
    };
    let mg_peaks: Vec<f64> = (0..lab.len()).map(|s| peak(s, &|m| &m.medial_gastrocnemius)).collect();
    let shortest = (0..lab.len()).min_by(|&a, &b| mg_peaks[a].total_cmp(&mg_peaks[b])).unwrap_or(0);
    let longest = (0..lab.len()).max_by(|&a, &b| mg_peaks[a].total_cmp(&mg_peaks[b])).unwrap_or(0);
    let mut lines = vec![
        "Rajagopal et al. (2016) model scaled to Table 2-1's subjects; moment arms at 50° knee flexion against ankle angle".to_string(),
    ];
    let knee = 50f64.to_radians();
    let ankles: Vec<f64> = (0..=50).map(|i| -30.0 + i as f64).collect();
    let muscles = [
        ("A: MG", AnkleMuscle::MedialGastrocnemius),
        ("B: LG", AnkleMuscle::LateralGastrocnemius),
        ("C: SOL", AnkleMuscle::Soleus),
    ];
    let mut cells = Vec::new();
    for (title, muscle) in muscles {
        let mut series = Vec::new();
        for (who, s, colour) in [("shortest", shortest, GREY), ("longest", longest, BLACK)] {
            let leg = ScaledLeg::new(TABLE_2_1[s].height, TABLE_2_1[s].mass)?;
            series.push(Line::new(
                &format!("subject {} ({who})", TABLE_2_1[s].subject),
                ankles
                    .iter()
                    .map(|&a| (a, 100.0 * leg.length_and_plantarflexion_arm(muscle, knee, a.to_radians()).1))
                    .collect(),
                colour,
            ));
        }
        cells.push(Panel::new(
            title,
            "ankle angle (°, dorsiflexion positive)",
            "plantarflexion moment arm (cm)",
            series,
        ));
    }
    // D: MG moment arm during cycling, each subject's mean over cycles and loads.
    let mut d = Vec::new();
    for (who, s, colour) in [("shortest", shortest, GREY), ("longest", longest, BLACK)] {
        let arms: Vec<f64> = lab[s]
            .iter()
            .flat_map(|load| load.trial.moment_arms.medial_gastrocnemius.iter().copied())
            .collect();
        let mean = cycle_mean(&arms)?;
        d.push(Line::new(
            &format!("subject {} ({who})", TABLE_2_1[s].subject),
            mean.iter().enumerate().map(|(i, v)| (i as f64, 100.0 * v)).collect(),
            colour,
        ));
    }
    cells.push(
        Panel::new("D: MG during cycling", "crank angle (°)", "plantarflexion moment arm (cm)", d)
            .crank_angle(),
    );
    let thesis = [("MG", 4.6, 0.12), ("LG", 4.8, 0.12), ("SOL", 4.7, 0.13)];
    let mut values = Vec::new();
    for (k, (name, quoted, quoted_se)) in thesis.into_iter().enumerate() {
        let pick: &dyn Fn(&TricepsSurae<Vec<f64>>) -> &Vec<f64> = match k {
            0 => &|m| &m.medial_gastrocnemius,
            1 => &|m| &m.lateral_gastrocnemius,
            _ => &|m| &m.soleus,
        };
        let peaks: Vec<f64> = (0..lab.len()).map(|s| 100.0 * peak(s, pick)).collect();
        let (m, se) = mean_se(&peaks)?;
        lines.push(format!(
            "peak {name} moment arm during cycling: {m:.2} ± {se:.2} cm (thesis {quoted} ± {quoted_se} cm)"
        ));
        values.push((format!("peak_{}_cm", name.to_lowercase()), m));
    }
    lines.push(format!(
        "shortest: subject {} ({:.2} m), longest: subject {} ({:.2} m)",
        TABLE_2_1[shortest].subject,
        TABLE_2_1[shortest].height,
        TABLE_2_1[longest].subject,
        TABLE_2_1[longest].height
    ));
    let file = options.out_dir.join("fig_2_4_moment_arms.svg");
    panels(
        &file,
        "Figure 2-4: plantarflexion moment arms of MG (A), LG (B) and SOL (C) against ankle angle (knee 50° flexed) and of MG during cycling (D, mean of cycles and loads) - OpenSim's Rajagopal (2016) model scaled by height to the subjects with the shortest and longest; the cycling kinematics SYNTHETIC",
        2,
        &cells,
    )?;
    Ok(Report { name: "fig_2_4", title: "Plantarflexion moment arms".into(), file, lines, values })
}

/// A box (median, interquartile range, range) at `x` of half-width `w`, as lines.
fn box_plot(label: &str, x: f64, w: f64, values: &[f64], colour: super::plot::Colour) -> Vec<Line> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let at = p * (v.len() - 1) as f64;
        let (i, f) = (at.floor() as usize, at.fract());
        v[i] + f * (v[(i + 1).min(v.len() - 1)] - v[i])
    };
    let (lo, q1, median, q3, hi) = (v[0], q(0.25), q(0.5), q(0.75), v[v.len() - 1]);
    vec![
        Line::new(label, vec![(x - w, q1), (x + w, q1), (x + w, q3), (x - w, q3), (x - w, q1)], colour),
        Line::new("", vec![(x - w, median), (x + w, median)], colour),
        Line::new("", vec![(x, q3), (x, hi)], colour),
        Line::new("", vec![(x, q1), (x, lo)], colour),
        Line::new("", vec![(x - 0.5 * w, hi), (x + 0.5 * w, hi)], colour),
        Line::new("", vec![(x - 0.5 * w, lo), (x + 0.5 * w, lo)], colour),
    ]
}

/// The isometric protocol's ankle angles (dorsiflexion positive), degrees, at 50° knee flexion (2.2.1).
const ISOMETRIC_ANKLES: [f64; 4] = [5.0, 0.0, -10.0, -20.0];

/// Figure 2-5: maximum isometric plantarflexion moments of all eight plantarflexors and of
/// the triceps surae at the isometric tests' angles, box plots over Table 2-1's subjects
/// (OpenSim's Rajagopal model scaled by Handsfield et al.'s volumes, 225 kPa: EXACT
/// given the model).
pub fn fig_2_5(options: &Options) -> FigureResult {
    let knee = 50f64.to_radians();
    let legs = TABLE_2_1
        .iter()
        .map(|s| ScaledLeg::new(s.height, s.mass))
        .collect::<musculotendon::Result<Vec<_>>>()?;
    let mut plot = Vec::new();
    let mut lines = vec![
        "max isometric plantarflexion moment (N m) at 50° knee flexion, range over 10 subjects; triceps surae share".to_string(),
    ];
    let mut shares = Vec::new();
    for (k, &ankle) in ISOMETRIC_ANKLES.iter().enumerate() {
        let a = ankle.to_radians();
        let all: Vec<f64> = legs
            .iter()
            .map(|leg| {
                leg.max_isometric_moment(AnkleMuscle::is_plantarflexor, knee, a, THESIS_SPECIFIC_TENSION)
            })
            .collect();
        let ts: Vec<f64> = legs
            .iter()
            .map(|leg| {
                leg.max_isometric_moment(AnkleMuscle::is_triceps_surae, knee, a, THESIS_SPECIFIC_TENSION)
            })
            .collect();
        plot.extend(box_plot(
            if k == 0 { "all plantarflexors" } else { "" },
            k as f64 - 0.17,
            0.13,
            &all,
            BLUE,
        ));
        plot.extend(box_plot(
            if k == 0 { "triceps surae (MG, LG, SOL)" } else { "" },
            k as f64 + 0.17,
            0.13,
            &ts,
            RED,
        ));
        let share: Vec<f64> = ts.iter().zip(&all).map(|(t, a)| t / a).collect();
        let (lo, hi) = extremes(&share);
        shares.extend(share);
        let (a_lo, a_hi) = extremes(&all);
        let (t_lo, t_hi) = extremes(&ts);
        lines.push(format!(
            "ankle {ankle:+.0}°: all {a_lo:.0}–{a_hi:.0}, triceps surae {t_lo:.0}–{t_hi:.0}; share {:.1}–{:.1} %",
            100.0 * lo,
            100.0 * hi
        ));
    }
    let (mean_share, _) = mean_se(&shares)?;
    lines.push(format!(
        "triceps surae share over angles and subjects: {:.1} % (thesis ≈ 91 %)",
        100.0 * mean_share
    ));
    let file = options.out_dir.join("fig_2_5_isometric_moments.svg");
    panels(
        &file,
        "Figure 2-5: maximum isometric plantarflexion moments of all plantarflexors (blue) and of the triceps surae (red) at the isometric tests' angles (knee 50° flexed), box plots (median, IQR, range) over Table 2-1's 10 subjects - OpenSim's Rajagopal (2016) model scaled by height, Handsfield et al. (2014) volumes, 225 kPa",
        1,
        &[Panel::new("", "ankle angle (dorsiflexion positive)", "max isometric moment (N m)", plot)
            .categories(ISOMETRIC_ANKLES.iter().map(|a| format!("{a:+.0}°")).collect())],
    )?;
    Ok(Report {
        name: "fig_2_5",
        title: "Isometric moments, all plantarflexors vs triceps surae".into(),
        file,
        lines,
        values: vec![("triceps_surae_share".into(), mean_share)],
    })
}

/// Figure 2-6: one subject's AT force-length curve from "inverse dynamics" forces
/// (0.91 × net moment / moment arm) and tracked AT lengths while the tendon lengthens
/// (315° to 100°), with the two-segment fit at 120 N (SYNTHETIC).
pub fn fig_2_6(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let subject = &TABLE_2_1[0];
    let t = &lab[0][3].trial;
    let mut length = Vec::new();
    let mut force = Vec::new();
    for i in 0..t.crank_angle.len() {
        let deg = t.crank_angle[i].to_degrees();
        if deg >= 315.0 || deg <= 100.0 {
            length.push(t.tendon_length[i]);
            force.push(
                musculotendon::achilles::THESIS_TRICEPS_SURAE_SHARE * t.net_moment[i] / t.moment_arm[i],
            );
        }
    }
    let fit = two_segment_fit(&length, &force, THESIS_TOE_FORCE_THRESHOLD)?;
    // The inverse-dynamics force carries the model's moment-arm error: F r_true / r_model.
    let arm_ratio = t.true_moment_arm[0] / t.moment_arm[0];
    let mm = |l: f64| 1e3 * l;
    let points: Vec<(f64, f64)> =
        length.iter().zip(&force).filter(|(_, f)| **f > 0.0).map(|(l, f)| (mm(*l), *f)).collect();
    let (l_lo, l_hi) = extremes(&points.iter().map(|p| p.0).collect::<Vec<_>>());
    let toe_end = fit.linear_start_length;
    let toe =
        vec![(mm(fit.toe_start_length), 0.0), (mm(toe_end), fit.toe.slope * toe_end + fit.toe.intercept)];
    let linear_end = l_hi / 1e3;
    let linear = vec![
        (mm(toe_end), fit.linear.slope * toe_end + fit.linear.intercept),
        (mm(linear_end), fit.linear.slope * linear_end + fit.linear.intercept),
    ];
    let file = options.out_dir.join("fig_2_6_force_length_fit.svg");
    panels(
        &file,
        "Figure 2-6: AT force (0.91 × net ankle moment / moment arm) against tracked AT length while lengthening (315° to 100°), high load, with the two-segment fit split at 120 N: toe region (solid) and linear region (dashed) - SYNTHETIC subject (Table 2-1 subject 1)",
        1,
        &[Panel::new(
            "",
            "AT length (mm)",
            "AT force (N)",
            vec![
                Line::points("inverse dynamics and ultrasound", points, GREY, Marker::Circle).hollow(),
                Line::new("toe region fit", toe, RED),
                Line::new("linear region fit", linear, RED).dashed(),
            ],
        )
        .x_range(l_lo - 1.0, l_hi + 1.0)],
    )?;
    let lines = vec![
        format!(
            "subject 1, 44 N m: k_SEE,T {:.1} N/mm, k_SEE {:.1} N/mm, l_0,AT,toe {:.1} mm, l_0,AT,linear {:.1} mm",
            fit.toe_stiffness / 1e3,
            fit.linear_stiffness / 1e3,
            mm(fit.toe_start_length),
            mm(fit.linear_start_length)
        ),
        format!(
            "Table 2-1 (inverse dynamics): k_SEE,T {:.1}, k_SEE {:.1} N/mm, l_0 {:.1}, l_0,linear {:.1} mm; lab truth: k_SEE {:.1} N/mm at the MTJ × c_e {:.2} × moment-arm error {:.3} = {:.1} N/mm",
            subject.toe_stiffness_inverse_dynamics / 1e3,
            subject.stiffness_inverse_dynamics / 1e3,
            mm(subject.slack_length_inverse_dynamics),
            mm(subject.linear_length_inverse_dynamics),
            t.true_stiffness / 1e3,
            t.excitation_scale,
            arm_ratio,
            t.true_stiffness / 1e3 * t.excitation_scale * arm_ratio
        ),
    ];
    Ok(Report {
        name: "fig_2_6",
        title: "AT force-length fit".into(),
        file,
        lines,
        values: vec![
            ("linear_stiffness".into(), fit.linear_stiffness),
            ("toe_stiffness".into(), fit.toe_stiffness),
            ("apparent_stiffness".into(), t.true_stiffness * t.excitation_scale * arm_ratio),
        ],
    })
}

/// AT strain (l − l0)/l0 over a trial, l0 the slack length at 310° (the crate's estimate).
fn at_strain(t: &musculotendon::synthetic::AchillesTrial) -> musculotendon::Result<Vec<f64>> {
    let slack = musculotendon::achilles::slack_length_from_cycling(
        &t.crank_angle,
        &t.tendon_length,
        musculotendon::thesis::SLACK_CRANK_ANGLE,
    )?;
    Ok(t.tendon_length.iter().map(|l| (l - slack) / slack).collect())
}

/// Figure 2-7: AT strain over the crank cycle, by phase (A), and at the four loads, mean ±
/// SE over subjects (B) (SYNTHETIC).
pub fn fig_2_7(options: &Options) -> FigureResult {
    let strains = by_load(|t| Ok(at_strain(t)?.iter().map(|x| 100.0 * x).collect()))?;
    let (b, means) = load_panel("B: by load (mean, dotted ± SE)", "AT strain (%)", &strains)?;
    // A: the high load's mean, by phase.
    let high = &means[3];
    let phase = |from: usize, to: usize| (from..=to).map(|d| (d as f64, high[d % CYCLE])).collect::<Vec<_>>();
    let a = Panel::new(
        "A: phases (high load mean)",
        "crank angle (°)",
        "AT strain (%)",
        vec![
            Line::new("stretching (315° to 100°)", phase(315, 360), BLACK),
            Line::new("", phase(0, 100), BLACK),
            Line::new("shortening (to 215°)", phase(100, 215), SKY),
            Line::new("below slack (215° to 315°)", phase(215, 315), GREY),
        ],
    )
    .crank_angle();
    let mut lines =
        vec!["SYNTHETIC chapter 2 lab: peak AT strain (%), mean [range] over 10 subjects".to_string()];
    let mut values = Vec::new();
    for (l, c) in CHAPTER_2_CONDITIONS.iter().enumerate() {
        let peaks: Vec<f64> = strains[l].iter().map(|s| extremes(s).1).collect();
        let (m, _) = mean_se(&peaks)?;
        let (lo, hi) = extremes(&peaks);
        lines.push(format!("{:.0} N m: {m:.1} [{lo:.1}, {hi:.1}]", c.crank_torque));
        values.push((format!("peak_strain_{l}"), m));
    }
    lines.push("thesis: 3 % (2–4.7) at the lowest load, more than 5 % (4–7.3) at the highest".into());
    let file = options.out_dir.join("fig_2_7_at_strain.svg");
    panels(
        &file,
        "Figure 2-7: AT strain over the crank cycle by phase (A) and at four crank loads (B, mean and ± SE over Table 2-1's subjects), 80 r.p.m. - SYNTHETIC lab",
        2,
        &[a, b],
    )?;
    Ok(Report { name: "fig_2_7", title: "AT strain".into(), file, lines, values })
}

/// Figure 2-8: knee angle, ankle angle and MG MTU strain (relative to 310°) at four loads,
/// mean ± SE over subjects (SYNTHETIC kinematics, OpenSim paths).
pub fn fig_2_8(options: &Options) -> FigureResult {
    let (a, knee) = by_load_panel("A: knee", "knee flexion (°)", |t| Ok(degrees(&t.knee_flexion)))?;
    let (b, ankle) = by_load_panel("B: ankle", "ankle angle (°, dorsiflexion positive)", |t| {
        Ok(degrees(&t.ankle_dorsiflexion))
    })?;
    let (c, strain) = by_load_panel("C: MG MTU", "MG MTU strain (%, from 310°)", |t| {
        let l = &t.mtu_length.medial_gastrocnemius;
        let reference = l[310];
        Ok(l.iter().map(|v| 100.0 * (v - reference) / reference).collect())
    })?;
    let mut lines = vec!["SYNTHETIC chapter 2 lab, mean over 10 subjects: range per load".to_string()];
    for (l, cnd) in CHAPTER_2_CONDITIONS.iter().enumerate() {
        let (k0, k1) = extremes(&knee[l]);
        let (a0, a1) = extremes(&ankle[l]);
        let (s0, s1) = extremes(&strain[l]);
        lines.push(format!(
            "{:.0} N m: knee flexion {k0:.1}–{k1:.1}°, ankle {a0:.1} to {a1:.1}°, MG MTU strain {s0:.2} to {s1:.2} %",
            cnd.crank_torque
        ));
    }
    let file = options.out_dir.join("fig_2_8_kinematics.svg");
    panels(
        &file,
        "Figure 2-8: knee angle (A), ankle angle (B) and MG MTU strain from its length at 310° (C) at four crank loads, 80 r.p.m. (mean and ± SE over Table 2-1's subjects) - SYNTHETIC pedalling linkage, OpenSim's Rajagopal (2016) MG path",
        3,
        &[a, b, c],
    )?;
    Ok(Report { name: "fig_2_8", title: "Kinematics and MTU strain".into(), file, lines, values: Vec::new() })
}

/// Figure 2-10: normalised EMG intensities of MG, LG and SOL at four loads (mean ± SE) and
/// their relative intensities by load (SYNTHETIC).
pub fn fig_2_10(options: &Options) -> FigureResult {
    let lab = chapter_2_lab()?;
    let (a, _) =
        by_load_panel("A: MG", "normalised intensity", |t| Ok(t.intensity.medial_gastrocnemius.clone()))?;
    let (b, _) =
        by_load_panel("B: LG", "normalised intensity", |t| Ok(t.intensity.lateral_gastrocnemius.clone()))?;
    let (c, _) = by_load_panel("C: SOL", "normalised intensity", |t| Ok(t.intensity.soleus.clone()))?;
    let mut d = Vec::new();
    let mut lines =
        vec!["SYNTHETIC chapter 2 lab: each muscle's share of the three's mean intensity, mean ± SE over 10 subjects".to_string()];
    let names = [("MG", RED), ("LG", BLUE), ("SOL", GREY)];
    let mut values = Vec::new();
    for (k, (name, colour)) in names.into_iter().enumerate() {
        let mut points = Vec::new();
        let mut errors = Vec::new();
        for l in 0..CHAPTER_2_CONDITIONS.len() {
            let shares: Vec<f64> = lab
                .iter()
                .map(|s| {
                    let m = s[l].trial.mean_intensity.to_array();
                    m[k] / (m[0] + m[1] + m[2])
                })
                .collect();
            let (mean, se) = mean_se(&shares)?;
            points.push((l as f64 + 0.2 * (k as f64 - 1.0), mean));
            errors.push(se);
            values.push((format!("share_{}_{l}", name.to_lowercase()), mean));
        }
        lines.push(format!(
            "{name}: {}",
            points
                .iter()
                .zip(&errors)
                .map(|(p, e)| format!("{:.2} ± {:.2}", p.1, e))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        d.push(Line::points(name, points, colour, Marker::Square).errors(errors));
    }
    let d = Panel::new("D: relative intensity", "crank load", "share of MG + LG + SOL intensity", d)
        .categories(load_labels())
        .y_range(0.0, 0.6);
    let file = options.out_dir.join("fig_2_10_emg_intensities.svg");
    panels(
        &file,
        "Figure 2-10: normalised EMG intensities of MG (A), LG (B) and SOL (C) at four crank loads, 80 r.p.m. (mean and ± SE over Table 2-1's subjects), and each muscle's share of their summed intensity by load (D, mean ± SE) - SYNTHETIC lab",
        2,
        &[a, b, c, d],
    )?;
    Ok(Report { name: "fig_2_10", title: "EMG intensities".into(), file, lines, values })
}
