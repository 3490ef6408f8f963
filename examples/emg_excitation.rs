//! From a raw EMG trace to slow, fast and total excitations and activations
//! (thesis 2.2.4, 3.2.4), on **synthetic** EMG.
//!
//! Run with `cargo run --release --example emg_excitation`.
//!
//! The synthetic MG EMG (2 kHz, 10 cycles at 80 r.p.m., "recorded on the left
//! limb", whose crank leads the right one by 180°) is a sum of a slow-unit
//! component (tones at 40–90 Hz, active around 270° of the right crank's cycle,
//! i.e. the left limb's downstroke) and a fast-unit component (tones at
//! 150–320 Hz, later and briefer, around 320°), with random phases from a fixed
//! seed. A
//! "maximum-effort" trial of the same components at higher amplitude is the
//! normalising reference. Steps: wavelet intensities (von Tscharner's bank for
//! the total; Table 3-2's MG wavelets for slow and fast); excitation
//! sqrt(I / I_ref,max); the 180° shift to the right limb; cycles resampled on a
//! 360-point crank-angle grid and averaged; activation through Zajac dynamics
//! (Table 3-3) at the cycle's periodic steady state; slow + fast scaled to the
//! reference's total activation (3.2.4).

use musculotendon::Result;
use musculotendon::activation::{ZajacActivation, periodic_activation, summed_activation_scale};
use musculotendon::cycle::{
    angular_velocity_from_cadence, contralateral_shift, crank_angle_from_cadence, cycle_statistics,
    resample_cycles,
};
use musculotendon::emg::{IntensityAnalysis, OptimizedWavelets, excitation, reference_peak};
use std::f64::consts::{PI, TAU};

const FS: f64 = 2000.0;
const CADENCE_RPM: f64 = 80.0;
const CYCLES: usize = 10;
const GRID: usize = 360;

/// A small deterministic generator (LCG) for tone phases.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Envelope (0…1) peaking at `centre_deg` with a given sharpness.
fn envelope(theta: f64, centre_deg: f64, sharpness: i32) -> f64 {
    (0.5 * (1.0 + (theta - centre_deg.to_radians()).cos())).powi(sharpness)
}

/// Synthetic EMG: slow and fast components with amplitudes `slow` and `fast` (V).
fn synthetic_emg(crank: &[f64], slow: f64, fast: f64, seed: u64) -> Vec<f64> {
    let mut rng = Lcg(seed);
    let slow_tones: Vec<(f64, f64)> = (0..12).map(|k| (40.0 + 4.5 * k as f64, TAU * rng.next())).collect();
    let fast_tones: Vec<(f64, f64)> = (0..12).map(|k| (150.0 + 15.0 * k as f64, TAU * rng.next())).collect();
    crank
        .iter()
        .enumerate()
        .map(|(i, &theta)| {
            let t = i as f64 / FS;
            let s: f64 = slow_tones.iter().map(|&(f, p)| (TAU * f * t + p).sin()).sum::<f64>() / 12f64.sqrt();
            let f: f64 = fast_tones.iter().map(|&(f, p)| (TAU * f * t + p).sin()).sum::<f64>() / 12f64.sqrt();
            slow * envelope(theta, 270.0, 4) * s
                + fast * envelope(theta, 320.0, 10) * f
                + 2e-6 * (TAU * 0.37 * i as f64).sin()
        })
        .collect()
}

fn main() -> Result<()> {
    let omega = angular_velocity_from_cadence(CADENCE_RPM)?;
    let samples = (CYCLES as f64 * TAU / omega * FS) as usize + 1;
    let crank = crank_angle_from_cadence(samples, 1.0 / FS, omega, 0.0)?;
    let trial = synthetic_emg(&crank, 0.2e-3, 0.15e-3, 7);
    let reference = synthetic_emg(&crank, 0.45e-3, 0.45e-3, 11);

    let mg = OptimizedWavelets::<f64>::medial_gastrocnemius();
    let mut bank = IntensityAnalysis::von_tscharner(FS)?;
    let mut slow_fast = IntensityAnalysis::new(vec![mg.low, mg.high], FS, 0.05)?;
    let (total_i, ref_total_i) = (bank.analyze(&trial)?.total(), bank.analyze(&reference)?.total());
    let (sf, ref_sf) = (slow_fast.analyze(&trial)?, slow_fast.analyze(&reference)?);

    // Excitation: sqrt(intensity / peak of the reference trial), per component.
    let excitations = [
        excitation(&total_i, reference_peak(&ref_total_i)?)?,
        excitation(&sf.per_wavelet[0], reference_peak(&ref_sf.per_wavelet[0])?)?,
        excitation(&sf.per_wavelet[1], reference_peak(&ref_sf.per_wavelet[1])?)?,
    ];
    let reference_excitations = [
        excitation(&ref_total_i, reference_peak(&ref_total_i)?)?,
        excitation(&ref_sf.per_wavelet[0], reference_peak(&ref_sf.per_wavelet[0])?)?,
        excitation(&ref_sf.per_wavelet[1], reference_peak(&ref_sf.per_wavelet[1])?)?,
    ];

    // Cycle-average on a 360-point grid, then shift the left-limb EMG by 180° to the right limb.
    let mean_cycle = |series: &[f64]| -> Result<Vec<f64>> {
        let cycles = resample_cycles(&crank, series, GRID)?;
        contralateral_shift(&cycle_statistics(&cycles)?.mean)
    };
    let [total, slow, fast] =
        [mean_cycle(&excitations[0])?, mean_cycle(&excitations[1])?, mean_cycle(&excitations[2])?];
    let [ref_total, ref_slow, ref_fast] = [
        mean_cycle(&reference_excitations[0])?,
        mean_cycle(&reference_excitations[1])?,
        mean_cycle(&reference_excitations[2])?,
    ];

    // Activation (Eq. 3-10, Table 3-3) at the periodic steady state of the cycle.
    let dt = TAU / omega / GRID as f64;
    let activate = |z: ZajacActivation<f64>, e: &[f64]| periodic_activation(&z, e, dt, 1e-12, 200);
    let (a_total, a_slow, a_fast) = (
        activate(ZajacActivation::total(), &total)?,
        activate(ZajacActivation::slow(), &slow)?,
        activate(ZajacActivation::fast(), &fast)?,
    );
    let (r_total, r_slow, r_fast) = (
        activate(ZajacActivation::total(), &ref_total)?,
        activate(ZajacActivation::slow(), &ref_slow)?,
        activate(ZajacActivation::fast(), &ref_fast)?,
    );
    let k = summed_activation_scale(&r_slow, &r_fast, &r_total)?;

    println!(
        "SYNTHETIC MG EMG, {CYCLES} cycles at {CADENCE_RPM} r.p.m., 2 kHz (see the example's doc comment)"
    );
    println!(
        "slow/fast wavelets: Table 3-2 MG ({:.2} Hz, {:.3}) / ({:.2} Hz, {:.3}); slow+fast scale to reference total: {k:.3}",
        mg.low.centre_frequency(),
        mg.low.scale(),
        mg.high.centre_frequency(),
        mg.high.scale()
    );
    println!();
    println!(
        "{:>6} | {:>7} {:>7} {:>7} | {:>8} {:>8} {:>8}",
        "crank", "e total", "e slow", "e fast", "a total", "a slow", "a fast"
    );
    println!("{:>6} | {:>7} {:>7} {:>7} | {:>8} {:>8} {:>8}", "(°)", "", "", "", "", "(×k)", "(×k)");
    for j in (0..GRID).step_by(30) {
        println!(
            "{:>6} | {:>7.3} {:>7.3} {:>7.3} | {:>8.3} {:>8.3} {:>8.3}",
            j * 360 / GRID,
            total[j],
            slow[j],
            fast[j],
            a_total[j],
            k * a_slow[j],
            k * a_fast[j]
        );
    }
    let peak =
        |s: &[f64]| (0..s.len()).fold(0, |b, i| if s[i] > s[b] { i } else { b }) as f64 * 360.0 / GRID as f64;
    println!();
    println!(
        "peak crank angle (right limb, after the 180° shift): slow excitation {:.0}°, fast excitation {:.0}° (synthetic truth: 90° and 140°)",
        peak(&slow),
        peak(&fast)
    );
    let _ = PI;
    Ok(())
}
