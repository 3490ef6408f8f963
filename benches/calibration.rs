//! A whole calibration (the calibration issue's target: ≤ 1 s on 2 cores):
//! six parameters of the thesis's one-element MG driven by EMG (F_max, l0,
//! v0, the force-velocity curvature, Zajac's time constant and the EMG scale
//! c_e) fitted to the tendon force of eight crank cycles of 360 samples
//! (60–130 r.p.m.), from a start away from the truth. Run with
//! `--features rayon` to evaluate the trials in parallel.

use criterion::{Criterion, criterion_group, criterion_main};
use musculotendon::activation::{ZajacActivation, periodic_activation};
use musculotendon::calibration::{CalibrationSettings, Measured, Parameter, Trial, calibrate};
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
use musculotendon::series::Boundary;
use musculotendon::synthetic::Normal;
use std::hint::black_box;

const N: usize = 360;
const CADENCES: [f64; 8] = [60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0];

struct Inputs {
    length: Vec<f64>,
    pennation: Vec<f64>,
    emg: Vec<f64>,
    dt: f64,
}

fn inputs(rpm: f64) -> Inputs {
    let dt = 60.0 / rpm / N as f64;
    let phase = |i: usize| std::f64::consts::TAU * i as f64 / N as f64;
    Inputs {
        length: (0..N).map(|i| 0.055 * (1.0 + 0.1 * phase(i).sin())).collect(),
        pennation: (0..N).map(|i| 0.35 + 0.05 * phase(i).cos()).collect(),
        emg: (0..N).map(|i| 0.02 + 0.5 * (0.5 * (1.0 + (phase(i) - 1.2).cos())).powi(3)).collect(),
        dt,
    }
}

/// [F_max (N), l0 (m), v0 (l0/s), curvature, τ (s), c_e].
fn force(p: &[f64], x: &Inputs) -> musculotendon::Result<Vec<f64>> {
    let muscle = OneElementMuscle::new(
        MuscleParameters::from_fascicle_slack_length(p[0], p[1])?,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(p[2], p[3])?,
    );
    let excitation: Vec<f64> = x.emg.iter().map(|e| (p[5] * e).min(1.0)).collect();
    let activation = periodic_activation(&ZajacActivation::new(p[4], 1.0)?, &excitation, x.dt, 1e-10, 50)?;
    muscle.force_series(&OneElementTrial {
        fascicle_length: &x.length,
        pennation: &x.pennation,
        activation: &activation,
        sample_interval: x.dt,
        boundary: Boundary::Periodic,
    })
}

fn whole_calibration(c: &mut Criterion) {
    let truth = [1179.0, 0.055, 6.0, HillForceVelocity::<f64>::one_element().curvature(), 0.035, 1.2];
    let all: Vec<Inputs> = CADENCES.iter().map(|&r| inputs(r)).collect();
    let mut noise = Normal::new(3);
    let trials: Vec<Trial> = CADENCES
        .iter()
        .zip(&all)
        .map(|(rpm, x)| Trial {
            name: format!("{rpm} rpm"),
            measured: vec![Measured {
                name: "force".into(),
                values: force(&truth, x).unwrap().iter().map(|f| f + 10.0 * noise.sample()).collect(),
                weight: 0.1,
                scale: truth[0],
            }],
        })
        .collect();
    let parameters = [
        Parameter::new("max_isometric_force", 900.0, 300.0, 3000.0).unwrap(),
        Parameter::new("normalizing_length", 0.05, 0.03, 0.08).unwrap(),
        Parameter::new("max_velocity", 4.0, 1.0, 20.0).unwrap(),
        Parameter::new("curvature", 0.3, 0.05, 1.0).unwrap(),
        Parameter::new("time_constant", 0.05, 0.01, 0.2).unwrap(),
        Parameter::new("emg_scale", 1.0, 0.5, 2.0).unwrap(),
    ];
    let predict = |p: &[f64], k: usize, out: &mut [Vec<f64>]| -> musculotendon::Result<()> {
        out[0] = force(p, &all[k])?;
        Ok(())
    };
    let fit = calibrate(&parameters, &[], &trials, &CalibrationSettings::default(), predict).unwrap();
    eprintln!(
        "calibration: {} evaluations, termination {:?}, RMS {:.2} N, values {:?}",
        fit.fit.evaluations, fit.fit.termination, fit.fit.rms, fit.fit.values
    );
    let mut group = c.benchmark_group("calibration");
    group.sample_size(10);
    group.bench_function("six_parameters_eight_trials_360", |b| {
        b.iter(|| {
            black_box(
                calibrate(&parameters, &[], black_box(&trials), &CalibrationSettings::default(), predict)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, whole_calibration);
criterion_main!(benches);
