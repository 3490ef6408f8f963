//! The Figure 4-9 sweep: the 16 × 13 grid of C_apo × n over synthetic MG trials of 360
//! samples: 9 trials (one subject, the nine conditions of chapter 4), and with
//! `--features rayon` the parallel sweep of those and of the thesis's 90 trials
//! (ten subjects of Table 3-1 × nine conditions).

use criterion::{Criterion, criterion_group, criterion_main};
use musculotendon::geometry::{MeasuredTrial, SolverSettings, sweep};
use musculotendon::muscle::ThesisOneElementMuscle;
use musculotendon::prelude::*;
use musculotendon::synthetic::{LabSettings, SyntheticTrial, generate};
use musculotendon::thesis::{CHAPTER_4_CONDITIONS, TABLE_3_1};
#[cfg(feature = "rayon")]
use musculotendon::{
    force_length::{OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten},
    force_velocity::HillForceVelocity,
};
use std::hint::black_box;

/// The synthetic MG trials of the first `subjects` subjects of Table 3-1, nine conditions each.
fn trials_of(subjects: usize) -> Vec<SyntheticTrial> {
    TABLE_3_1[..subjects]
        .iter()
        .flat_map(|subject| {
            CHAPTER_4_CONDITIONS.iter().map(move |cond| {
                generate(
                    subject,
                    musculotendon::synthetic::Muscle::MedialGastrocnemius,
                    cond,
                    &LabSettings::default(),
                )
                .unwrap()
            })
        })
        .collect()
}

fn thesis_muscles(data: &[SyntheticTrial]) -> Vec<ThesisOneElementMuscle<f64>> {
    data.iter().map(|t| OneElementMuscle::thesis(t.parameters)).collect()
}

/// The same muscles with Otten's curve read from its table (one table, shared by all).
#[cfg(feature = "rayon")]
fn tabulated_muscles(data: &[SyntheticTrial]) -> Vec<TabulatedMuscle> {
    let table = TabulatedOtten::new(OttenForceLength::thesis());
    data.iter()
        .map(|t| {
            OneElementMuscle::new(
                t.parameters,
                table.clone(),
                QuadraticPassiveForceLength::thesis(),
                HillForceVelocity::one_element(),
            )
        })
        .collect()
}

#[cfg(feature = "rayon")]
type TabulatedMuscle =
    OneElementMuscle<f64, TabulatedOtten<f64>, QuadraticPassiveForceLength<f64>, HillForceVelocity<f64>>;

/// Each synthetic trial with its muscle and its "measured" fascicle length and pennation.
fn measured<'a, M>(data: &'a [SyntheticTrial], muscles: &'a [M]) -> Vec<MeasuredTrial<'a, f64, M>> {
    data.iter()
        .zip(muscles)
        .map(|(t, m)| MeasuredTrial {
            muscle: m,
            trial: t.geometry_trial().expect("a generated trial"),
            fascicle_length: &t.measured_fascicle_length,
            pennation: &t.measured_pennation,
        })
        .collect()
}

/// Figure 4-9's grid: C_apo = 0 … 0.15 (16 values) × n = −0.2 … 1.0 (13 values).
fn grid() -> (Vec<f64>, Vec<f64>) {
    ((0..16).map(|i| 0.01 * i as f64).collect(), (0..13).map(|i| (i as f64 - 2.0) / 10.0).collect())
}

fn bench(c: &mut Criterion) {
    let data = trials_of(1);
    let muscles = thesis_muscles(&data);
    let trials = measured(&data, &muscles);
    let (compliances, shapes) = grid();
    let settings = SolverSettings::default();
    let mut group = c.benchmark_group("sweep_16x13_9_trials");
    group.sample_size(10);
    group.bench_function("serial", |b| {
        b.iter(|| black_box(sweep(&compliances, &shapes, black_box(&trials), &settings).unwrap()))
    });
    #[cfg(feature = "rayon")]
    group.bench_function("parallel", |b| {
        b.iter(|| {
            black_box(
                musculotendon::geometry::sweep_parallel(&compliances, &shapes, black_box(&trials), &settings)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

/// The thesis's 90 trials on the parallel path (the target: ≤ 2 s on 2 threads).
#[cfg(feature = "rayon")]
fn bench_90(c: &mut Criterion) {
    let data = trials_of(10);
    let muscles = thesis_muscles(&data);
    let trials = measured(&data, &muscles);
    assert_eq!(trials.len(), 90);
    let (compliances, shapes) = grid();
    let settings = SolverSettings::default();
    let mut group = c.benchmark_group("sweep_16x13_90_trials");
    group.sample_size(10);
    group.bench_function("parallel", |b| {
        b.iter(|| {
            black_box(
                musculotendon::geometry::sweep_parallel(&compliances, &shapes, black_box(&trials), &settings)
                    .unwrap(),
            )
        })
    });
    let tabulated = tabulated_muscles(&data);
    let trials = measured(&data, &tabulated);
    group.bench_function("parallel_tabulated", |b| {
        b.iter(|| {
            black_box(
                musculotendon::geometry::sweep_parallel(&compliances, &shapes, black_box(&trials), &settings)
                    .unwrap(),
            )
        })
    });
    group.finish();
}

#[cfg(not(feature = "rayon"))]
fn bench_90(_: &mut Criterion) {}

criterion_group!(benches, bench, bench_90);
criterion_main!(benches);
