//! How much does the choice of curves change the predicted force? The thesis's
//! one-element MG model (Otten force-length, quadratic passive curve, Hill
//! force-velocity with v0 = 7.5 l₀/s) against the same model built from
//! OpenSim's De Groote et al. (2016) curves and from MuJoCo's curves, on one
//! synthetic crank cycle.
//!
//! Run with `cargo run --release --example curve_comparison`.
//!
//! **The cycle is synthetic** (`musculotendon::synthetic`, subject 1 of Table
//! 3-1, 80 r.p.m. at 14 N m, no noise): the thesis's measured data are not
//! public. The inputs are identical for every model (fascicle length, pennation,
//! total activation) and only the curves differ. Each library's curves are run
//! twice: with its own default maximum shortening velocity (De Groote 10 l₀/s,
//! MuJoCo 1.5 L0/s) and with the thesis's v0 = 7.5 l₀/s, so the rows with
//! "v_max = 7.5" isolate the shapes of the curves.

use musculotendon::force_length::{ForceLength, OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::{ForceVelocity, HillForceVelocity};
use musculotendon::mujoco::{MujocoForceLength, MujocoForceVelocity, MujocoPassiveForceLength};
use musculotendon::muscle::{OneElementMuscle, OneElementTrial};
use musculotendon::opensim::{DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength};
use musculotendon::series::Boundary;
use musculotendon::synthetic::{LabSettings, Muscle, generate};
use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1};
use musculotendon::validation::Comparison;

fn main() -> musculotendon::Result<()> {
    let subject = &TABLE_3_1[0];
    let condition = &CHAPTER_3_CONDITIONS[1];
    let trial = generate(subject, Muscle::MedialGastrocnemius, condition, &LabSettings::default())?;
    let params = trial.parameters;
    let f_max = params.max_isometric_force();
    let inputs = OneElementTrial {
        fascicle_length: &trial.fascicle_length,
        pennation: &trial.pennation,
        activation: &trial.activation.total,
        sample_interval: trial.sample_interval,
        boundary: Boundary::Periodic,
    };
    let predict = |fl: &dyn ForceLength<f64>, fp: &dyn ForceLength<f64>, fv: &dyn ForceVelocity<f64>| {
        OneElementMuscle::new(params, fl, fp, fv).force_series(&inputs)
    };

    let thesis = predict(
        &OttenForceLength::thesis(),
        &QuadraticPassiveForceLength::thesis(),
        &HillForceVelocity::one_element(),
    )?;
    let de_groote_fl = DeGrooteActiveForceLength::default();
    let de_groote_fp = DeGrootePassiveForceLength::default();
    let mujoco_fl = MujocoForceLength::default();
    let mujoco_fp = MujocoPassiveForceLength::default();
    let rows: Vec<(&str, Vec<f64>)> = vec![
        (
            "De Groote (OpenSim defaults, v_max = 10)",
            predict(&de_groote_fl, &de_groote_fp, &DeGrooteForceVelocity::default())?,
        ),
        ("De Groote, v_max = 7.5", predict(&de_groote_fl, &de_groote_fp, &DeGrooteForceVelocity::new(7.5)?)?),
        ("MuJoCo (defaults, v_max = 1.5)", predict(&mujoco_fl, &mujoco_fp, &MujocoForceVelocity::default())?),
        ("MuJoCo, v_max = 7.5", predict(&mujoco_fl, &mujoco_fp, &MujocoForceVelocity::new(7.5, 1.2)?)?),
    ];

    let peak = |f: &[f64]| {
        let (i, v) = f.iter().enumerate().fold((0, f64::MIN), |m, (i, &v)| if v > m.1 { (i, v) } else { m });
        (v, trial.crank_angle[i].to_degrees())
    };
    let speeds = trial.fascicle_length.iter().zip(&trial.fascicle_length[1..]).map(|(a, b)| (b - a).abs());
    let fastest = speeds.fold(0.0, f64::max) / trial.sample_interval / params.normalizing_length();
    println!(
        "Synthetic MG cycle: subject 1 (F_max = {f_max:.0} N), {} r.p.m. at {} N m, {} samples; \
         fastest fascicle speed {fastest:.2} l₀/s.",
        condition.cadence_rpm,
        condition.crank_torque,
        trial.fascicle_length.len()
    );
    let (p, at) = peak(&thesis);
    println!("Thesis curves: peak {p:.1} N at {at:.0}° of the crank cycle.\n");
    println!(
        "{:<42} {:>9} {:>6} {:>8} {:>9} {:>9} {:>7}",
        "curves (vs the thesis's)", "peak (N)", "at (°)", "r²", "RMSE (N)", "RMSE/F_max", "Δpeak"
    );
    for (name, force) in &rows {
        let c = Comparison::new(force, &thesis, f_max)?;
        let (p, at) = peak(force);
        println!(
            "{name:<42} {p:>9.1} {at:>6.0} {:>8.4} {:>9.1} {:>9.1}% {:>6.1}%",
            c.r_squared,
            c.rmse,
            100.0 * c.normalized_rmse,
            100.0 * c.normalized_peak_difference
        );
    }
    println!(
        "\nr² and RMSE compare each model's force with the thesis model's on the same inputs; \
         Δpeak is the difference of the peaks over F_max."
    );
    Ok(())
}
