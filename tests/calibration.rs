//! The calibration core (`musculotendon::calibration::least_squares`): it
//! recovers known parameters, its standard errors describe the scatter of
//! fits to noisy data, it warns where parameters are not identifiable, keeps
//! its bounds, applies priors, and reports bad set-ups and failing models
//! as errors naming the parameters.

use approx::assert_relative_eq;
use musculotendon::calibration::{FitSettings, Parameter, Prior, Termination, least_squares};
use musculotendon::synthetic::Normal;
use musculotendon::{Error, FitFault};

fn decay(t: &[f64], y: &[f64]) -> impl FnMut(&[f64], &mut [f64]) -> musculotendon::Result<()> {
    let (t, y) = (t.to_vec(), y.to_vec());
    move |p, r| {
        for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
            *r = p[0] * (-p[1] * t).exp() - y;
        }
        Ok(())
    }
}

fn parameters() -> [Parameter; 2] {
    [Parameter::new("a", 1.0, 0.1, 10.0).unwrap(), Parameter::new("k", 0.5, 0.01, 5.0).unwrap()]
}

#[test]
fn standard_errors_describe_the_scatter_of_noisy_fits() {
    let t: Vec<f64> = (0..60).map(|i| i as f64 * 0.05).collect();
    let sigma = 0.02;
    let mut within = 0;
    let mut estimates = Vec::new();
    let mut reported = Vec::new();
    let seeds = 40;
    for seed in 0..seeds {
        let mut noise = Normal::new(seed);
        let y: Vec<f64> = t.iter().map(|t| 2.0 * (-1.5 * t).exp() + sigma * noise.sample()).collect();
        let fit = least_squares(&parameters(), &[], t.len(), &FitSettings::default(), decay(&t, &y)).unwrap();
        assert!(
            matches!(fit.termination, Termination::Converged | Termination::Orthogonal),
            "{:?}",
            fit.termination
        );
        assert!(fit.identifiable);
        // The residual RMS is the noise level (to sampling error).
        assert!((fit.rms / sigma - 1.0).abs() < 0.35, "rms {}", fit.rms);
        if (fit.values[1] - 1.5).abs() < 2.0 * fit.standard_errors[1] {
            within += 1;
        }
        estimates.push(fit.values[1]);
        reported.push(fit.standard_errors[1]);
        // a and k of an exponential decay are positively correlated.
        assert!(fit.correlation[0][1] > 0.0 && fit.correlation[0][1] < 1.0);
        assert_relative_eq!(fit.correlation[0][0], 1.0, epsilon = 1e-12);
    }
    // About 95 % of the truths lie within 2 SE of their fits.
    assert!(within >= 33, "{within} of {seeds} within 2 SE");
    let mean = estimates.iter().sum::<f64>() / seeds as f64;
    let spread = (estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (seeds - 1) as f64).sqrt();
    let typical = reported.iter().sum::<f64>() / seeds as f64;
    assert!((spread / typical - 1.0).abs() < 0.4, "scatter {spread} against reported {typical}");
}

#[test]
fn parameters_that_act_only_together_are_not_identifiable() {
    // y = a b x: only the product is determined.
    let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|x| 3.0 * x).collect();
    let ps = [Parameter::new("a", 1.0, 0.1, 10.0).unwrap(), Parameter::new("b", 1.0, 0.1, 10.0).unwrap()];
    let fit = least_squares(&ps, &[], x.len(), &FitSettings::default(), |p, r| {
        for ((r, x), y) in r.iter_mut().zip(&x).zip(&y) {
            *r = p[0] * p[1] * x - y;
        }
        Ok(())
    })
    .unwrap();
    assert_relative_eq!(fit.values[0] * fit.values[1], 3.0, max_relative = 1e-8);
    assert!(!fit.identifiable, "condition number {}", fit.condition_number);
}

#[test]
fn bounds_hold_and_priors_pull() {
    let t: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = t.iter().map(|t| 2.0 * (-1.5 * t).exp()).collect();
    // k's truth (1.5) above its upper bound: the fit stops at the bound.
    let ps = [Parameter::new("a", 1.0, 0.1, 10.0).unwrap(), Parameter::new("k", 0.5, 0.01, 1.0).unwrap()];
    let fit = least_squares(&ps, &[], t.len(), &FitSettings::default(), decay(&t, &y)).unwrap();
    assert!(fit.values[1] <= 1.0 && fit.at_bound[1] && !fit.at_bound[0], "{:?}", fit.values);
    // A model blind to c: its prior decides it, within its sigma.
    let ps = [
        Parameter::new("a", 1.0, 0.1, 10.0).unwrap(),
        Parameter::new("k", 0.5, 0.01, 5.0).unwrap(),
        Parameter::new("c", 0.0, -5.0, 5.0).unwrap(),
    ];
    let prior = [Prior { index: 2, value: 1.25, sigma: 0.1 }];
    let mut model = decay(&t, &y);
    let fit = least_squares(&ps, &prior, t.len(), &FitSettings::default(), |p, r| model(&p[..2], r)).unwrap();
    assert_relative_eq!(fit.values[2], 1.25, epsilon = 1e-6);
    assert_relative_eq!(fit.values[1], 1.5, max_relative = 1e-6);
}

#[test]
fn bad_set_ups_and_failing_models_are_errors_naming_the_parameters() {
    assert!(matches!(
        Parameter::new("a", 11.0, 0.1, 10.0),
        Err(Error::Fit { fault: FitFault::Parameter { .. }, .. })
    ));
    assert!(Parameter::new("a", 1.0, 2.0, 1.0).is_err());
    let twice = [Parameter::new("a", 1.0, 0.1, 10.0).unwrap(), Parameter::new("a", 1.0, 0.1, 10.0).unwrap()];
    let e = least_squares(&twice, &[], 3, &FitSettings::default(), |_, _| Ok(())).unwrap_err();
    assert!(
        matches!(&e, Error::Fit { fault: FitFault::DuplicateParameter { name }, .. } if name == "a"),
        "{e}"
    );
    assert!(e.to_string().contains("named twice"), "{e}");
    let e = least_squares(&parameters(), &[], 0, &FitSettings::default(), |_, _| Ok(())).unwrap_err();
    assert!(matches!(e, Error::Fit { fault: FitFault::Size { parameters: 2, residuals: 0 }, .. }), "{e}");
    assert!(e.to_string().contains("residuals"), "{e}");
    let e = least_squares(
        &parameters(),
        &[Prior { index: 5, value: 0.0, sigma: 1.0 }],
        3,
        &FitSettings::default(),
        |_, _| Ok(()),
    )
    .unwrap_err();
    assert!(matches!(e, Error::Fit { fault: FitFault::Prior { index: 5 }, .. }), "{e}");
    // Non-finite residuals: an error with the values that produced them.
    let e = least_squares(&parameters(), &[], 3, &FitSettings::default(), |p, r| {
        r.iter_mut().for_each(|r| *r = if p[1] > 0.7 { f64::NAN } else { p[1] - 2.0 });
        Ok(())
    })
    .unwrap_err();
    match e {
        Error::Fit { fault, parameters } => {
            assert!(matches!(fault, FitFault::NonFiniteResidual { .. }), "{fault}");
            assert_eq!(parameters.len(), 2);
            assert!(parameters[1].1 > 0.7, "{parameters:?}");
        }
        other => panic!("{other}"),
    }
    // A model's own error is passed on.
    let e = least_squares(&parameters(), &[], 3, &FitSettings::default(), |_, _| {
        Err(Error::InvalidInput { name: "x", value: 1.0, expected: "something" })
    })
    .unwrap_err();
    assert!(
        matches!(&e, Error::Fit { fault: FitFault::Model(inner), .. } if matches!(**inner, Error::InvalidInput { name: "x", .. })),
        "{e}"
    );
    assert!(e.to_string().contains("the model failed"), "{e}");
}

mod trials {
    use super::*;
    use musculotendon::calibration::{CalibrationSettings, Measured, Trial, calibrate, cross_validate};
    use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
    use musculotendon::force_velocity::HillForceVelocity;
    use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
    use musculotendon::series::Boundary;

    const L0: f64 = 0.055;

    /// One crank cycle at `rpm`: fascicle length, pennation and activation (100 samples).
    fn inputs(rpm: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
        let n = 100;
        let dt = 60.0 / rpm / n as f64;
        let phase = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
        let length = (0..n).map(|i| L0 * (1.0 + 0.1 * phase(i).sin())).collect();
        let pennation = vec![0.35; n];
        let activation =
            (0..n).map(|i| 0.05 + 0.6 * (0.5 * (1.0 + (phase(i) - 1.2).cos())).powi(3)).collect();
        (length, pennation, activation, dt)
    }

    fn force(p: &[f64], rpm: f64) -> musculotendon::Result<Vec<f64>> {
        let muscle = OneElementMuscle::new(
            MuscleParameters::from_fascicle_slack_length(p[0], L0)?,
            OttenForceLength::thesis(),
            QuadraticPassiveForceLength::thesis(),
            HillForceVelocity::new(p[1], HillForceVelocity::<f64>::one_element().curvature())?,
        );
        let (length, pennation, activation, dt) = inputs(rpm);
        muscle.force_series(&OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Periodic,
        })
    }

    const CADENCES: [f64; 5] = [60.0, 80.0, 100.0, 120.0, 140.0];
    const TRUTH: [f64; 2] = [1179.0, 6.0];

    fn lab(seed: u64, sigma: f64) -> Vec<Trial> {
        let mut noise = Normal::new(seed);
        CADENCES
            .iter()
            .map(|&rpm| Trial {
                name: format!("{rpm} rpm"),
                measured: vec![Measured {
                    name: "force".into(),
                    values: force(&TRUTH, rpm).unwrap().iter().map(|f| f + sigma * noise.sample()).collect(),
                    weight: 1.0 / sigma,
                    scale: TRUTH[0],
                }],
            })
            .collect()
    }

    fn parameters() -> [Parameter; 2] {
        [
            Parameter::new("max_isometric_force", 900.0, 300.0, 3000.0).unwrap(),
            Parameter::new("max_velocity", 4.0, 1.0, 20.0).unwrap(),
        ]
    }

    fn predict(p: &[f64], k: usize, out: &mut [Vec<f64>]) -> musculotendon::Result<()> {
        out[0] = force(p, CADENCES[k])?;
        Ok(())
    }

    #[test]
    fn a_noisy_lab_gives_back_its_truth_within_the_fits_own_confidence() {
        let sigma = 0.01 * TRUTH[0];
        for seed in 0..6 {
            let c =
                calibrate(&parameters(), &[], &lab(seed, sigma), &CalibrationSettings::default(), predict)
                    .unwrap();
            for (j, truth) in TRUTH.iter().enumerate() {
                let error = (c.fit.values[j] - truth).abs();
                assert!(
                    error < 3.0 * c.fit.standard_errors[j],
                    "seed {seed}: {} = {} ± {}",
                    c.fit.names[j],
                    c.fit.values[j],
                    c.fit.standard_errors[j]
                );
            }
            assert_eq!(c.scores.len(), CADENCES.len());
            assert!(
                c.scores.iter().all(|s| s.comparison.r_squared > 0.99 && s.comparison.normalized_rmse < 0.02)
            );
        }
    }

    #[test]
    fn several_starts_keep_the_best_and_held_out_trials_are_predicted() {
        let trials = lab(11, 0.005 * TRUTH[0]);
        let settings = CalibrationSettings { starts: 4, ..Default::default() };
        let c = calibrate(&parameters(), &[], &trials, &settings, predict).unwrap();
        assert_eq!(c.starts.len(), 4);
        assert!(c.starts.windows(2).all(|w| w[0].1 <= w[1].1));
        assert_eq!(c.fit.rms, c.starts[0].1);
        // Calibrate on 60, 100, 140 r.p.m.; predict 80 and 120.
        let cv =
            cross_validate(&parameters(), &[], &trials, &[0, 2, 4], &CalibrationSettings::default(), predict)
                .unwrap();
        assert_eq!(cv.held_out.iter().map(|s| s.trial.as_str()).collect::<Vec<_>>(), ["80 rpm", "120 rpm"]);
        assert!(cv.held_out.iter().all(|s| s.comparison.r_squared > 0.99));
        assert!(
            cross_validate(&parameters(), &[], &trials, &[0, 9], &CalibrationSettings::default(), predict)
                .is_err()
        );
        assert!(
            cross_validate(
                &parameters(),
                &[],
                &trials,
                &[0, 1, 2, 3, 4],
                &CalibrationSettings::default(),
                predict
            )
            .is_err()
        );
    }

    #[test]
    fn bad_trials_are_named() {
        let mut trials = lab(1, 10.0);
        trials[2].measured[0].values[7] = f64::NAN;
        let e = calibrate(&parameters(), &[], &trials, &CalibrationSettings::default(), predict).unwrap_err();
        assert!(e.to_string().contains("100 rpm") && e.to_string().contains("sample 7"), "{e}");
        let e = calibrate(&parameters(), &[], &[], &CalibrationSettings::default(), predict).unwrap_err();
        assert!(e.to_string().contains("no trials"), "{e}");
        // A prediction of the wrong length.
        let trials = lab(1, 10.0);
        let e = calibrate(&parameters(), &[], &trials, &CalibrationSettings::default(), |_, _, out| {
            out[0] = vec![0.0; 3];
            Ok(())
        })
        .unwrap_err();
        assert!(e.to_string().contains("predicted 3 samples"), "{e}");
    }
}

/// The synthetic lab's own truth (a two-element muscle, `synthetic::TruthParameters`):
/// its slow and fast v0 and fast-element scale, fitted to its tendon force plus
/// noise over the eight chapter-3 conditions from the lab's true inputs, come
/// back within three of the fit's standard errors for every noise seed.
#[test]
fn the_synthetic_labs_truth_is_recovered_within_the_fits_own_confidence() {
    use musculotendon::calibration::{CalibrationSettings, Measured, Trial, calibrate};
    use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
    use musculotendon::force_velocity::HillForceVelocity;
    use musculotendon::muscle::{TwoElementMuscle, TwoElementTrial};
    use musculotendon::series::Boundary;
    use musculotendon::synthetic::{LabSettings, Muscle, SyntheticTrial, TruthParameters, generate};
    use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1};

    // A truth inside the fitted family (the thesis's two-element model), so that its
    // parameters are there to recover.
    let truth = TruthParameters::default().two_element();
    let settings = LabSettings { truth, ..LabSettings::default() };
    let lab: Vec<SyntheticTrial> = CHAPTER_3_CONDITIONS
        .iter()
        .map(|c| generate(&TABLE_3_1[0], Muscle::MedialGastrocnemius, c, &settings).unwrap())
        .collect();
    let force = |p: &[f64], t: &SyntheticTrial| -> musculotendon::Result<Vec<f64>> {
        TwoElementMuscle::new(
            t.parameters,
            OttenForceLength::thesis(),
            QuadraticPassiveForceLength::thesis(),
            HillForceVelocity::new(p[0], truth.slow_force_velocity.1)?,
            HillForceVelocity::new(p[1], truth.fast_force_velocity.1)?,
            p[2],
        )?
        .force_series(&TwoElementTrial {
            fascicle_length: &t.fascicle_length,
            pennation: &t.pennation,
            slow_activation: &t.activation.slow,
            fast_activation: &t.activation.fast,
            sample_interval: t.sample_interval,
            boundary: Boundary::Periodic,
        })
    };
    let f_max = lab[0].parameters.max_isometric_force();
    let sigma = 0.01 * f_max;
    let parameters = [
        Parameter::new("slow v0", 6.0, 1.0, 20.0).unwrap(),
        Parameter::new("fast v0", 8.0, 2.0, 30.0).unwrap(),
        Parameter::new("fast scale", 1.0, 0.2, 4.0).unwrap(),
    ];
    let expected = [truth.slow_force_velocity.0, truth.fast_force_velocity.0, truth.fast_scale];
    for seed in 0..4 {
        let mut noise = Normal::new(100 + seed);
        let trials: Vec<Trial> = lab
            .iter()
            .map(|t| Trial {
                name: format!("{} rpm", t.condition.cadence_rpm),
                measured: vec![Measured {
                    name: "force".into(),
                    values: t.force.iter().map(|f| f + sigma * noise.sample()).collect(),
                    weight: 1.0 / sigma,
                    scale: f_max,
                }],
            })
            .collect();
        let c = calibrate(&parameters, &[], &trials, &CalibrationSettings::default(), |p, k, out| {
            out[0] = force(p, &lab[k])?;
            Ok(())
        })
        .unwrap();
        for (j, e) in expected.iter().enumerate() {
            let (v, se) = (c.fit.values[j], c.fit.standard_errors[j]);
            assert!((v - e).abs() < 3.0 * se, "seed {seed}: {} = {v} ± {se}, truth {e}", c.fit.names[j]);
        }
    }
}

/// A joint moment as the measured series: the strengths of an OpenSim model's
/// three muscles (De Groote, Millard, Thelen units driven by its
/// MuscleAnalysis lengths) fitted to an ankle moment, Σ F r.
#[cfg(feature = "io")]
#[test]
fn muscle_strengths_are_calibrated_to_a_joint_moment() {
    use musculotendon::calibration::{CalibrationSettings, Measured, Trial, calibrate};
    use musculotendon::io::{self, MuscleAnalysis};
    use musculotendon::musculotendon::{FixedStep, MusculotendonTrial, MusculotendonUnit, Start};
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/");
    let model = io::read_osim(format!("{dir}leg.osim")).unwrap();
    let analysis = MuscleAnalysis::read(dir, "leg").unwrap();
    let lengths = analysis.lengths.to_trial(1e-6).unwrap();
    let dt = lengths.sample_interval();
    let n = lengths.len();
    let excitation: Vec<f64> =
        (0..n).map(|i| 0.2 + 0.3 * (std::f64::consts::TAU * i as f64 / n as f64).sin().max(0.0)).collect();
    let trial = |mtu: &str| -> Vec<f64> { lengths.channel(mtu).unwrap().to_vec() };
    let (mg_l, lg_l, sol_l) = (trial("mg"), trial("lg"), trial("sol"));
    fn run<'a>(mtu: &'a [f64], excitation: &'a [f64], dt: f64) -> MusculotendonTrial<'a, f64> {
        MusculotendonTrial {
            mtu_length: mtu,
            excitation,
            sample_interval: dt,
            start: Start::Equilibrium { activation: excitation[0] },
        }
    }
    let moment = |scale: &[f64]| -> musculotendon::Result<Vec<f64>> {
        let settings = FixedStep::default();
        let mut mg = *model.muscle("mg")?.de_groote()?;
        mg.max_isometric_force *= scale[0];
        let mut lg = *model.muscle("lg")?.millard()?;
        lg.max_isometric_force *= scale[1];
        let mut sol = *model.muscle("sol")?.thelen()?;
        sol.max_isometric_force *= scale[2];
        let f_mg = MusculotendonUnit::de_groote(&mg)?
            .simulate(&run(&mg_l, &excitation, dt), &settings)?
            .tendon_force;
        let f_lg = MusculotendonUnit::millard2012(&lg)?
            .simulate(&run(&lg_l, &excitation, dt), &settings)?
            .tendon_force;
        let f_sol = MusculotendonUnit::thelen2003(&sol)?
            .simulate(&run(&sol_l, &excitation, dt), &settings)?
            .tendon_force;
        analysis.joint_moment("ankle_angle", &[("mg", &f_mg), ("lg", &f_lg), ("sol", &f_sol)])
    };
    let truth = [1.0, 1.3, 0.8];
    let sigma = 0.5; // N·m
    let mut noise = Normal::new(5);
    let measured: Vec<f64> = moment(&truth).unwrap().iter().map(|m| m + sigma * noise.sample()).collect();
    let trials = [Trial {
        name: "ankle".into(),
        measured: vec![Measured {
            name: "ankle moment".into(),
            values: measured,
            weight: 1.0 / sigma,
            scale: 100.0,
        }],
    }];
    let parameters = [
        Parameter::new("mg strength", 1.0, 0.3, 3.0).unwrap(),
        Parameter::new("lg strength", 1.0, 0.3, 3.0).unwrap(),
        Parameter::new("sol strength", 1.0, 0.3, 3.0).unwrap(),
    ];
    let c = calibrate(&parameters, &[], &trials, &CalibrationSettings::default(), |p, _, out| {
        out[0] = moment(p)?;
        Ok(())
    })
    .unwrap();
    assert!(c.scores[0].comparison.r_squared > 0.99, "{:?}", c.scores[0].comparison);
    // The soleus dominates the moment: its strength is the best determined.
    assert!(
        (c.fit.values[2] - truth[2]).abs() < 3.0 * c.fit.standard_errors[2],
        "{:?} ± {:?}",
        c.fit.values,
        c.fit.standard_errors
    );
    assert!(c.fit.standard_errors[2] < c.fit.standard_errors[1]);
    for (j, t) in truth.iter().enumerate() {
        let (v, se) = (c.fit.values[j], c.fit.standard_errors[j]);
        assert!((v - t).abs() < 3.0 * se + 1e-9, "{} = {v} ± {se}", c.fit.names[j]);
    }
}

/// The EMG-driven chain's own parameters as calibration parameters: the
/// electromechanical delay and the exponential shape factor (with F_max) of
/// a one-element MG driven by EMG through `EmgToActivation`, recovered from
/// its force over three cadences.
#[test]
fn the_emg_driven_chain_is_calibrated_with_the_muscle() {
    use musculotendon::calibration::{CalibrationSettings, Measured, Trial, calibrate};
    use musculotendon::emg_driven::{ActivationShape, EmgToActivation, RecursiveFilter};
    use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
    use musculotendon::series::Boundary;
    let cadences = [60.0, 90.0, 120.0];
    let n = 400;
    let dt = |rpm: f64| 60.0 / rpm / n as f64;
    // One EMG envelope per crank cycle, whatever the cadence (its time base is the cadence's).
    let emg: Vec<f64> = (0..n)
        .map(|i| {
            0.05 + 0.7 * (0.5 * (1.0 + (std::f64::consts::TAU * i as f64 / n as f64 - 1.0).cos())).powi(4)
        })
        .collect();
    let length: Vec<f64> =
        (0..n).map(|i| 0.055 * (1.0 + 0.08 * (std::f64::consts::TAU * i as f64 / n as f64).sin())).collect();
    let pennation = vec![0.3; n];
    // p = [F_max (N), delay (s), A].
    let force = |p: &[f64], rpm: f64| -> musculotendon::Result<Vec<f64>> {
        let chain = EmgToActivation {
            delay: p[1],
            filter: RecursiveFilter::new(-0.7, -0.7)?,
            shape: ActivationShape::exponential(p[2])?,
        };
        let activation = chain.activation(&emg, dt(rpm))?;
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(p[0], 0.055)?).force_series(
            &OneElementTrial {
                fascicle_length: &length,
                pennation: &pennation,
                activation: &activation,
                sample_interval: dt(rpm),
                boundary: Boundary::Periodic,
            },
        )
    };
    let truth = [1179.0, 0.04, -1.8];
    let sigma = 5.0;
    let mut noise = Normal::new(42);
    let trials: Vec<Trial> = cadences
        .iter()
        .map(|&rpm| Trial {
            name: format!("{rpm} rpm"),
            measured: vec![Measured {
                name: "force".into(),
                values: force(&truth, rpm).unwrap().iter().map(|f| f + sigma * noise.sample()).collect(),
                weight: 1.0 / sigma,
                scale: truth[0],
            }],
        })
        .collect();
    let parameters = [
        Parameter::new("F_max", 1000.0, 300.0, 3000.0).unwrap(),
        Parameter::new("delay", 0.02, 0.0, 0.1).unwrap(),
        Parameter::new("shape factor", -1.0, -3.0, -0.01).unwrap(),
    ];
    let c = calibrate(&parameters, &[], &trials, &CalibrationSettings::default(), |p, k, out| {
        out[0] = force(p, cadences[k])?;
        Ok(())
    })
    .unwrap();
    for (j, t) in truth.iter().enumerate() {
        let (v, se) = (c.fit.values[j], c.fit.standard_errors[j]);
        assert!((v - t).abs() < 3.0 * se, "{} = {v} ± {se}, truth {t}", c.fit.names[j]);
    }
}
