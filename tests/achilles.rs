//! In vivo Achilles tendon force (chapter 2, Eq. 2-1, 2-2; 3.2.5): Table 2-1,
//! section 2.4's numbers, fits on synthetic ramps, c_e, slack length across the
//! wrap, Fisher's exact test, and the 3D pipeline.

use approx::assert_relative_eq;
use musculotendon::achilles::*;
use musculotendon::prelude::*;
use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::{PI, TAU};

/// Table 2-1 (female cyclists): AT slack length and AT length at the start of the
/// linear region (310° method), mm; linear stiffness (isometric), N/mm; F_max, N.
const TABLE_2_1: [(f64, f64, f64, f64); 10] = [
    (180.0, 181.9, 203.0, 3650.0),
    (218.5, 220.8, 170.1, 3450.0),
    (172.9, 174.7, 163.8, 3569.0),
    (196.9, 198.9, 153.3, 3355.0),
    (217.3, 219.5, 130.2, 3123.0),
    (181.3, 183.2, 149.1, 2965.0),
    (225.3, 227.6, 173.3, 4170.0),
    (201.1, 203.2, 121.2, 3803.0),
    (193.0, 195.0, 158.4, 3889.0),
    (164.6, 166.3, 224.8, 3384.0),
];

#[test]
fn table_2_1_linear_length_is_1_0103_slack_for_every_subject() {
    for (slack, linear, k, _) in TABLE_2_1 {
        let at = PiecewiseLinearTendon::with_thesis_toe(slack * 1e-3, k * 1e3).unwrap();
        assert!(
            (at.toe_end_length() * 1e3 - linear).abs() <= 0.1,
            "slack {slack}: {}",
            at.toe_end_length() * 1e3
        );
    }
}

#[test]
fn eq_2_1_shape() {
    let at = PiecewiseLinearTendon::with_thesis_toe(0.1951, THESIS_GROUP_STIFFNESS).unwrap();
    let (l0, l1) = (at.slack_length(), at.toe_end_length());
    for l in [0.0, 0.1, l0 * 0.999, l0] {
        assert_eq!(at.force(l), 0.0);
        assert_eq!(at.stiffness(l), 0.0);
    }
    // Continuous at both breaks: the one-sided limits agree to the slope × step.
    let h = 1e-9;
    assert!((at.force(l0 + h) - at.force(l0)).abs() <= THESIS_TOE_STIFFNESS * h * 1.01);
    assert!((at.force(l1 + h) - at.force(l1)).abs() <= THESIS_GROUP_STIFFNESS * h * 1.01);
    assert_relative_eq!(at.force(l1), THESIS_TOE_STIFFNESS * THESIS_TOE_STRAIN * l0, max_relative = 1e-12);
    // Piecewise-constant stiffness, equal to the finite-difference slope inside each region.
    for (l, k) in [(0.5 * (l0 + l1), THESIS_TOE_STIFFNESS), (l1 + 0.003, THESIS_GROUP_STIFFNESS)] {
        assert_eq!(at.stiffness(l), k);
        assert_relative_eq!((at.force(l + 1e-6) - at.force(l - 1e-6)) / 2e-6, k, max_relative = 1e-6);
    }
}

#[test]
fn section_2_4_force_changes() {
    // Mean slack 195.1 mm, group stiffness 165 N/mm: −0.47 % → +151 N, +0.62 % → −199 N, 0.10 % → 32 N.
    // (The thesis rounds 199.6 N down; each quoted value is within 1 N.)
    for (percent, quoted) in [(-0.47, 151.0), (0.62, -199.0), (0.10, -32.0)] {
        let shift = percent / 100.0 * 0.1951;
        let df = linear_onset_shift_force_change(THESIS_GROUP_STIFFNESS, shift).unwrap();
        assert!((df - quoted).abs() < 1.0, "{percent} %: {df} N vs {quoted} N");
    }
    // Eq. 2-1 itself moves the toe region too: −(k (1 + ε) − k_toe ε) Δl0 in the linear region.
    let at = PiecewiseLinearTendon::with_thesis_toe(0.1951, THESIS_GROUP_STIFFNESS).unwrap();
    let dl0 = -0.0047 * 0.1951;
    let exact = slack_change_force_change(&at, 0.203, dl0).unwrap();
    let slope = THESIS_GROUP_STIFFNESS * (1.0 + THESIS_TOE_STRAIN) - THESIS_TOE_STIFFNESS * THESIS_TOE_STRAIN;
    assert_relative_eq!(exact, -slope * dl0, max_relative = 1e-9);
}

#[test]
fn emg_scale_factor_reflects_relative_excitation() {
    // PCSA fractions from volumes and fibre lengths (MG, LG, SOL).
    let areas = TricepsSurae {
        medial_gastrocnemius: pcsa(320e-6, 0.052).unwrap(),
        lateral_gastrocnemius: pcsa(180e-6, 0.06).unwrap(),
        soleus: pcsa(550e-6, 0.036).unwrap(),
    };
    let fractions = areas.fractions().unwrap();
    // Excitations from normalised intensity: ê = sqrt(mean).
    let intensity = [0.16, 0.36, 0.25, 0.09];
    let e = trial_excitation(&intensity).unwrap();
    assert_relative_eq!(e, (0.86f64 / 4.0).sqrt(), epsilon = 1e-15);
    let equal = TricepsSurae { medial_gastrocnemius: e, lateral_gastrocnemius: e, soleus: e };
    assert_relative_eq!(emg_scale_factor(&equal, &fractions).unwrap(), 1.0, epsilon = 1e-12);
    let quiet_soleus = TricepsSurae { soleus: 0.5 * e, ..equal };
    let c_e = emg_scale_factor(&quiet_soleus, &fractions).unwrap();
    assert_relative_eq!(c_e, 1.0 - 0.5 * fractions.soleus, epsilon = 1e-12);
    assert!(c_e < 1.0);
    // Applied to the force: it goes down.
    let at = PiecewiseLinearTendon::with_thesis_toe(0.2, 165_000.0).unwrap();
    let l = [0.19, 0.205, 0.21];
    let unscaled = scaled_tendon_force(&at, &l, 1.0).unwrap();
    let scaled = scaled_tendon_force(&at, &l, c_e).unwrap();
    assert!(scaled[2] < unscaled[2]);
    assert_relative_eq!(scaled[2], c_e * unscaled[2], max_relative = 1e-15);
}

#[test]
fn muscle_specific_stiffness_shares_by_f_max() {
    // Table 3-1 subject 1 (Table 2-2 subject 1): LG 674 N, MG 1179 N, triceps surae 4211 N, 202.7 N/mm.
    let k_lg = muscle_specific_stiffness(202_700.0, 674.0, 4211.0).unwrap();
    let k_mg = muscle_specific_stiffness(202_700.0, 1179.0, 4211.0).unwrap();
    assert_relative_eq!(k_mg / k_lg, 1179.0 / 674.0, max_relative = 1e-12);
    assert_relative_eq!(k_mg, 56_750.0, max_relative = 1e-3);
    // The same toe stiffness for both.
    let lg = PiecewiseLinearTendon::with_thesis_toe(0.2, k_lg).unwrap();
    let mg = PiecewiseLinearTendon::with_thesis_toe(0.2, k_mg).unwrap();
    assert_eq!(lg.toe_stiffness(), mg.toe_stiffness());
}

/// A deterministic pseudo-random sequence in [−1, 1] (no RNG dependency).
fn noise(i: usize, seed: u64) -> f64 {
    let mut x =
        (i as u64).wrapping_mul(6364136223846793005).wrapping_add(seed.wrapping_mul(1442695040888963407));
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51afd7ed558ccd);
    x ^= x >> 33;
    (x as f64 / u64::MAX as f64) * 2.0 - 1.0
}

#[test]
fn fits_recover_stiffness_and_break_lengths_from_noisy_ramps() {
    // Isometric ramps at four ankle angles: Eq. 2-1 with k = 180 N/mm, slack 200 mm,
    // length noise ±0.05 mm and force noise ±10 N.
    let at = PiecewiseLinearTendon::with_thesis_toe(0.2, 180_000.0).unwrap();
    let ramps: Vec<(Vec<f64>, Vec<f64>)> = (0..4u64)
        .map(|seed| {
            let n = 200;
            let lengths: Vec<f64> = (0..n).map(|i| 0.2 + 0.012 * (i as f64 / n as f64)).collect();
            let force =
                lengths.iter().enumerate().map(|(i, &l)| at.force(l) + 10.0 * noise(i, seed)).collect();
            let measured =
                lengths.iter().enumerate().map(|(i, &l)| l + 5e-5 * noise(i, seed + 100)).collect();
            (measured, force)
        })
        .collect();
    let views: Vec<(&[f64], &[f64])> = ramps.iter().map(|(l, f)| (l.as_slice(), f.as_slice())).collect();
    let fit = isometric_stiffness(&views, &RampSelection::default()).unwrap();
    assert_eq!(fit.per_ramp.len(), 4);
    assert_relative_eq!(fit.stiffness, 180_000.0, max_relative = 0.02);

    // Figure 2-6: toe + linear with the threshold at the true toe-end force.
    let threshold = at.toe_end_force();
    let (l, f) = (&ramps[0].0, &ramps[0].1);
    let noiseless: Vec<f64> = (0..200).map(|i| 0.2 + 0.012 * (i as f64 / 200.0)).collect();
    let clean_force: Vec<f64> = noiseless.iter().map(|&x| at.force(x)).collect();
    let exact = two_segment_fit(&noiseless, &clean_force, threshold).unwrap();
    assert_relative_eq!(exact.toe_stiffness, THESIS_TOE_STIFFNESS, max_relative = 1e-6);
    assert_relative_eq!(exact.linear_stiffness, 180_000.0, max_relative = 1e-9);
    assert_relative_eq!(exact.toe_start_length, 0.2, max_relative = 1e-7);
    assert_relative_eq!(exact.linear_start_length, at.toe_end_length(), max_relative = 1e-7);
    // With small force noise in the toe region the break lengths are still within 0.5 mm.
    let small: Vec<f64> = clean_force
        .iter()
        .enumerate()
        .map(|(i, &x)| if x > 0.0 { x + 2.0 * noise(i, 7) } else { x })
        .collect();
    let noisy = two_segment_fit(&noiseless, &small, threshold).unwrap();
    assert!((noisy.toe_start_length - 0.2).abs() < 5e-4, "{noisy:?}");
    assert!((noisy.linear_start_length - at.toe_end_length()).abs() < 5e-4, "{noisy:?}");
    assert_relative_eq!(noisy.linear_stiffness, 180_000.0, max_relative = 0.01);
    // And the full noisy ramp still gives the linear stiffness.
    let full = two_segment_fit(l, f, threshold).unwrap();
    assert_relative_eq!(full.linear_stiffness, 180_000.0, max_relative = 0.03);
}

#[test]
fn slack_length_across_the_wrap() {
    // Five cycles sampled every 7° (so samples straddle 310° and 0° differently each cycle).
    let angle: Vec<f64> = (0..(5 * 360 / 7)).map(|i| ((i as f64) * 7.0 + 3.0).to_radians() % TAU).collect();
    let length: Vec<f64> = angle.iter().map(|&a| 0.195 + 0.004 * (a - 100f64.to_radians()).cos()).collect();
    let at = |deg: f64| 0.195 + 0.004 * (deg.to_radians() - 100f64.to_radians()).cos();
    // At 310°: linear interpolation over 7° of a 4 mm cosine errs by at most 4 mm × (7°)²/8 = 7.5e-6 m.
    let slack = slack_length_from_cycling(&angle, &length, THESIS_SLACK_CRANK_ANGLE).unwrap();
    assert_relative_eq!(slack, at(310.0), epsilon = 8e-6);
    // At 0° (the wrap itself) and 359°.
    let at_zero = tendon_length_at_crank_angle(&angle, &length, 0.0).unwrap();
    assert_eq!(at_zero.len(), 4); // samples run from 3° to 1795°: 0° is passed at 360°, 720°, 1080°, 1440°
    for l in at_zero {
        assert_relative_eq!(l, at(0.0), epsilon = 8e-6);
    }
    let at_359 = slack_length_from_cycling(&angle, &length, 359f64.to_radians()).unwrap();
    assert_relative_eq!(at_359, at(359.0), epsilon = 8e-6);
}

#[test]
fn sensitivity_grid_by_hand() {
    // One cycle, 1° steps: tendon length rising linearly from 0.190 m at 280° to 0.203 m at 100°
    // (through the wrap), falling back to 0.190 m by 260°, flat to 280°; slack 0.193 m.
    let n = 360;
    let angle: Vec<f64> = (0..n).map(|i| (i as f64).to_radians()).collect();
    let length: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64;
            if t >= 280.0 {
                0.19 + 0.013 * (t - 280.0) / 180.0
            } else if t <= 100.0 {
                0.19 + 0.013 * (t + 80.0) / 180.0
            } else if t <= 260.0 {
                0.203 - 0.013 * (t - 100.0) / 160.0
            } else {
                0.19
            }
        })
        .collect();
    let at = PiecewiseLinearTendon::with_thesis_toe(0.193, 165_000.0).unwrap();
    let s = sensitivity(&at, &angle, &length, &[-0.01, 0.0, 0.01], &[-0.2, 0.0, 0.2], 270f64.to_radians())
        .unwrap();
    // Unchanged grid point: no change.
    assert_eq!(s.peak_force_change_at(1, 1), Some(0.0));
    // Stiffness +20 % at the baseline slack: ΔF/F = 0.2 k (l_max − l_lin)/F_max.
    let (l_max, l_lin) = (0.203, at.toe_end_length());
    let f_max = at.force(l_max);
    assert_relative_eq!(
        s.peak_force_change_at(1, 2).unwrap(),
        0.2 * 165_000.0 * (l_max - l_lin) / f_max,
        max_relative = 1e-9
    );
    // A longer slack length lowers the peak; a shorter one raises it.
    assert!(s.peak_force_change_at(2, 1).unwrap() < 0.0 && s.peak_force_change_at(0, 1).unwrap() > 0.0);
    // Onset: the rise through slack on the ramp from 280° (0.190 m) at 0.013 m per 180°.
    let onset_deg = |slack: f64| 280.0 + (slack - 0.19) / 0.013 * 180.0;
    assert_relative_eq!(s.baseline_onset.to_degrees(), onset_deg(0.193), epsilon = 1e-6);
    assert_relative_eq!(
        s.onset_shift[2].to_degrees(),
        onset_deg(0.193 * 1.01) - onset_deg(0.193),
        epsilon = 1e-6
    );
    assert_relative_eq!(
        s.onset_shift[0].to_degrees(),
        onset_deg(0.193 * 0.99) - onset_deg(0.193),
        epsilon = 1e-6
    );
    assert!(s.onset_shift[2] > 0.0 && s.onset_shift[0] < 0.0);
    assert_eq!(s.peak_force_change.len(), 9);
    assert!(s.peak_force_change_at(0, 3).is_none());
}

#[test]
fn fisher_exact_test_tables() {
    // The tea-tasting table and tables computed by hand from the hypergeometric law.
    assert_relative_eq!(fisher_exact(3, 1, 1, 3).unwrap(), 34.0 / 70.0, max_relative = 1e-12);
    assert_relative_eq!(fisher_exact(1, 9, 11, 3).unwrap(), 0.002_759_456_185_220_083, max_relative = 1e-9);
    // 9 of 10 subjects within 91 ± 10 % with c_e versus 1 of 10 without (Figure 2-13 B): p ≈ 0.0011.
    let p = fisher_exact(9, 1, 1, 9).unwrap();
    assert!(p < 0.01);
    // 9 of 10 versus 4 of 10 (Figure 2-13 A) gives p ≈ 0.057 two-sided over ten subjects.
    assert_relative_eq!(fisher_exact(9, 1, 4, 6).unwrap(), 0.057_275_541_795_665_64, max_relative = 1e-9);
}

#[test]
fn moments_and_criterion() {
    let fractions = TricepsSurae { medial_gastrocnemius: 0.22, lateral_gastrocnemius: 0.13, soleus: 0.65 };
    let arms = TricepsSurae { medial_gastrocnemius: 0.046, lateral_gastrocnemius: 0.048, soleus: 0.047 };
    let r = effective_moment_arm(&arms, &fractions).unwrap();
    assert!(r > 0.046 && r < 0.048);
    let force = [0.0, 800.0, 1500.0, 900.0];
    let m = tendon_moment(&force, &[r; 4]).unwrap();
    let net: Vec<f64> = m.iter().map(|x| x / 0.91).collect();
    let ratio = peak_moment_ratio(&m, &net).unwrap();
    assert_relative_eq!(ratio, 0.91, epsilon = 1e-12);
    assert!(MomentCriterion::thesis().contains(ratio));
    assert!(!MomentCriterion::new(0.91, 0.0).unwrap().contains(0.92));
}

#[test]
fn three_d_pipeline_maps_an_image_point_to_the_lab() {
    // Probe triad: origin (1, 2, 3); x towards +Y_lab; the third marker towards −X_lab.
    let o = Point3::new(1.0, 2.0, 3.0);
    let pose =
        probe_pose(&o, &(o + Vector3::new(0.0, 0.1, 0.0)), &(o + Vector3::new(-0.1, 0.0, 0.0))).unwrap();
    // Probe axes in the lab: x = (0, 1, 0), z = x × (−1, 0, 0) = (0, 0, 1), y = z × x = (−1, 0, 0).
    assert!((pose * Vector3::x() - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    assert!((pose * Vector3::y() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
    // Calibration: image plane 20 mm below the triad along the probe's z.
    let calibration = Isometry3::from_parts(Translation3::new(0.0, 0.0, -0.02), UnitQuaternion::identity());
    let mtj = image_point_to_lab(&Point2::new(0.01, 0.03), &calibration, &pose).unwrap();
    assert!(nalgebra::distance(&mtj, &Point3::new(0.97, 2.01, 2.98)) < 1e-12, "{mtj}");
    // Calcaneus marker 10 mm tall on 4 mm of skin, pointing out along −Z: the insertion is 14 mm inward (+Z).
    let insertion =
        calcaneus_insertion(&Point3::new(0.97, 2.01, 2.78), &Vector3::new(0.0, 0.0, -2.0), 0.010, 0.004)
            .unwrap();
    assert!(nalgebra::distance(&insertion, &Point3::new(0.97, 2.01, 2.794)) < 1e-12, "{insertion}");
    assert_relative_eq!(tendon_length(&insertion, &mtj).unwrap(), 0.186, epsilon = 1e-12);
    // A collinear or coincident triad is an error.
    assert!(matches!(
        probe_pose(&o, &(o + Vector3::new(0.0, 0.1, 0.0)), &(o + Vector3::new(0.0, 0.3, 0.0))),
        Err(Error::DegenerateTriad { .. })
    ));
    assert!(matches!(probe_pose(&o, &o, &(o + Vector3::x())), Err(Error::DegenerateTriad { .. })));
    assert!(calcaneus_insertion(&o, &Vector3::zeros(), 0.01, 0.004).is_err());
    assert!(image_point_to_lab(&Point2::new(f64::NAN, 0.0), &calibration, &pose).is_err());
}

#[test]
fn errors_are_named() {
    assert!(matches!(
        PiecewiseLinearTendon::new(0.2, 165_000.0, 40_000.0, 0.15),
        Err(Error::InvalidParameter { name: "toe_strain", .. })
    ));
    assert!(matches!(
        PiecewiseLinearTendon::with_thesis_toe(-0.2, 165_000.0),
        Err(Error::InvalidParameter { name: "slack_length", .. })
    ));
    assert!(matches!(
        PiecewiseLinearTendon::with_thesis_toe(0.2, 0.0),
        Err(Error::InvalidParameter { name: "linear_stiffness", .. })
    ));
    assert!(matches!(line_fit(&[0.2], &[1.0]), Err(Error::TooFewPoints { .. })));
    assert!(matches!(
        slack_length_from_cycling(&[0.0, f64::INFINITY], &[0.2, 0.2], THESIS_SLACK_CRANK_ANGLE),
        Err(Error::NonFinite { series: "crank_angle", .. })
    ));
    assert!(matches!(tendon_moment(&[1.0, 2.0], &[0.05]), Err(Error::LengthMismatch { .. })));
    assert!(matches!(
        scaled_tendon_force(
            &PiecewiseLinearTendon::with_thesis_toe(0.2, 1e5).unwrap(),
            &[0.2, f64::NAN],
            1.0
        ),
        Err(Error::NonFinite { index: 1, .. })
    ));
    let _ = PI;
}
