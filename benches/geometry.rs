//! The geometry solvers (chapter 4): one solver step for the 1D closed form and
//! the 2D and 3D Brent solves of Eq. 4-12, and a full 360-sample pedal cycle.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::geometry::InitialLoad;
use musculotendon::geometry::{
    ConstantArea, ConstantThickness, ConstantVolume, Geometry, GeometryOutput, GeometryTrial, InitialState,
    SolverSettings, StepProblem, solve_trial_into,
};
use musculotendon::muscle::MuscleParameters;
use musculotendon::prelude::*;
use std::f64::consts::PI;
use std::hint::black_box;

const N: usize = 360;

fn cycle() -> (Vec<f64>, Vec<f64>) {
    let theta = |i: usize| 2.0 * PI * i as f64 / N as f64;
    let belly = (0..N).map(|i| 0.25 + 0.012 * (theta(i) - 0.5).cos()).collect();
    let activation = (0..N).map(|i| 0.02 + 0.43 * (0.5 * (1.0 + (theta(i) - 2.1).cos())).powi(4)).collect();
    (belly, activation)
}

fn step(c: &mut Criterion) {
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1100.0, 0.05).unwrap());
    let initial = InitialState::new(0.055, 18f64.to_radians(), 0.25).unwrap();
    let settings = SolverSettings::default();
    let (l_prev, dt, activation) = (0.0545, 0.75 / N as f64, 0.4);
    let force = |l: f64| muscle.normalized_fascicle_force(l / 0.05, (l - l_prev) / dt / 0.05, activation);
    let mut group = c.benchmark_group("geometry_step");
    let models: [(&str, Box<dyn Geometry<f64>>); 3] = [
        ("1D", Box::new(ConstantThickness)),
        ("2D_C0.05", Box::new(ConstantArea::new(0.05).unwrap())),
        ("3D_C0.05_n0.5", Box::new(ConstantVolume::new(0.05, 0.5).unwrap())),
    ];
    let problem = || StepProblem {
        sample: 1,
        initial: &initial,
        belly_length: black_box(0.2485),
        fascicle_force: &force,
        warm_start: l_prev,
        search_step: 0.0,
        settings: &settings,
    };
    // The trial runner calls its model through a generic (static dispatch): so here.
    group.bench_function("1D_static", |b| b.iter(|| black_box(ConstantThickness.solve(&problem()).unwrap())));
    for (name, model) in &models {
        group.bench_function(*name, |b| b.iter(|| black_box(model.solve(&problem()).unwrap())));
    }
    // The same step with Otten's curve read from its table (`TabulatedOtten`).
    let tabulated = tabulated_muscle();
    let force = |l: f64| tabulated.normalized_fascicle_force(l / 0.05, (l - l_prev) / dt / 0.05, activation);
    let problem = || StepProblem { fascicle_force: &force, ..problem() };
    let model = ConstantVolume::new(0.05, 0.5).unwrap();
    group.bench_function("3D_C0.05_n0.5_tabulated", |b| {
        b.iter(|| black_box(model.solve(&problem()).unwrap()))
    });
    group.finish();
}

/// The thesis's one-element muscle with Otten's curve read from its table.
fn tabulated_muscle()
-> OneElementMuscle<f64, TabulatedOtten<f64>, QuadraticPassiveForceLength<f64>, HillForceVelocity<f64>> {
    OneElementMuscle::new(
        MuscleParameters::from_fascicle_slack_length(1100.0, 0.05).unwrap(),
        TabulatedOtten::new(OttenForceLength::thesis()),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::one_element(),
    )
}

fn full_cycle(c: &mut Criterion) {
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1100.0, 0.05).unwrap());
    let (belly, activation) = cycle();
    let trial = GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: 0.75 / N as f64,
        boundary: Boundary::Periodic,
        start: 270,
        initial_fascicle_length: 0.055,
        initial_pennation: 18f64.to_radians(),
        initial_load: InitialLoad::FascicleForce,
    };
    let settings = SolverSettings::default();
    let mut out = GeometryOutput::default();
    let mut group = c.benchmark_group("geometry_cycle");
    group.throughput(Throughput::Elements(N as u64));
    let models: [(&str, Box<dyn Geometry<f64>>); 3] = [
        ("1D", Box::new(ConstantThickness)),
        ("2D_C0.05", Box::new(ConstantArea::new(0.05).unwrap())),
        ("3D_C0.05_n0.5", Box::new(ConstantVolume::new(0.05, 0.5).unwrap())),
    ];
    for (name, model) in &models {
        group.bench_function(BenchmarkId::new(*name, N), |b| {
            b.iter(|| {
                solve_trial_into(model.as_ref(), &muscle, black_box(&trial), &settings, &mut out).unwrap();
                black_box(&out);
            })
        });
    }
    let tabulated = tabulated_muscle();
    let model = ConstantVolume::new(0.05, 0.5).unwrap();
    group.bench_function(BenchmarkId::new("3D_C0.05_n0.5_tabulated", N), |b| {
        b.iter(|| {
            solve_trial_into(&model, &tabulated, black_box(&trial), &settings, &mut out).unwrap();
            black_box(&out);
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(2));
    targets = step, full_cycle
}
criterion_main!(benches);
