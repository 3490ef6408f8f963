//! In vivo Achilles tendon force, the thesis's chapter 2 method end to end, on a
//! **synthetic** cycling lab (`musculotendon::synthetic::achilles_trial`): 3D marker
//! and ultrasound data → AT length → slack length at 310° → AT force with and without
//! the EMG scale factor c_e and with subject vs group stiffness → AT moments compared
//! with a synthetic inverse-dynamics moment, printed as the Figure 2-13 table with
//! Fisher's exact tests (the same computation `thesis_figures`, `cargo run -p thesis-figures`, draws as Figure 2-13).
//!
//! Run with `cargo run --release --example achilles_force`.
//!
//! Ground truth (known, synthetic): the ten subjects of Table 2-1 (slack length,
//! isometric stiffness, F_max); a true AT force that starts at 315° and peaks at
//! 100° of the crank cycle (25 % of F_max at 14 N m, 42 % at 44 N m); a soleus
//! less excited than the gastrocnemii at the low load; the net ankle moment
//! from inverse dynamics = AT moment / 0.91; MTJ digitising noise of ±0.15 mm.

#[path = "figures/mod.rs"]
mod figures;

use musculotendon::achilles::{emg_scale_factor, trial_excitation};
use musculotendon::synthetic::{ACHILLES_CYCLES, AchillesLoad, achilles_pcsa_fractions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fractions = achilles_pcsa_fractions()?;
    println!(
        "SYNTHETIC cycling lab, 80 r.p.m., {ACHILLES_CYCLES} cycles at 14 and 44 N m; subjects of Table 2-1 (see doc comment)"
    );
    println!(
        "PCSA fractions MG/LG/SOL: {:.3} / {:.3} / {:.3}",
        fractions.medial_gastrocnemius, fractions.lateral_gastrocnemius, fractions.soleus
    );
    for load in [AchillesLoad::low(), AchillesLoad::high()] {
        let i = load.intensity;
        let e = musculotendon::achilles::TricepsSurae {
            medial_gastrocnemius: trial_excitation(&[i.medial_gastrocnemius])?,
            lateral_gastrocnemius: trial_excitation(&[i.lateral_gastrocnemius])?,
            soleus: trial_excitation(&[i.soleus])?,
        };
        println!("c_e at {} N m: {:.3}", load.crank_torque, emg_scale_factor(&e, &fractions)?);
    }
    println!();
    // Figure 2-13's computation, which also writes the figure (in a folder of its own:
    // `thesis_figures` writes its own Figure 2-13 to figures/).
    let options =
        figures::Options { out_dir: std::path::PathBuf::from("figures/achilles_force"), quick: false };
    std::fs::create_dir_all(&options.out_dir)?;
    let report = figures::chapter1_2::fig_2_13(&options)?;
    for line in &report.lines {
        println!("{line}");
    }
    println!("wrote {}", report.file.display());
    Ok(())
}
