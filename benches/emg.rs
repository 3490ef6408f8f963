//! EMG intensity analysis of a thesis-length trial: 15 s at 2 kHz, all 11
//! wavelets of von Tscharner's bank, 50 ms smoothing.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use musculotendon::emg::IntensityAnalysis;
use std::hint::black_box;

fn intensity(c: &mut Criterion) {
    let fs = 2000.0;
    let n = 15 * 2000;
    // A deterministic broadband test signal (sum of incommensurate tones).
    let signal: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1..40)
                .map(|k| ((k as f64 * 11.3 + 5.0) * std::f64::consts::TAU * t + k as f64).sin() / k as f64)
                .sum()
        })
        .collect();
    let mut analysis = IntensityAnalysis::von_tscharner(fs).unwrap();
    let mut group = c.benchmark_group("emg_intensity");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("15s_2kHz_11_wavelets", |b| {
        b.iter(|| black_box(analysis.analyze(black_box(&signal)).unwrap()))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = intensity
}
criterion_main!(benches);
