//! Musculotendon units: the implicit fixed step (one second at 1 kHz; the
//! throughput gives ns per step), the adaptive integrator over one second at
//! tolerance 1e-8, and 40 units over one 1000-sample trial (serial, and with
//! the `rayon` feature on both cores).
//!
//! The unit is OpenSim's `DeGrooteFregly2016Muscle` (10° at optimal length,
//! default tendon), driven as in `tests/data/degroote_forward_pennate.csv`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use musculotendon::musculotendon::{
    Adaptive, DeGrooteParameters, DeGrooteUnit, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
    TendonCompliance, UnitSet,
};
use std::f64::consts::PI;
use std::hint::black_box;

const SAMPLES: usize = 1001;
const DT: f64 = 1e-3;

fn unit(pennation_deg: f64) -> DeGrooteUnit<f64> {
    MusculotendonUnit::de_groote(&DeGrooteParameters {
        pennation_angle_at_optimal: pennation_deg.to_radians(),
        ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
    })
    .unwrap()
}

fn inputs() -> (Vec<f64>, Vec<f64>) {
    let t = |i: usize| i as f64 * DT;
    let mtu = (0..SAMPLES).map(|i| 0.3 + 0.012 * (2.0 * PI * t(i)).sin()).collect();
    let u = (0..SAMPLES).map(|i| 0.5 + 0.45 * (3.0 * PI * t(i)).sin()).collect();
    (mtu, u)
}

fn one_unit(c: &mut Criterion) {
    let (mtu, u) = inputs();
    let trial = MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &u,
        sample_interval: DT,
        start: Start::Equilibrium { activation: 0.5 },
    };
    let compliant = unit(10.0);
    let rigid = unit(10.0).with_tendon_compliance(TendonCompliance::Rigid);
    let mut group = c.benchmark_group("musculotendon");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    group.bench_function("fixed_step_1s_1kHz", |b| {
        b.iter(|| black_box(compliant.simulate(black_box(&trial), &FixedStep::default()).unwrap()))
    });
    group.bench_function("fixed_step_1s_1kHz_rigid", |b| {
        b.iter(|| black_box(rigid.simulate(black_box(&trial), &FixedStep::default()).unwrap()))
    });
    group.bench_function("adaptive_1s_tol_1e-8", |b| {
        b.iter(|| black_box(compliant.simulate_adaptive(black_box(&trial), &Adaptive::default()).unwrap()))
    });
    group.finish();
}

/// A limb's worth of units (40, pennation 0–19.5°) over one trial.
fn many_units(c: &mut Criterion) {
    let (mtu, u) = inputs();
    let units: Vec<DeGrooteUnit<f64>> = (0..40).map(|i| unit(0.5 * i as f64)).collect();
    let set = UnitSet::new(units);
    let trials: Vec<MusculotendonTrial<'_, f64>> = (0..40)
        .map(|_| MusculotendonTrial {
            mtu_length: &mtu,
            excitation: &u,
            sample_interval: DT,
            start: Start::Equilibrium { activation: 0.5 },
        })
        .collect();
    let mut group = c.benchmark_group("musculotendon_40_units");
    group.throughput(Throughput::Elements(40 * SAMPLES as u64));
    group.bench_function("serial", |b| {
        b.iter(|| black_box(set.simulate(&trials, &FixedStep::default()).unwrap()))
    });
    #[cfg(feature = "rayon")]
    group.bench_function("rayon", |b| {
        b.iter(|| black_box(set.simulate_parallel(&trials, &FixedStep::default()).unwrap()))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = one_unit, many_units
}
criterion_main!(benches);
