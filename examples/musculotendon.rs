//! A musculotendon unit driven by MTU length and excitation: the thesis's
//! medial gastrocnemius (one-element model of 3.2.1, total-excitation Zajac
//! dynamics of Table 3-3) in series with its Achilles tendon (Eq. 3-11, the
//! Table 3-1 stiffness, 40 N/mm toe) through the thesis's 3D geometry
//! (C_apo = 0.06, n = 0.3), over pedalling at 80 r.p.m. and 44 N·m.
//!
//! Run with `cargo run --release --example musculotendon`; it writes
//! `figures/musculotendon.svg` and prints the numbers.
//!
//! **The data are synthetic**: the MTU length and the excitation come from the
//! crate's synthetic cycling lab (`synthetic::generate`, subject 1 of Table
//! 3-1), whose "true" muscle is a two-element model with other force-velocity
//! constants. The unit is driven by the lab's MTU length and total excitation
//! alone and predicts fibre length, tendon length and force, which are set
//! beside the lab's truth. Four crank cycles are run from equilibrium; the
//! last, at the periodic steady state, is reported.

#[path = "figures/plot.rs"]
#[allow(dead_code)] // the figures' shared helpers; this example draws lines only
mod plot;

use musculotendon::geometry::{ConstantVolume, InitialState};
use musculotendon::musculotendon::{
    FixedStep, MusculotendonTrial, MusculotendonUnit, NormalizingLength, Start, ThesisPennation,
};
use musculotendon::prelude::*;
use musculotendon::synthetic::{LabSettings, Muscle, generate};
use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1};
use plot::{BLACK, BLUE, GREY, Line, Panel, RED};
use std::path::Path;

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let subject = &TABLE_3_1[0];
    let condition = &CHAPTER_3_CONDITIONS[4]; // 80 r.p.m., 44 N·m
    let lab = generate(subject, Muscle::MedialGastrocnemius, condition, &LabSettings::default())?;
    let n = lab.mtu_length.len();
    let cycles = 4;

    // The unit: the lab's tendon, the thesis's one-element MG, and the 3D
    // geometry with its reference (unloaded) state at 270° of the crank cycle.
    let i = lab.initial_index;
    let reference = InitialState::new(lab.fascicle_length[i], lab.pennation[i], lab.belly_length[i])?;
    let pennation = ThesisPennation::constant_volume(&ConstantVolume::new(0.06, 0.3)?, &reference);
    let unit = MusculotendonUnit::new(
        ZajacActivation::total(),
        OneElementMuscle::thesis(lab.parameters),
        lab.tendon,
        pennation,
        NormalizingLength::FascicleSlackLength,
    );

    let mtu: Vec<f64> = lab.mtu_length.iter().copied().cycle().take(cycles * n).collect();
    let excitation: Vec<f64> = lab.excitation.total.iter().copied().cycle().take(cycles * n).collect();
    let out = unit.simulate(
        &MusculotendonTrial {
            mtu_length: &mtu,
            excitation: &excitation,
            sample_interval: lab.sample_interval,
            start: Start::Equilibrium { activation: lab.activation.total[0] },
        },
        &FixedStep::default(),
    )?;
    let last = (cycles - 1) * n..cycles * n;
    let cycle = |v: &[f64]| v[last.clone()].to_vec();
    let (tendon_force, fiber_length, tendon_length, belly) = (
        cycle(&out.tendon_force),
        cycle(&out.fiber_length),
        cycle(&out.tendon_length),
        cycle(&out.length_along_tendon),
    );

    let span = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let f_max = lab.parameters.max_isometric_force();
    let score = Comparison::new(&tendon_force, &lab.force, f_max)?;
    println!(
        "Musculotendon unit, thesis MG with its Achilles tendon (SYNTHETIC data: see the example's doc)"
    );
    println!(
        "  subject 1 (Table 3-1): F_max {f_max:.0} N, tendon {:.1} N/mm; 80 r.p.m., 44 N·m; Δt = {:.2} ms",
        lab.tendon.linear_stiffness() / 1e3,
        lab.sample_interval * 1e3
    );
    println!("  MTU length change (peak to peak)      {:6.2} mm", span(&lab.mtu_length) * 1e3);
    println!("  belly length change                   {:6.2} mm", span(&belly) * 1e3);
    println!(
        "  tendon length change                  {:6.2} mm ({:.0} % of the MTU's)",
        span(&tendon_length) * 1e3,
        100.0 * span(&tendon_length) / span(&lab.mtu_length)
    );
    println!(
        "  fibre length change                   {:6.2} mm (lab truth {:.2} mm)",
        span(&fiber_length) * 1e3,
        span(&lab.fascicle_length) * 1e3
    );
    println!(
        "  peak tendon force                     {:6.0} N  (lab truth {:.0} N)",
        tendon_force.iter().cloned().fold(0.0, f64::max),
        lab.force.iter().cloned().fold(0.0, f64::max)
    );
    println!(
        "  unit vs lab force: r² = {:.3}, RMSE = {:.1} % F_max",
        score.r_squared,
        100.0 * score.normalized_rmse
    );
    let evaluations: usize = out.evaluations.iter().sum();
    println!(
        "  {} samples, {:.1} force-balance evaluations per sample",
        out.len(),
        evaluations as f64 / out.len() as f64
    );

    let degrees = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        v.iter().enumerate().map(|(k, x)| (360.0 * k as f64 / n as f64, x * scale)).collect()
    };
    let centred = |v: &[f64]| -> Vec<f64> {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| x - mean).collect()
    };
    std::fs::create_dir_all("figures")?;
    let path = Path::new("figures/musculotendon.svg");
    plot::panels(
        path,
        "Musculotendon unit (thesis MG + Achilles tendon, 3D geometry) driven by SYNTHETIC MTU length and excitation",
        3,
        &[
            Panel::new(
                "A: length changes about the mean",
                "crank angle (°)",
                "length change (mm)",
                vec![
                    Line::new("MTU", degrees(&centred(&lab.mtu_length), 1e3), BLACK),
                    Line::new("belly", degrees(&centred(&belly), 1e3), BLUE),
                    Line::new("tendon", degrees(&centred(&tendon_length), 1e3), RED),
                ],
            )
            .crank_angle(),
            Panel::new(
                "B: fibre length",
                "crank angle (°)",
                "fibre length (mm)",
                vec![
                    Line::new("unit", degrees(&fiber_length, 1e3), BLUE),
                    Line::new("lab truth", degrees(&lab.fascicle_length, 1e3), GREY).dashed(),
                ],
            )
            .crank_angle(),
            Panel::new(
                "C: tendon force",
                "crank angle (°)",
                "tendon force (N)",
                vec![
                    Line::new("unit", degrees(&tendon_force, 1.0), RED),
                    Line::new("lab truth", degrees(&lab.force, 1.0), GREY).dashed(),
                ],
            )
            .crank_angle(),
        ],
    )?;
    println!("  wrote {}", path.display());
    Ok(())
}
