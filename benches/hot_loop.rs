//! Baseline of the model-evaluation hot loop: one- and two-element force
//! (Eq. 3-1, 3-2) and activation dynamics (Eq. 3-10) over a 100 000-sample
//! trial, including the velocity derivative and the per-trial validation.
//!
//! Criterion reports the time for the whole trial and, through the element
//! throughput, samples per second: ns per sample = 1000 / (Melem/s).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use musculotendon::prelude::*;
use num_traits::Float;
use std::hint::black_box;

const SAMPLES: usize = 100_000;
const L0: f64 = 0.055;
const F_MAX: f64 = 1179.0;

struct Trial<T> {
    length: Vec<T>,
    pennation: Vec<T>,
    total: Vec<T>,
    slow: Vec<T>,
    fast: Vec<T>,
    dt: T,
}

fn c<T: Float>(x: f64) -> T {
    T::from(x).unwrap()
}

/// Ten crank cycles at 80 r.p.m. sampled at 13.3 kHz, in physiological ranges.
fn trial<T: Float>() -> Trial<T> {
    let period = 0.75;
    let dt = 10.0 * period / SAMPLES as f64;
    let phase = |i: usize| 2.0 * std::f64::consts::PI * (i as f64 * dt) / period;
    let series = |f: &dyn Fn(f64) -> f64| (0..SAMPLES).map(|i| c(f(phase(i)))).collect::<Vec<T>>();
    Trial {
        length: series(&|p| L0 * (1.05 + 0.15 * p.sin())),
        pennation: series(&|p| 0.35 - 0.06 * p.sin()),
        total: series(&|p| 0.3 * (1.0 + p.cos())),
        slow: series(&|p| 0.2 * (1.0 + p.cos())),
        fast: series(&|p| 0.1 * (1.0 + (p - 0.4).cos())),
        dt: c(dt),
    }
}

fn bench_one_element<T: Float>(
    c_: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
) {
    let t = trial::<T>();
    let mg =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(c::<T>(F_MAX), c(L0)).unwrap());
    let mut out = vec![T::zero(); SAMPLES];
    c_.bench_function(BenchmarkId::new(name, SAMPLES), |b| {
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
}

/// The same trial through a one-element muscle of other curves (f64).
fn bench_curves<FL, FP, FV>(
    c_: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    muscle: OneElementMuscle<f64, FL, FP, FV>,
) where
    FL: ForceLength<f64>,
    FP: ForceLength<f64>,
    FV: ForceVelocity<f64>,
{
    let t = trial::<f64>();
    let mut out = vec![0.0; SAMPLES];
    c_.bench_function(BenchmarkId::new(name, SAMPLES), |b| {
        b.iter(|| {
            let trial = OneElementTrial {
                fascicle_length: black_box(&t.length),
                pennation: &t.pennation,
                activation: &t.total,
                sample_interval: t.dt,
                boundary: Boundary::Open,
            };
            muscle.force_series_into(&trial, &mut out).unwrap();
            black_box(&out);
        })
    });
}

fn one_element(c: &mut Criterion) {
    use musculotendon::opensim::{
        DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength,
        MillardActiveForceLength, MillardFiberForceLength, MillardForceVelocity,
    };
    let mut group = c.benchmark_group("one_element_force");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    bench_one_element::<f64>(&mut group, "f64");
    bench_one_element::<f32>(&mut group, "f32");
    // The thesis's curves (Otten's) above; OpenSim's De Groote (closed forms)
    // and Millard (quintic Bézier: a solve for the curve parameter per curve
    // per sample) on the same trial.
    let parameters = MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap();
    let de_groote = OneElementMuscle::new(
        parameters,
        DeGrooteActiveForceLength::default(),
        DeGrootePassiveForceLength::default(),
        DeGrooteForceVelocity::default(),
    );
    bench_curves(&mut group, "f64_de_groote", de_groote);
    let millard = OneElementMuscle::new(
        parameters,
        MillardActiveForceLength::default(),
        MillardFiberForceLength::default(),
        MillardForceVelocity::default(),
    );
    bench_curves(&mut group, "f64_millard", millard);
    group.finish();
}

fn two_element(c: &mut Criterion) {
    let mut group = c.benchmark_group("two_element_force");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    let t = trial::<f64>();
    let mg = TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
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

/// The vectorised batch kernels (issue targets: one-element ≤ 10 ns/sample f64, ≤ 6 ns f32;
/// two-element ≤ 15 ns; activation ≤ 5 ns) over 1 M states.
fn batch(c: &mut Criterion) {
    const M: usize = 1_000_000;
    let wave = |scale: f64, offset: f64, amplitude: f64| -> Vec<f64> {
        (0..M).map(|i| offset + amplitude * ((i as f64) * scale).sin()).collect()
    };
    let (l, v, b) = (wave(0.001, L0, 0.3 * L0), wave(0.0013, 0.0, 4.0 * L0), wave(0.0007, 0.35, 0.1));
    let (a, a2) = (wave(0.0011, 0.5, 0.5), wave(0.0017, 0.5, 0.5));
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(M as u64));
    group.sample_size(20);
    let one = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    let mut out = vec![0.0f64; M];
    group.bench_function("one_element_f64", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::OneElementBatch {
                fascicle_length: black_box(&l),
                fascicle_velocity: &v,
                pennation: &b,
                activation: &a,
            };
            one.force_batch_into(&batch, &mut out).unwrap();
            black_box(&out);
        })
    });
    let kernel = one.batch_kernel();
    group.bench_function("one_element_f64_kernel", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::OneElementBatch {
                fascicle_length: black_box(&l),
                fascicle_velocity: &v,
                pennation: &b,
                activation: &a,
            };
            kernel.force_into(&batch, &mut out).unwrap();
            black_box(&out);
        })
    });
    let to32 = |x: &[f64]| x.iter().map(|&y| y as f32).collect::<Vec<f32>>();
    let (l32, v32, b32, a32) = (to32(&l), to32(&v), to32(&b), to32(&a));
    let one32 = OneElementMuscle::thesis(
        MuscleParameters::from_fascicle_slack_length(F_MAX as f32, L0 as f32).unwrap(),
    );
    let mut out32 = vec![0.0f32; M];
    group.bench_function("one_element_f32", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::OneElementBatch {
                fascicle_length: black_box(&l32),
                fascicle_velocity: &v32,
                pennation: &b32,
                activation: &a32,
            };
            one32.force_batch_into(&batch, &mut out32).unwrap();
            black_box(&out32);
        })
    });
    let kernel32 = one32.batch_kernel();
    group.bench_function("one_element_f32_kernel", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::OneElementBatch {
                fascicle_length: black_box(&l32),
                fascicle_velocity: &v32,
                pennation: &b32,
                activation: &a32,
            };
            kernel32.force_into(&batch, &mut out32).unwrap();
            black_box(&out32);
        })
    });
    let two = TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(F_MAX, L0).unwrap());
    group.bench_function("two_element_f64", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::TwoElementBatch {
                fascicle_length: black_box(&l),
                fascicle_velocity: &v,
                pennation: &b,
                slow_activation: &a,
                fast_activation: &a2,
            };
            two.force_batch_into(&batch, &mut out).unwrap();
            black_box(&out);
        })
    });
    let kernel2 = two.batch_kernel();
    group.bench_function("two_element_f64_kernel", |bch| {
        bch.iter(|| {
            let batch = musculotendon::batch::TwoElementBatch {
                fascicle_length: black_box(&l),
                fascicle_velocity: &v,
                pennation: &b,
                slow_activation: &a,
                fast_activation: &a2,
            };
            kernel2.force_into(&batch, &mut out).unwrap();
            black_box(&out);
        })
    });
    let z = ZajacActivation::<f64>::total();
    group.bench_function("activation_f64", |bch| {
        bch.iter(|| {
            z.activation_batch_into(black_box(&a), 0.0005, 0.0, &mut out).unwrap();
            black_box(&out);
        })
    });
    group.finish();
}

/// One active force-length curve over 1 M lengths (0.5 to 1.5 l₀): Otten's
/// (the thesis's), De Groote's closed form and Millard's quintic Bézier
/// curve, each through `ForceLength::force` (the crate's batch kernels are the
/// thesis's muscles only).
fn curves(c: &mut Criterion) {
    use musculotendon::opensim::{DeGrooteActiveForceLength, MillardActiveForceLength};
    const M: usize = 1_000_000;
    let lengths: Vec<f64> = (0..M).map(|i| 1.0 + 0.5 * ((i as f64) * 0.001).sin()).collect();
    let mut group = c.benchmark_group("active_force_length");
    group.throughput(Throughput::Elements(M as u64));
    group.sample_size(20);
    let mut out = vec![0.0f64; M];
    let mut run = |name: &str, curve: &dyn ForceLength<f64>| {
        group.bench_function(name, |bch| {
            bch.iter(|| {
                for (o, &l) in out.iter_mut().zip(black_box(&lengths)) {
                    *o = curve.force(l);
                }
                black_box(&out);
            })
        });
    };
    run("otten", &OttenForceLength::thesis());
    run("de_groote", &DeGrooteActiveForceLength::default());
    run("millard", &MillardActiveForceLength::default());
    group.finish();
}

criterion_group! {
    name = benches;
    // Sized for a 2-core machine: a few seconds per benchmark.
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = one_element, two_element, activation, batch, curves
}
criterion_main!(benches);
