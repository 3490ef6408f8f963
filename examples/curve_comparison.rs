//! How much does the choice of curves change the predicted force? The thesis's
//! one-element MG model (Otten force-length, quadratic passive curve, Hill
//! force-velocity with v0 = 7.5 l₀/s) against the same model built from
//! OpenSim's De Groote et al. (2016), Millard (2012) and Thelen (2003) fibres
//! and from MuJoCo's curves, on one synthetic crank cycle.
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
use musculotendon::muscle::{OneElementMuscle, OneElementTrial, force_series};
use musculotendon::opensim::{
    DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength, MillardFiber, ThelenFiber,
};
use musculotendon::series::Boundary;
use musculotendon::synthetic::{LabSettings, Muscle, generate};
use musculotendon::thesis::{CHAPTER_3_CONDITIONS, TABLE_3_1};
use musculotendon::validation::Comparison;

/// One model's force over the cycle and how it compares with the thesis curves' force.
pub struct Row {
    /// Which curves.
    pub name: &'static str,
    /// Peak force, N, and the crank angle of the peak, degrees.
    pub peak: (f64, f64),
    /// r², RMSE and peak difference against the thesis curves' force.
    pub comparison: Comparison<f64>,
}

/// The comparison the example prints: the thesis curves' peak (N, degrees), the
/// fastest fascicle speed (l₀/s), and one row per alternative set of curves.
pub fn compare() -> musculotendon::Result<((f64, f64), f64, Vec<Row>)> {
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
    let peak = |f: &[f64]| {
        let (i, v) = f.iter().enumerate().fold((0, f64::MIN), |m, (i, &v)| if v > m.1 { (i, v) } else { m });
        (v, trial.crank_angle[i].to_degrees())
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
    let forces: Vec<(&'static str, Vec<f64>)> = vec![
        (
            "De Groote (OpenSim defaults, v_max = 10)",
            predict(&de_groote_fl, &de_groote_fp, &DeGrooteForceVelocity::default())?,
        ),
        ("De Groote, v_max = 7.5", predict(&de_groote_fl, &de_groote_fp, &DeGrooteForceVelocity::new(7.5)?)?),
        // OpenSim's Millard2012 fibre (damped, its default) and Thelen2003 fibre.
        (
            "Millard (OpenSim defaults, v_max = 10)",
            force_series(&MillardFiber::opensim(params, 0.1)?, &inputs)?,
        ),
        ("Thelen (OpenSim defaults, v_max = 10)", force_series(&ThelenFiber::opensim(params), &inputs)?),
        ("MuJoCo (defaults, v_max = 1.5)", predict(&mujoco_fl, &mujoco_fp, &MujocoForceVelocity::default())?),
        ("MuJoCo, v_max = 7.5", predict(&mujoco_fl, &mujoco_fp, &MujocoForceVelocity::new(7.5, 1.2)?)?),
    ];
    let mut rows = Vec::new();
    for (name, force) in &forces {
        rows.push(Row { name, peak: peak(force), comparison: Comparison::new(force, &thesis, f_max)? });
    }
    let speeds = trial.fascicle_length.iter().zip(&trial.fascicle_length[1..]).map(|(a, b)| (b - a).abs());
    let fastest = speeds.fold(0.0, f64::max) / trial.sample_interval / params.normalizing_length();
    Ok((peak(&thesis), fastest, rows))
}

#[allow(dead_code)] // a module of tests/cross_validation.rs too, which calls `compare` only
fn main() -> musculotendon::Result<()> {
    let ((p, at), fastest, rows) = compare()?;
    let condition = &CHAPTER_3_CONDITIONS[1];
    println!(
        "Synthetic MG cycle: subject 1 (F_max = {:.0} N), {} r.p.m. at {} N m, 360 samples; \
         fastest fascicle speed {fastest:.2} l₀/s.",
        TABLE_3_1[0].mg_max_isometric_force, condition.cadence_rpm, condition.crank_torque
    );
    println!("Thesis curves: peak {p:.1} N at {at:.0}° of the crank cycle.\n");
    println!(
        "{:<42} {:>9} {:>6} {:>8} {:>9} {:>9} {:>7}",
        "curves (vs the thesis's)", "peak (N)", "at (°)", "r²", "RMSE (N)", "RMSE/F_max", "Δpeak"
    );
    for row in &rows {
        let c = &row.comparison;
        println!(
            "{:<42} {:>9.1} {:>6.0} {:>8.4} {:>9.1} {:>9.1}% {:>6.1}%",
            row.name,
            row.peak.0,
            row.peak.1,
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
