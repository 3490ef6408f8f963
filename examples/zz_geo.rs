use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::geometry::{
    ConstantVolume, GeometryOutput, GeometryTrial, SolverSettings, solve_trial_into,
};
use musculotendon::muscle::MuscleParameters;
use musculotendon::prelude::*;
use std::f64::consts::PI;
fn main() {
    const N: usize = 360;
    let theta = |i: usize| 2.0 * PI * i as f64 / N as f64;
    let belly: Vec<f64> = (0..N).map(|i| 0.25 + 0.012 * (theta(i) - 0.5).cos()).collect();
    let activation: Vec<f64> =
        (0..N).map(|i| 0.02 + 0.43 * (0.5 * (1.0 + (theta(i) - 2.1).cos())).powi(4)).collect();
    let trial = GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: 0.75 / N as f64,
        boundary: Boundary::Periodic,
        start: 270,
        initial_fascicle_length: 0.055,
        initial_pennation: 18f64.to_radians(),
    };
    let settings = SolverSettings::default();
    let mut out = GeometryOutput::default();
    let model = ConstantVolume::new(0.05, 0.5).unwrap();
    let tab = OneElementMuscle::new(
        MuscleParameters::new(1100.0, 0.05).unwrap(),
        TabulatedOtten::new(OttenForceLength::thesis()),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::one_element(),
    );
    let reps = std::env::args().nth(1).map_or(6000, |s| s.parse().unwrap());
    let t = std::time::Instant::now();
    for _ in 0..reps {
        solve_trial_into(&model, &tab, &trial, &settings, &mut out).unwrap();
    }
    println!("tabulated {:.1} ns per step", t.elapsed().as_secs_f64() * 1e9 / (reps * N) as f64);
    let it: usize = out.iterations.iter().sum();
    let mut hist = [0usize; 12];
    for &i in &out.iterations {
        hist[i.min(11)] += 1;
    }
    println!("mean evaluations {:.2} hist {:?}", it as f64 / N as f64, hist);
}
