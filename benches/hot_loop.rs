//! Baseline of the model-evaluation hot loop: one- and two-element force
//! (Eq. 3-1, 3-2) over a 100 000-sample trial, including the velocity
//! derivative and the per-trial validation.
//!
//! Criterion reports the time for the whole trial and, through the element
//! throughput, samples per second; time per sample = trial time / 100 000.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use musculotendon::prelude::*;
use std::hint::black_box;

const SAMPLES: usize = 100_000;
const L0: f64 = 0.055;

struct Trial<T> {
    length: Vec<T>,
    pennation: Vec<T>,
    total: Vec<T>,
    slow: Vec<T>,
    fast: Vec<T>,
    dt: T,
}

/// Ten crank cycles at 80 r.p.m. sampled at 13.3 kHz, in physiological ranges.
fn trial<T: num_traits::Float>() -> Trial<T> {
    let c = |x: f64| T::from(x).unwrap();
    let period = 0.75;
    let dt = 10.0 * period / SAMPLES as f64;
    let phase = |i: usize| 2.0 * std::f64::consts::PI * (i as f64 * dt) / period;
    Trial {
        length: (0..SAMPLES).map(|i| c(L0 * (1.05 + 0.15 * phase(i).sin()))).collect(),
        pennation: (0..SAMPLES).map(|i| c(0.35 - 0.06 * phase(i).sin())).collect(),
        total: (0..SAMPLES).map(|i| c(0.3 * (1.0 + phase(i).cos()))).collect(),
        slow: (0..SAMPLES).map(|i| c(0.2 * (1.0 + phase(i).cos()))).collect(),
        fast: (0..SAMPLES).map(|i| c(0.1 * (1.0 + (phase(i) - 0.4).cos()))).collect(),
        dt: c(dt),
    }
}

fn one_element(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_element_force");
    group.throughput(Throughput::Elements(SAMPLES as u64));

    let t = trial::<f64>();
    let mg = OneElementMuscle::thesis(MuscleParameters::new(1179.0, L0).unwrap());
    let mut out = vec![0.0f64; SAMPLES];
    group.bench_function(BenchmarkId::new("f64", SAMPLES), |b| {
        b.iter(|| {
            let trial = OneElementTrial {
                fascicle_length: black_box(&t.length),
                pennation: &t.pennation,
                activation: &t.total,
                sample_interval: t.dt,
                boundary: Boundary::Open,
            };
            mg.force_series_into(&trial, &mut out).unwrap();
            black_box(&out);
        })
    });

    let t = trial::<f32>();
    let mg = OneElementMuscle::thesis(MuscleParameters::new(1179.0f32, L0 as f32).unwrap());
    let mut out = vec![0.0f32; SAMPLES];
    group.bench_function(BenchmarkId::new("f32", SAMPLES), |b| {
        b.iter(|| {
            let trial = OneElementTrial {
                fascicle_length: black_box(&t.length),
                pennation: &t.pennation,
                activation: &t.total,
                sample_interval: t.dt,
                boundary: Boundary::Open,
            };
            mg.force_series_into(&trial, &mut out).unwrap();
            black_box(&out);
        })
    });
    group.finish();
}

fn two_element(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_element_force");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    let t = trial::<f64>();
    let mg = TwoElementMuscle::thesis(MuscleParameters::new(1179.0, L0).unwrap());
    let mut out = vec![0.0f64; SAMPLES];
    group.bench_function(BenchmarkId::new("f64", SAMPLES), |b| {
        b.iter(|| {
            let trial = TwoElementTrial {
                fascicle_length: black_box(&t.length),
                pennation: &t.pennation,
                slow_activation: &t.slow,
                fast_activation: &t.fast,
                sample_interval: t.dt,
                boundary: Boundary::Open,
            };
            mg.force_series_into(&trial, &mut out).unwrap();
            black_box(&out);
        })
    });
    group.finish();
}

fn activation(c: &mut Criterion) {
    let mut group = c.benchmark_group("activation_dynamics");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    let t = trial::<f64>();
    let z = ZajacActivation::total();
    let mut out = vec![0.0f64; SAMPLES];
    group.bench_function(BenchmarkId::new("f64", SAMPLES), |b| {
        b.iter(|| {
            musculotendon::activation::activation_from_excitation_into(
                &z,
                black_box(&t.total),
                t.dt,
                0.0,
                &mut out,
            )
            .unwrap();
            black_box(&out);
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // Sized for a 2-core machine: a few seconds per benchmark.
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = one_element, two_element, activation
}
criterion_main!(benches);
