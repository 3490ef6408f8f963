//! Times the crate on the work `benches/peers/run.py` gives numpy, MuJoCo and
//! OpenSim: the thesis's one-element force (Eq. 3-1, 3-4 to 3-8) over 1 M states,
//! and MuJoCo's muscle (gain · act + bias, `musculotendon::mujoco`) on the same
//! states, the work the script times in C against libmujoco.
//! Prints `name ns_per_sample` lines for the script to read.
//!
//! Run with `cargo run --release --example peer_timing`.

use musculotendon::batch::OneElementBatch;
use musculotendon::mujoco::MujocoMuscle;
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementState};
use std::time::Instant;

fn main() -> musculotendon::Result<()> {
    let n = 1_000_000;
    let l0 = 0.055;
    // The same deterministic states as the script: length 0.6–1.5 l0, velocity −5…+2 l0/s, β 0.2–0.5 rad.
    let t = |i: usize, k: f64| ((i as f64) * k).sin() * 0.5 + 0.5;
    let length: Vec<f64> = (0..n).map(|i| l0 * (0.6 + 0.9 * t(i, 0.001))).collect();
    let velocity: Vec<f64> = (0..n).map(|i| l0 * (-5.0 + 7.0 * t(i, 0.0013))).collect();
    let pennation: Vec<f64> = (0..n).map(|i| 0.2 + 0.3 * t(i, 0.0007)).collect();
    let activation: Vec<f64> = (0..n).map(|i| t(i, 0.0011)).collect();
    let muscle = OneElementMuscle::thesis(MuscleParameters::<f64>::from_fascicle_slack_length(1179.0, l0)?);
    let mut out = vec![0.0; n];
    // Best of 15: this shared machine's timings drift between runs (benches/peers/limits.md).
    let best_of = |f: &mut dyn FnMut()| {
        (0..15)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let batch = OneElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        activation: &activation,
    };
    let t_batch = best_of(&mut || muscle.force_batch_into(&batch, &mut out).unwrap_or(()));
    let mut checksum = out.iter().sum::<f64>();
    println!("sum_thesis {checksum:.17e}");
    let kernel = muscle.batch_kernel();
    let t_kernel = best_of(&mut || kernel.force_into(&batch, &mut out).unwrap_or(()));
    checksum += out.iter().sum::<f64>();
    let t_scalar = best_of(&mut || {
        for i in 0..n {
            out[i] = muscle
                .force(&OneElementState {
                    fascicle_length: length[i],
                    fascicle_velocity: velocity[i],
                    pennation: pennation[i],
                    activation: activation[i],
                })
                .map_or(f64::NAN, |f| f.along_tendon);
        }
    });
    checksum += out.iter().sum::<f64>();
    // MuJoCo's default muscle on a transmission spanning (0.6–1.5) l0, as in benches/peers/c_peers.c.
    let mj = MujocoMuscle::new(MujocoMuscle::<f64>::DEFAULT_PRM, [0.6 * l0, 1.5 * l0], 1.0)?;
    let t_mujoco = best_of(&mut || {
        for (o, ((&l, &v), &a)) in out.iter_mut().zip(length.iter().zip(&velocity).zip(&activation)) {
            *o = mj.actuator_force(l, v, a);
        }
        std::hint::black_box(&out);
    });
    println!("sum_mujoco {:.17e}", out.iter().sum::<f64>());
    checksum += out.iter().sum::<f64>();
    println!("musculotendon_mujoco {:.3}", t_mujoco / n as f64 * 1e9);
    println!("musculotendon_batch {:.3}", t_batch / n as f64 * 1e9);
    println!("musculotendon_kernel {:.3}", t_kernel / n as f64 * 1e9);
    println!("musculotendon_scalar {:.3}", t_scalar / n as f64 * 1e9);
    println!("checksum {checksum:.6}");
    musculotendon_unit()?;
    Ok(())
}

/// One `DeGrooteFregly2016Muscle` over 1 s as `tests/data/degroote_forward_pennate.csv`
/// (the case the script also has OpenSim simulate): seconds of CPU per simulated
/// second for the adaptive integrator (tolerance 1e-8) and the BDF2 fixed step at
/// 1 and 8 kHz, and each one's largest tendon-force difference from OpenSim's
/// 1e-10-accurate reference, in F_max.
fn musculotendon_unit() -> musculotendon::Result<()> {
    use musculotendon::musculotendon::{
        Adaptive, DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
    };
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/degroote_forward_pennate.csv");
    let text = std::fs::read_to_string(path)
        .map_err(|_| musculotendon::Error::EmptySeries { series: "reference" })?;
    let reference: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("time"))
        .filter_map(|l| l.split(',').nth(7).and_then(|x| x.parse().ok()))
        .collect();
    let unit = MusculotendonUnit::de_groote(&DeGrooteParameters {
        pennation_angle_at_optimal: 10f64.to_radians(),
        ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
    })?;
    let inputs = |refine: usize| {
        let dt = 1e-3 / refine as f64;
        let n = 1000 * refine + 1;
        let mtu: Vec<f64> =
            (0..n).map(|i| 0.3 + 0.012 * (std::f64::consts::TAU * i as f64 * dt).sin()).collect();
        let u: Vec<f64> =
            (0..n).map(|i| 0.5 + 0.45 * (3.0 * std::f64::consts::PI * i as f64 * dt).sin()).collect();
        (mtu, u, dt)
    };
    let best_of = |f: &mut dyn FnMut() -> Vec<f64>| {
        let mut best = f64::INFINITY;
        let mut force = Vec::new();
        for _ in 0..20 {
            let start = Instant::now();
            force = f();
            best = best.min(start.elapsed().as_secs_f64());
        }
        (best, force)
    };
    let error = |force: &[f64], stride: usize| {
        reference.iter().enumerate().map(|(k, r)| (force[k * stride] - r).abs() / 1000.0).fold(0.0, f64::max)
    };
    for (name, refine, adaptive) in
        [("adaptive", 1, true), ("fixed_1khz", 1, false), ("fixed_8khz", 8, false)]
    {
        let (mtu, u, dt) = inputs(refine);
        let trial = MusculotendonTrial {
            mtu_length: &mtu,
            excitation: &u,
            sample_interval: dt,
            start: Start::Equilibrium { activation: 0.5 },
        };
        let (seconds, force) = best_of(&mut || {
            let out = if adaptive {
                unit.simulate_adaptive(&trial, &Adaptive::default())
            } else {
                unit.simulate(&trial, &FixedStep::default())
            };
            out.map(|o| o.tendon_force).unwrap_or_default()
        });
        println!("musculotendon_unit_{name} {seconds:.6e}");
        println!("musculotendon_unit_{name}_error {:.3e}", error(&force, refine));
    }
    if let Ok(dir) = std::env::var("MUSCULOTENDON_PEER_LAB") {
        lab(std::path::Path::new(&dir))?;
    }
    Ok(())
}

/// The lab-data work the script gives scipy, ezc3d and OpenSim: the classical
/// EMG route's band-pass over 8 channels × 15 s at 2 kHz (benches/emg.rs's
/// signals), and reading the C3D and .sto the script wrote to `dir`. Seconds.
fn lab(dir: &std::path::Path) -> musculotendon::Result<()> {
    use musculotendon::io::{self, Angles};
    use musculotendon::signal::{Band, Sos};
    let n = 15 * 2000;
    let channels: Vec<Vec<f64>> = (0..8)
        .map(|ch| {
            (0..n)
                .map(|i| ((i * (7 + ch)) as f64 * 0.0137).sin() + ((i * 31) as f64 * 0.2).cos() * 0.3)
                .collect()
        })
        .collect();
    let refs: Vec<&[f64]> = channels.iter().map(Vec::as_slice).collect();
    let band = Sos::butterworth(4, Band::BandPass(20.0, 450.0), 2000.0)?;
    let best = |reps: usize, f: &mut dyn FnMut()| {
        (0..reps)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let sum: f64 = band.filtfilt_channels(&refs)?.iter().flatten().sum();
    println!("lab_filtfilt_sum {sum:.17e}");
    let t = best(15, &mut || drop(band.filtfilt_channels(&refs)));
    println!("lab_filtfilt_channels {t:.6e}");
    let mut out = vec![Vec::new(); refs.len()];
    let t = best(15, &mut || drop(band.filtfilt_channels_into(&refs, &mut out)));
    println!("lab_filtfilt_channels_into {t:.6e}");
    let t = best(15, &mut || refs.iter().for_each(|c| drop(band.filtfilt(c))));
    println!("lab_filtfilt_each {t:.6e}");
    let c3d = dir.join("peer.c3d");
    io::read_c3d(&c3d)?;
    let t = best(7, &mut || drop(io::read_c3d(&c3d)));
    println!("lab_read_c3d {t:.6e}");
    let sto = dir.join("peer.sto");
    io::read_sto(&sto, Angles::None)?;
    let t = best(7, &mut || drop(io::read_sto(&sto, Angles::None)));
    println!("lab_read_sto {t:.6e}");
    Ok(())
}
