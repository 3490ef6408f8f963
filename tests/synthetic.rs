//! The synthetic lab: with zero noise the crate's pipeline recovers its ground truth.

use approx::assert_relative_eq;
use musculotendon::cycle::{
    angular_velocity_from_cadence, crank_angle_from_cadence, cycle_statistics, resample_cycles,
};
use musculotendon::emg::{IntensityAnalysis, excitation, reference_peak};
use musculotendon::geometry::{ConstantVolume, SolverSettings, solve_trial};
use musculotendon::prelude::*;
use musculotendon::synthetic::{
    LabSettings, Muscle, Noise, TruthParameters, emg_trace, excitation_peaks, generate,
};
use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1};
use musculotendon::validation::{r_squared, rmse};

fn trial(muscle: Muscle, condition: usize) -> musculotendon::synthetic::SyntheticTrial {
    let settings = LabSettings { truth: TruthParameters::default().two_element(), ..LabSettings::default() };
    generate(&TABLE_3_1[0], muscle, &CHAPTER_3_CONDITIONS[condition], &settings).unwrap()
}

#[test]
fn geometry_force_and_tendon_are_recovered_without_noise() {
    let t = trial(Muscle::MedialGastrocnemius, 4);
    let truth = TruthParameters::default().two_element();
    // Geometry: the same 3D model from the same initial state reproduces fascicle length and pennation.
    let force_model = OneElementMuscle::new(
        t.parameters,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(7.75, 0.26).unwrap(),
    );
    let g = solve_trial(
        &ConstantVolume::new(truth.compliance, truth.shape_factor).unwrap(),
        &force_model,
        &t.geometry_trial().unwrap(),
        &SolverSettings::default(),
    )
    .unwrap();
    for k in 0..t.crank_angle.len() {
        assert_relative_eq!(g.fascicle_length[k], t.measured_fascicle_length[k], max_relative = 1e-12);
        assert_relative_eq!(g.pennation[k], t.measured_pennation[k], max_relative = 1e-12);
    }
    // Force: the true two-element model on the measured inputs reproduces the true force.
    let m = TwoElementMuscle::new(
        t.parameters,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(truth.slow_force_velocity.0, truth.slow_force_velocity.1).unwrap(),
        HillForceVelocity::new(truth.fast_force_velocity.0, truth.fast_force_velocity.1).unwrap(),
        truth.fast_scale,
    )
    .unwrap();
    let f = m
        .force_series(&TwoElementTrial {
            fascicle_length: &t.measured_fascicle_length,
            pennation: &t.measured_pennation,
            slow_activation: &t.activation.slow,
            fast_activation: &t.activation.fast,
            sample_interval: t.sample_interval,
            boundary: Boundary::Periodic,
        })
        .unwrap();
    for (a, b) in f.iter().zip(&t.force) {
        assert_relative_eq!(a, b, max_relative = 1e-12);
    }
    // Tendon: Eq. 3-11 on the measured tendon length gives the force back.
    for (l, f) in t.measured_tendon_length.iter().zip(&t.force) {
        assert_relative_eq!(t.tendon.force(*l), *f, max_relative = 1e-9, epsilon = 1e-9);
    }
    // MTU = belly + tendon.
    assert_relative_eq!(t.mtu_length[10], t.belly_length[10] + t.tendon_length[10], epsilon = 1e-15);
    // The thesis's one-element model scores well but not perfectly against the truth.
    let one = OneElementMuscle::thesis(t.parameters);
    let f1 = one
        .force_series(&OneElementTrial {
            fascicle_length: &t.measured_fascicle_length,
            pennation: &t.measured_pennation,
            activation: &t.activation.total,
            sample_interval: t.sample_interval,
            boundary: Boundary::Periodic,
        })
        .unwrap();
    let r2 = r_squared(&f1, &t.force).unwrap();
    assert!(r2 > 0.5 && r2 < 1.0 - 1e-6, "r² = {r2}");
}

#[test]
fn excitations_follow_section_3_3() {
    // Slow falls with cadence at equal load; fast rises with cadence; both rise with load.
    let c = &CHAPTER_3_CONDITIONS;
    let (s_80_26, f_80_26) = excitation_peaks(&c[2]);
    let (s_100_26, f_100_26) = excitation_peaks(&c[5]);
    assert!(s_100_26 < s_80_26 && f_100_26 > f_80_26);
    let (s_80_14, f_80_14) = excitation_peaks(&c[1]);
    let (s_80_44, f_80_44) = excitation_peaks(&c[4]);
    assert!(s_80_44 > s_80_14 && f_80_44 > f_80_14);
    let t = trial(Muscle::LateralGastrocnemius, 7);
    assert!(t.activation.total.iter().all(|a| (0.0..=1.0).contains(a)));
}

#[test]
fn noise_is_seeded_and_grows_with_cadence() {
    // The tracking errors alone: white noise and drift, scaled by (140/80)^2 = 3.06.
    let noise =
        Noise { fascicle_length: 1e-3, fascicle_length_drift: 2e-3, cadence_exponent: 2.0, ..Noise::none() };
    let settings = LabSettings { noise, ..LabSettings::default() };
    let at = |c: usize| {
        generate(&TABLE_3_1[3], Muscle::MedialGastrocnemius, &CHAPTER_3_CONDITIONS[c], &settings).unwrap()
    };
    let (slow, fast) = (at(1), at(7));
    let err = |t: &musculotendon::synthetic::SyntheticTrial| {
        rmse(&t.measured_fascicle_length, &t.probe_fascicle_length).unwrap()
    };
    assert!(err(&fast) > 2.0 * err(&slow), "{} vs {}", err(&fast), err(&slow));
    assert_eq!(at(1), slow); // deterministic
}

#[test]
fn emg_carries_the_excitations() {
    let t = trial(Muscle::MedialGastrocnemius, 4);
    let fs = 2000.0;
    let cycles = 6;
    let emg = emg_trace(&t, fs, cycles, 3, false).unwrap();
    let reference = emg_trace(&t, fs, cycles, 3, true).unwrap();
    let mut analysis = IntensityAnalysis::von_tscharner(fs).unwrap();
    let total = analysis.analyze(&emg).unwrap().total();
    let peak = reference_peak(&analysis.analyze(&reference).unwrap().total()).unwrap();
    let e = excitation(&total, peak).unwrap();
    let omega = angular_velocity_from_cadence(t.condition.cadence_rpm).unwrap();
    let angle = crank_angle_from_cadence(e.len(), 1.0 / fs, omega, 0.0).unwrap();
    let cycles_e = resample_cycles(&angle, &e, t.crank_angle.len()).unwrap();
    let mean = cycle_statistics(&cycles_e).unwrap().mean;
    // Recovered total excitation against the truth. Shape: r² > 0.95. Size: normalising by the
    // reference trial's *peak* intensity (the thesis's rule) reads low, because the reference's
    // intensity fluctuates about its mean (its 32 random-phase tones beat, and its peak is about
    // 2.8 times its mean); the least-squares gain from truth to recovered is within 0.5–1.0 (0.60
    // seen) and, with it, the residual is below 0.03.
    let r2 = r_squared(&mean, &t.excitation.total).unwrap();
    let truth = &t.excitation.total;
    let gain =
        mean.iter().zip(truth).map(|(a, b)| a * b).sum::<f64>() / truth.iter().map(|b| b * b).sum::<f64>();
    let scaled: Vec<f64> = truth.iter().map(|b| gain * b).collect();
    let error = rmse(&mean, &scaled).unwrap();
    assert!(r2 > 0.95, "r² = {r2}");
    assert!((0.5..=1.0).contains(&gain), "gain = {gain}");
    assert!(error < 0.03, "RMSE after gain = {error}");
}

#[test]
fn the_default_truth_is_none_of_the_tested_models_and_the_emg_errs() {
    let condition = &CHAPTER_3_CONDITIONS[2];
    let subject = &TABLE_3_1[0];
    let exact = generate(subject, Muscle::MedialGastrocnemius, condition, &LabSettings::default()).unwrap();
    // Without noise the models are driven with the true activations.
    for (m, t) in [
        (&exact.measured_activation.slow, &exact.activation.slow),
        (&exact.measured_activation.fast, &exact.activation.fast),
        (&exact.measured_activation.total, &exact.activation.total),
    ] {
        for (a, b) in m.iter().zip(t) {
            assert_relative_eq!(a, b, max_relative = 1e-9);
        }
    }
    // The distributed-fibre truth differs from its two-element reduction by more than rounding.
    let two = generate(
        subject,
        Muscle::MedialGastrocnemius,
        condition,
        &LabSettings { truth: TruthParameters::default().two_element(), ..LabSettings::default() },
    )
    .unwrap();
    let f_max = exact.parameters.max_isometric_force();
    let error = rmse(&two.force, &exact.force).unwrap() / f_max;
    assert!(error > 0.01, "RMSE {error} F_max");
    // With the thesis-like errors the EMG-derived activations differ from the truth, but
    // follow it.
    let noisy = LabSettings { noise: Noise::thesis_like(), seed: 3, ..LabSettings::default() };
    let t = generate(subject, Muscle::MedialGastrocnemius, condition, &noisy).unwrap();
    let r2 = r_squared(&t.measured_activation.total, &t.activation.total).unwrap();
    assert!(r2 > 0.5 && r2 < 0.999, "r² = {r2}");
    assert!(t.measured_activation.total.iter().all(|a| (0.0..=1.0).contains(a)));
    // The probe site's fascicle differs from the mean fascicle where the muscle is active.
    assert!(t.probe_fascicle_length.iter().zip(&t.fascicle_length).any(|(p, l)| (p - l).abs() > 1e-4));
}

#[test]
fn the_chapter_2_lab_recovers_its_truth_and_rejects_bad_loads() {
    use musculotendon::achilles::slack_length_from_cycling;
    use musculotendon::synthetic::{AchillesLoad, AchillesNoise, achilles_trial};
    use musculotendon::thesis::{SLACK_CRANK_ANGLE, TABLE_2_1};
    let subject = &TABLE_2_1[0];
    let t = achilles_trial(subject, &AchillesLoad::high(), &AchillesNoise::none(), 1).unwrap();
    // The tracked AT length at 310° gives the slack length back to 0.5 mm.
    let slack = slack_length_from_cycling(&t.crank_angle, &t.tendon_length, SLACK_CRANK_ANGLE).unwrap();
    assert!((slack - subject.slack_length).abs() < 5e-4, "{slack}");
    // The net moment is the AT moment over the triceps surae's 91 %.
    let k = t.true_force.iter().position(|f| *f > 0.0).unwrap() + 50;
    assert_relative_eq!(t.net_moment[k] * 0.91, t.true_force[k] * t.moment_arm[k], max_relative = 1e-12);
    let bad = AchillesLoad { peak_force_fraction: f64::NAN, ..AchillesLoad::low() };
    assert!(achilles_trial(subject, &bad, &AchillesNoise::none(), 1).is_err());
    let bad_noise = AchillesNoise { mtj_drift: -1e-4, ..AchillesNoise::thesis_like() };
    assert!(achilles_trial(subject, &AchillesLoad::low(), &bad_noise, 1).is_err());
    let bad_noise = AchillesNoise { moment_arm_error: 0.5, ..AchillesNoise::thesis_like() };
    assert!(achilles_trial(subject, &AchillesLoad::low(), &bad_noise, 1).is_err());
    // With the thesis-like errors, the net moment carries the true moment arm and the
    // tibialis anterior's co-contraction: below AT moment / 0.91 while the TA is active.
    let noisy = achilles_trial(subject, &AchillesLoad::high(), &AchillesNoise::thesis_like(), 1).unwrap();
    let at_330 = 330;
    let expected = noisy.true_force[at_330] * noisy.true_moment_arm[at_330] / 0.91;
    assert!(noisy.net_moment[at_330] < expected - 1.0, "{} vs {expected}", noisy.net_moment[at_330]);
    assert!((noisy.true_stiffness / subject.stiffness - 1.0).abs() < 0.3);
    let mut weak = *subject;
    weak.max_isometric_force = -1.0;
    assert!(achilles_trial(&weak, &AchillesLoad::low(), &AchillesNoise::none(), 1).is_err());
}

/// The chapter 2 lab's leg: moment arms and MTU lengths from the subject's scaled paths at the
/// linkage's angles, the effective moment arm their PCSA-weighted mean (Eq. 2-2), intensities
/// whose cycle means are the trial's, a crank torque whose mean is the load, and raw EMG whose
/// power follows the intensity.
#[test]
fn the_chapter_2_lab_pedals_an_opensim_leg() {
    use musculotendon::achilles::TricepsSurae;
    use musculotendon::achilles::effective_moment_arm;
    use musculotendon::synthetic::{
        AchillesLoad, AchillesNoise, AnkleMuscle, ScaledLeg, achilles_emg, achilles_pcsa_fractions,
        achilles_trial,
    };
    use musculotendon::thesis::TABLE_2_1;
    let subject = &TABLE_2_1[3];
    let load = AchillesLoad::high();
    let t = achilles_trial(subject, &load, &AchillesNoise::thesis_like(), 4).unwrap();
    let leg = ScaledLeg::new(subject.height, subject.mass).unwrap();
    let fractions = achilles_pcsa_fractions().unwrap();
    for i in (0..t.crank_angle.len()).step_by(41) {
        let (l, r) = leg.length_and_plantarflexion_arm(
            AnkleMuscle::MedialGastrocnemius,
            t.knee_flexion[i],
            t.ankle_dorsiflexion[i],
        );
        assert_relative_eq!(t.mtu_length.medial_gastrocnemius[i], l, max_relative = 1e-12);
        assert_relative_eq!(t.moment_arms.medial_gastrocnemius[i], r, max_relative = 1e-12);
        let arms = TricepsSurae {
            medial_gastrocnemius: t.moment_arms.medial_gastrocnemius[i],
            lateral_gastrocnemius: t.moment_arms.lateral_gastrocnemius[i],
            soleus: t.moment_arms.soleus[i],
        };
        assert_relative_eq!(
            t.moment_arm[i],
            effective_moment_arm(&arms, &fractions).unwrap(),
            max_relative = 1e-12
        );
        assert!((0.035..0.05).contains(&t.moment_arm[i]), "moment arm {}", t.moment_arm[i]);
    }
    // Knee flexion 30–120°, ankle within −30..+15° (cycling ranges).
    assert!(t.knee_flexion.iter().all(|k| (30f64.to_radians()..120f64.to_radians()).contains(k)));
    assert!(t.ankle_dorsiflexion.iter().all(|a| (-30f64.to_radians()..15f64.to_radians()).contains(a)));
    // The first cycle's mean intensity is the trial's; every intensity within [0, 1].
    let mean = t.intensity.soleus[..360].iter().sum::<f64>() / 360.0;
    assert_relative_eq!(mean, t.mean_intensity.soleus, max_relative = 1e-12);
    assert!(
        t.intensity
            .medial_gastrocnemius
            .iter()
            .chain(&t.tibialis_anterior_intensity)
            .all(|i| (0.0..=1.0).contains(i))
    );
    // One leg's effective force gives half the crank torque on average: the two legs give the load.
    let crank = 0.17 * subject.height / 1.70;
    let torque = t.effective_pedal_force[..360].iter().sum::<f64>() / 360.0 * crank;
    assert_relative_eq!(2.0 * torque, load.crank_torque, max_relative = 1e-9);
    // Raw EMG: 2 kHz over the trial's five cycles (3.75 s), louder in the MG's burst than outside it.
    let emg = achilles_emg(&t, AnkleMuscle::MedialGastrocnemius, 2000.0, 1).unwrap();
    assert_eq!(emg.len(), 7500);
    let rms = |from: usize, to: usize| {
        (emg[from..to].iter().map(|v| v * v).sum::<f64>() / (to - from) as f64).sqrt()
    };
    // 110° of a 0.75 s cycle is sample 458; 290° is 1208.
    assert!(rms(408, 508) > 3.0 * rms(1158, 1258));
    assert!(achilles_emg(&t, AnkleMuscle::PeroneusLongus, 2000.0, 1).is_err());
    assert!(achilles_emg(&t, AnkleMuscle::Soleus, 500.0, 1).is_err());
    let mut broken = t.clone();
    broken.intensity.soleus.pop();
    assert!(achilles_emg(&broken, AnkleMuscle::Soleus, 2000.0, 1).is_err());
    broken.intensity.soleus = vec![f64::NAN; t.crank_angle.len()];
    assert!(achilles_emg(&broken, AnkleMuscle::Soleus, 2000.0, 1).is_err());
}

#[test]
fn chapter_2_loads_interpolate_between_the_low_and_the_high() {
    use musculotendon::synthetic::AchillesLoad;
    let (low, high) = (AchillesLoad::low(), AchillesLoad::high());
    assert_eq!(AchillesLoad::at(14.0).unwrap(), low);
    let mid = AchillesLoad::at(29.0).unwrap();
    assert_relative_eq!(
        mid.peak_force_fraction,
        0.5 * (low.peak_force_fraction + high.peak_force_fraction),
        max_relative = 1e-12
    );
    assert!(AchillesLoad::at(50.0).is_err() && AchillesLoad::at(f64::NAN).is_err());
}
