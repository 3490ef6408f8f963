//! Unit slips: the hard domains make the worst an error; the plausibility
//! report names the rest, with counts and first samples, and its strict
//! option makes them errors.

use musculotendon::Error;
use musculotendon::activation::ZajacActivation;
use musculotendon::geometry::InitialLoad;
use musculotendon::muscle::{
    MuscleParameters, OneElementMuscle, OneElementTrial, TwoElementMuscle, TwoElementTrial,
};
use musculotendon::musculotendon::{
    DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
};
use musculotendon::plausibility::{Concern, time_constants};
use musculotendon::series::Boundary;

const L0: f64 = 0.055;

fn muscle() -> OneElementMuscle<
    f64,
    impl musculotendon::ForceLength<f64>,
    impl musculotendon::ForceLength<f64>,
    impl musculotendon::ForceVelocity<f64>,
> {
    OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, L0).unwrap())
}

fn trial<'a>(length: &'a [f64], pennation: &'a [f64], activation: &'a [f64]) -> OneElementTrial<'a, f64> {
    OneElementTrial {
        fascicle_length: length,
        pennation,
        activation,
        sample_interval: 0.01,
        boundary: Boundary::Open,
    }
}

/// Fascicle lengths in mm with l_0 in m: an error naming the first sample, not 10⁹ N.
#[test]
fn lengths_in_mm_are_an_error() {
    let mm: Vec<f64> = (0..10).map(|i| 55.0 + 0.5 * i as f64).collect();
    let (b, a) = ([0.3; 10], [0.5; 10]);
    let e = muscle().force_series(&trial(&mm, &b, &a)).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { series: "fascicle_length", index: 0, .. }), "{e}");
    assert!(e.to_string().contains("mm"), "{e}");
    // l_0 typed in mm is caught at construction.
    assert!(matches!(
        MuscleParameters::from_fascicle_slack_length(1179.0, 55.0),
        Err(Error::InvalidParameter { name: "fascicle_slack_length", .. })
    ));
}

/// 2.4 l_0 is valid but outside the curves' range: reported with count and first sample.
#[test]
fn lengths_beyond_the_curves_are_reported() {
    let length: Vec<f64> = (0..10).map(|i| L0 * (1.5 + 0.1 * i as f64)).collect(); // 1.5 … 2.4 l_0
    let (b, a) = ([0.3; 10], [0.5; 10]);
    let m = muscle();
    let t = trial(&length, &b, &a);
    assert!(m.force_series(&t).is_ok());
    let report = m.plausibility(&t).unwrap();
    let f = &report.findings[0];
    assert_eq!(
        (f.concern, f.series, f.count, f.first),
        (Concern::LengthOutsideCurves, "fascicle_length", 4, 6)
    );
    assert!((f.first_value - L0 * 2.1).abs() < 1e-12);
    let e = report.strict().unwrap_err();
    assert!(matches!(e, Error::Implausible { series: "fascicle_length", index: 6, count: 4, .. }), "{e}");
    assert!(e.to_string().contains("4 samples"), "{e}");
}

/// Shortening faster than v0 (7.5 l_0/s), floored to zero force, is reported.
#[test]
fn shortening_beyond_v0_is_reported() {
    // 10 l_0/s shortening over the middle samples, slow elsewhere.
    let mut length = vec![1.2 * L0; 12];
    for i in 1..12 {
        let speed = if (4..8).contains(&i) { 10.0 } else { 1.0 };
        length[i] = length[i - 1] - speed * L0 * 0.01;
    }
    let (b, a) = ([0.3; 12], [0.5; 12]);
    let report = muscle().plausibility(&trial(&length, &b, &a)).unwrap();
    let f = report.findings.iter().find(|f| f.concern == Concern::BeyondMaxShorteningVelocity).unwrap();
    assert_eq!(f.first, 4, "{report:?}");
    assert!(f.count >= 3 && f.first_value < -7.5 * L0, "{report:?}");
    // The two-element muscle: flagged only where even the fast fibres give no force.
    let two = TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, L0).unwrap());
    let t2 = TwoElementTrial {
        fascicle_length: &length,
        pennation: &b,
        slow_activation: &a,
        fast_activation: &a,
        sample_interval: 0.01,
        boundary: Boundary::Open,
    };
    let fast_floored: usize = two
        .plausibility(&t2)
        .unwrap()
        .findings
        .iter()
        .filter(|g| g.concern == Concern::BeyondMaxShorteningVelocity)
        .map(|g| g.count)
        .sum();
    assert!(fast_floored <= f.count, "{fast_floored} > {}", f.count);
}

/// Pennation above 60° looks like degrees typed as radians.
#[test]
fn pennation_above_sixty_degrees_is_reported() {
    let length = [L0; 4];
    let b = [0.3, 0.4, 1.2, 1.3];
    let report = muscle().plausibility(&trial(&length, &b, &[0.5; 4])).unwrap();
    let f = &report.findings[0];
    assert_eq!((f.concern, f.count, f.first), (Concern::PennationAboveSixtyDegrees, 2, 2));
    assert!(muscle().plausibility(&trial(&length, &[0.3; 4], &[0.5; 4])).unwrap().is_plausible());
}

/// A time constant in ms typed as s is an error; one between 1 and 10 s is reported.
#[test]
fn time_constants_in_the_wrong_unit() {
    assert!(matches!(
        ZajacActivation::new(35.0, 0.6),
        Err(Error::InvalidParameter { name: "time_constant", .. })
    ));
    let report = time_constants(&[("time_constant", 2.0), ("deactivation", 0.05)]);
    assert_eq!(report.findings.len(), 1);
    assert_eq!(report.findings[0].series, "time_constant");
}

/// A unit whose soft tendon (20 % strain at F_max) is pulled hard: strain above 10 % reported.
#[test]
fn tendon_strain_beyond_ten_percent_is_reported() {
    let unit = MusculotendonUnit::de_groote(&DeGrooteParameters {
        tendon_strain_at_one_norm_force: 0.2,
        ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
    })
    .unwrap();
    let n = 200;
    let mtu: Vec<f64> = (0..n).map(|i| 0.33 + 0.0002 * i as f64).collect();
    let u = vec![1.0; n];
    let trial = MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &u,
        sample_interval: 1e-3,
        start: Start::Equilibrium { activation: 1.0 },
    };
    let out = unit.simulate(&trial, &FixedStep::default()).unwrap();
    let report = unit.plausibility(&out);
    let strained = out.tendon_length.iter().filter(|&&l| l > 0.22).count();
    assert!(strained > 0, "the trial should strain the tendon beyond 10 %");
    let f = report.findings.iter().find(|f| f.concern == Concern::TendonStrainBeyondLinearRegion).unwrap();
    assert_eq!(f.count, strained);
}

/// A geometry trial solved with another subject's l_0 (a fascicle of 55 mm
/// read against an l_0 of 0.2 m: 0.275 l_0) is reported at every sample; with
/// the right l_0 the report is empty; and an initial pennation of 1.2 rad
/// (69°: 1.2 typed for a ratio?) is named at the start.
#[test]
fn geometry_trials_report_the_wrong_subject_and_steep_pennation() {
    use musculotendon::geometry::{ConstantVolume, GeometryTrial, SolverSettings, solve_trial};
    let belly: Vec<f64> = (0..20).map(|i| 0.25 - 0.002 * (i as f64 * 0.3).sin()).collect();
    let activation = vec![0.3; 20];
    let trial = |initial_pennation| GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: 0.01,
        boundary: Boundary::Open,
        start: 0,
        initial_fascicle_length: L0,
        initial_pennation,
        initial_load: InitialLoad::FascicleForce,
    };
    let model = ConstantVolume::new(0.05, 0.5).unwrap();
    let settings = SolverSettings::default();
    let right = MuscleParameters::from_fascicle_slack_length(1179.0, L0).unwrap();
    let out = solve_trial(&model, &OneElementMuscle::thesis(right), &trial(0.35), &settings).unwrap();
    assert!(out.plausibility(&right).is_plausible());
    let wrong = MuscleParameters::from_fascicle_slack_length(1179.0, 0.2).unwrap();
    let out = solve_trial(&model, &OneElementMuscle::thesis(wrong), &trial(0.35), &settings).unwrap();
    let report = out.plausibility(&wrong);
    assert_eq!(report.findings.len(), 1);
    let finding = &report.findings[0];
    assert_eq!((finding.concern, finding.count, finding.first), (Concern::LengthOutsideCurves, 20, 0));
    assert!((finding.first_value - L0).abs() < 1e-12);
    let steep = solve_trial(&model, &OneElementMuscle::thesis(right), &trial(1.2), &settings).unwrap();
    let report = steep.plausibility(&right);
    let finding = report.findings.iter().find(|f| f.concern == Concern::PennationAboveSixtyDegrees).unwrap();
    assert_eq!((finding.first, finding.first_value), (0, 1.2));
    assert!(matches!(report.strict(), Err(Error::Implausible { .. })));
}

/// A saturated amplifier: runs of three or more samples at the extreme are
/// counted (both signs, at either end); a pair at the extreme is not.
#[test]
fn clipped_emg_is_reported() {
    use musculotendon::emg::signal_plausibility;
    let clean: Vec<f64> = (0..200).map(|i| (i as f64 * 0.37).sin() * (i as f64 * 0.05).cos()).collect();
    assert!(signal_plausibility(&clean).unwrap().is_plausible());
    let mut clipped = clean.clone();
    let rail = 1.5;
    for i in [0, 1, 2, 50, 51, 100, 101, 102, 103, 197, 198, 199] {
        clipped[i] = if i > 90 && i < 110 { -rail } else { rail };
    }
    let report = signal_plausibility(&clipped).unwrap();
    assert_eq!(report.findings.len(), 1);
    let finding = &report.findings[0];
    // 0–2, 100–103 and 197–199: 10 samples; the pair at 50–51 is not a run.
    assert_eq!((finding.concern, finding.count, finding.first), (Concern::SignalClipped, 10, 0));
    assert!(matches!(signal_plausibility(&[0.0, f64::NAN]), Err(Error::NonFinite { index: 1, .. })));
    assert!(signal_plausibility(&[0.0f64; 8]).unwrap().is_plausible());
}

/// The trial's EMG in V normalised by a reference in mV: excitations of about
/// 10⁻³ come out, a force near zero would follow; the report names the peak.
/// A reference too weak gives excitations above 1, each counted.
#[test]
fn excitation_normalised_by_a_reference_in_other_units_is_reported() {
    use musculotendon::emg::{excitation, excitation_plausibility, reference_peak};
    let reference_in_mv2 = [0.2, 0.8, 0.5];
    let trial_in_v2: Vec<f64> = [0.1, 0.6, 0.3, 0.2].iter().map(|i| i * 1e-6).collect();
    let peak = reference_peak(&reference_in_mv2).unwrap();
    let e = excitation(&trial_in_v2, peak).unwrap();
    let report = excitation_plausibility(&e).unwrap();
    assert_eq!(report.findings.len(), 1);
    let finding = &report.findings[0];
    assert_eq!((finding.concern, finding.first), (Concern::ExcitationFarBelowReference, 1));
    assert!((finding.first_value - (0.6e-6f64 / 0.8).sqrt()).abs() < 1e-15);
    let same_units: Vec<f64> = [0.1, 0.6, 0.3, 0.2].to_vec();
    assert!(excitation_plausibility(&excitation(&same_units, peak).unwrap()).unwrap().is_plausible());
    let weak = excitation(&same_units, 0.2).unwrap();
    let report = excitation_plausibility(&weak).unwrap();
    let finding = &report.findings[0];
    assert_eq!((finding.concern, finding.count, finding.first), (Concern::ExcitationAboveReference, 2, 1));
}
