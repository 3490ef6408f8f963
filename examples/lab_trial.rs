//! Lab files to muscle forces and an ankle moment: an OpenSim model and its
//! MuscleAnalysis, a C3D of EMG, the classical EMG route, the model's muscles
//! as the crate's musculotendon units, and the results written as `.sto`,
//! CSV and SVG.
//!
//! Run with `cargo run --release --example lab_trial`; it writes
//! `figures/lab_trial.sto`, `figures/lab_trial.csv` and `figures/lab_trial.svg`.
//!
//! The files are the committed test files of `tests/data/io/`, written by
//! OpenSim 4.6 and ezc3d (`tests/data/generate_io_files.py`): a model of a
//! leg with a `DeGrooteFregly2016Muscle` (mg), a `Millard2012EquilibriumMuscle`
//! (lg), a `Thelen2003Muscle` (sol) and a `RigidTendonMuscle` (ta, which the
//! crate does not model and reports); its MuscleAnalysis over one second of
//! a cycling-like motion; and a C3D of **synthetic** EMG (noise under one
//! burst per muscle) over the same second.

#[path = "figures/plot.rs"]
#[allow(dead_code)] // the figures' shared helpers; this example draws lines only
mod plot;

use musculotendon::emg::{EnvelopeSettings, emg_envelope, normalized_intensity, reference_peak};
use musculotendon::io::{self, MuscleAnalysis, Table};
use musculotendon::lab::{Interpolation, LabTrial};
use musculotendon::musculotendon::{FixedStep, MusculotendonTrial, MusculotendonUnit, Start};
use plot::{BLACK, BLUE, GREEN, Line, Panel, RED};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/io").join(name)
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    // 1. The model, its MuscleAnalysis and the EMG.
    let model = io::read_osim(data("leg.osim"))?;
    let analysis = MuscleAnalysis::read(data(""), "leg")?;
    let lengths = analysis.lengths.to_trial(1e-6)?;
    let c3d = io::read_c3d(data("cycling.c3d"))?;
    let emg = c3d.analog.as_ref().ok_or("the C3D has no analog channels")?;
    println!("Model `{}`: {} muscles", model.name, model.muscles.len());
    for m in &model.muscles {
        match m.supported() {
            Ok(()) => println!("  {:4} {}", m.name, m.class),
            Err(e) => println!("  {:4} {} — skipped: {e}", m.name, m.class),
        }
    }
    println!(
        "MuscleAnalysis: {} samples at {} Hz; C3D: {} EMG channels at {} Hz ({})",
        lengths.len(),
        lengths.sampling_rate(),
        emg.channels().len(),
        emg.sampling_rate(),
        emg.unit("EMG_MG")?
    );

    // 2. The classical EMG route: band-pass 20–450 Hz, rectify, 6 Hz envelope,
    // normalised to the trial's peak, then onto the analysis's 100 Hz.
    let mut envelopes = LabTrial::new(0.0, emg.sampling_rate(), emg.len())?;
    for name in ["EMG_MG", "EMG_LG", "EMG_SOL"] {
        let envelope = emg_envelope(emg.channel(name)?, emg.sampling_rate(), &EnvelopeSettings::default())?;
        let excitation = normalized_intensity(&envelope, reference_peak(&envelope)?)?;
        envelopes.add_channel(name, "", excitation.iter().map(|e| e.clamp(0.0, 1.0)).collect())?;
    }
    let excitation = envelopes.resample(lengths.sampling_rate(), Interpolation::Linear)?;
    let n = lengths.len().min(excitation.len());
    let dt = lengths.sample_interval();

    // 3. The model's muscles as the crate's units, driven by MTU length and excitation.
    let trial = |muscle: &str, emg: &str| -> musculotendon::Result<(Vec<f64>, Vec<f64>)> {
        Ok((lengths.channel(muscle)?[..n].to_vec(), excitation.channel(emg)?[..n].to_vec()))
    };
    fn run<'a>(mtu: &'a [f64], u: &'a [f64], dt: f64) -> MusculotendonTrial<'a, f64> {
        MusculotendonTrial {
            mtu_length: mtu,
            excitation: u,
            sample_interval: dt,
            start: Start::Equilibrium { activation: u[0] },
        }
    }
    let settings = FixedStep::default();
    let (mg_l, mg_u) = trial("mg", "EMG_MG")?;
    let mg = MusculotendonUnit::de_groote(model.muscle("mg")?.de_groote()?)?
        .simulate(&run(&mg_l, &mg_u, dt), &settings)?;
    let (lg_l, lg_u) = trial("lg", "EMG_LG")?;
    let lg = MusculotendonUnit::millard2012(model.muscle("lg")?.millard()?)?
        .simulate(&run(&lg_l, &lg_u, dt), &settings)?;
    let (sol_l, sol_u) = trial("sol", "EMG_SOL")?;
    let sol = MusculotendonUnit::thelen2003(model.muscle("sol")?.thelen()?)?
        .simulate(&run(&sol_l, &sol_u, dt), &settings)?;

    // 4. Their moment about the ankle: M = Σ F r with the MuscleAnalysis's moment arms.
    let forces: Vec<(&str, &[f64])> =
        vec![("mg", &mg.tendon_force), ("lg", &lg.tendon_force), ("sol", &sol.tendon_force)];
    let moment = analysis.joint_moment("ankle_angle", &forces)?;
    let peak = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    for (name, f) in &forces {
        println!("  {name:4} peak tendon force {:7.1} N", peak(f));
    }
    println!(
        "  ankle moment of the three: {:.1} to {:.1} N·m",
        -peak(&moment.iter().map(|m| -m).collect::<Vec<_>>()),
        peak(&moment)
    );

    // 5. The results as .sto (OpenSim reads it) and CSV, and a figure.
    let mut results = LabTrial::new(0.0, lengths.sampling_rate(), n)?;
    for (name, f) in &forces {
        results.add_channel(&format!("{name}_tendon_force"), "N", f.to_vec())?;
    }
    results.add_channel("ankle_moment", "N·m", moment.clone())?;
    let table = Table::from_trial(&results);
    std::fs::create_dir_all("figures")?;
    io::write_sto("figures/lab_trial.sto", "lab_trial_forces", &table)?;
    io::write_csv("figures/lab_trial.csv", &table)?;
    let time = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        v.iter().enumerate().map(|(i, x)| (i as f64 * dt, x * scale)).collect()
    };
    let path = Path::new("figures/lab_trial.svg");
    plot::panels(
        path,
        "OpenSim model + MuscleAnalysis + C3D EMG (SYNTHETIC) through the crate's units",
        3,
        &[
            Panel::new(
                "A: excitation (EMG envelope / peak)",
                "time (s)",
                "excitation (0–1)",
                vec![
                    Line::new("mg", time(&mg_u, 1.0), RED),
                    Line::new("lg", time(&lg_u, 1.0), BLUE),
                    Line::new("sol", time(&sol_u, 1.0), GREEN),
                ],
            ),
            Panel::new(
                "B: tendon force",
                "time (s)",
                "tendon force (N)",
                vec![
                    Line::new("mg (De Groote)", time(&mg.tendon_force, 1.0), RED),
                    Line::new("lg (Millard)", time(&lg.tendon_force, 1.0), BLUE),
                    Line::new("sol (Thelen)", time(&sol.tendon_force, 1.0), GREEN),
                ],
            ),
            Panel::new(
                "C: ankle moment, Σ F r",
                "time (s)",
                "ankle moment (N m)",
                vec![Line::new("mg + lg + sol", time(&moment, 1.0), BLACK)],
            ),
        ],
    )?;
    println!("  wrote figures/lab_trial.sto, figures/lab_trial.csv, {}", path.display());
    Ok(())
}
