//! Quickstart: drive the thesis's one- and two-element medial gastrocnemius
//! models through one crank cycle and score each against a reference force.
//!
//! Run with `cargo run --release --example quickstart`.
//!
//! **All inputs here are synthetic** (the thesis's measured data are not
//! public). The muscle is MG of Table 3-1, subject 1 (F_max = 1179 N); its
//! normalising fascicle length (55 mm) is an assumed, typical value. The
//! "reference" force stands in for the ultrasound-based in vivo estimate: it is
//! produced by a deliberately different muscle (Gaussian force-length curve,
//! other force-velocity constants, a 15 ms electromechanical delay), so neither
//! model matches it exactly.

use musculotendon::prelude::*;
use musculotendon::validation::Comparison;
use std::f64::consts::PI;

fn main() -> musculotendon::Result<()> {
    // One crank cycle at 80 r.p.m. (0.75 s), 360 samples: one per degree of crank angle.
    let n = 360;
    let cadence_rpm = 80.0;
    let period = 60.0 / cadence_rpm;
    let dt = period / n as f64;
    let angle = |i: usize| 2.0 * PI * i as f64 / n as f64; // crank angle, 0 at top dead centre

    // Fascicle length and pennation: MG shortens through the downstroke.
    let l0 = 0.055;
    let fascicle_length: Vec<f64> = (0..n).map(|i| l0 * (1.0 + 0.10 * (angle(i) - 0.6).cos())).collect();
    let pennation: Vec<f64> = (0..n).map(|i| 0.38 - 0.05 * (angle(i) - 0.6).cos()).collect();

    // Excitations: a burst centred at 120° of crank angle; the fast share peaks later.
    let burst = |i: usize, centre_deg: f64, width: f64| {
        let d = angle(i) - centre_deg.to_radians();
        (0.5 * (1.0 + d.cos())).powf(width)
    };
    let e_total: Vec<f64> = (0..n).map(|i| 0.02 + 0.55 * burst(i, 120.0, 4.0)).collect();
    let e_slow: Vec<f64> = (0..n).map(|i| 0.02 + 0.35 * burst(i, 110.0, 4.0)).collect();
    let e_fast: Vec<f64> = (0..n).map(|i| 0.01 + 0.25 * burst(i, 135.0, 6.0)).collect();

    // Eq. 3-10 with the Table 3-3 constants, at the cycle's periodic steady state.
    let a_total = periodic_activation(&ZajacActivation::total(), &e_total, dt, 1e-12, 200)?;
    let a_slow = periodic_activation(&ZajacActivation::slow(), &e_slow, dt, 1e-12, 200)?;
    let a_fast = periodic_activation(&ZajacActivation::fast(), &e_fast, dt, 1e-12, 200)?;
    // Section 3.2.4: scale slow + fast to the total activation of a reference
    // (maximum-effort) trial; this synthetic cycle plays that role here.
    let k = summed_activation_scale(&a_slow, &a_fast, &a_total)?;
    let a_slow: Vec<f64> = a_slow.iter().map(|a| k * a).collect();
    let a_fast: Vec<f64> = a_fast.iter().map(|a| k * a).collect();

    let params = MuscleParameters::from_fascicle_slack_length(1179.0, l0)?;
    let one = OneElementMuscle::thesis(params);
    let two = TwoElementMuscle::thesis(params);

    let f_one = one.force_series(&OneElementTrial {
        fascicle_length: &fascicle_length,
        pennation: &pennation,
        activation: &a_total,
        sample_interval: dt,
        boundary: Boundary::Periodic,
    })?;
    let f_two = two.force_series(&TwoElementTrial {
        fascicle_length: &fascicle_length,
        pennation: &pennation,
        slow_activation: &a_slow,
        fast_activation: &a_fast,
        sample_interval: dt,
        boundary: Boundary::Periodic,
    })?;

    // The synthetic reference: a different muscle, driven 15 ms late.
    let delay = (0.015 / dt).round() as usize;
    let delayed: Vec<f64> = (0..n).map(|i| a_total[(i + n - delay) % n]).collect();
    let truth = OneElementMuscle::new(
        params,
        GaussianForceLength::new(0.35)?,
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(9.0, 0.30)?,
    );
    let reference = truth.force_series(&OneElementTrial {
        fascicle_length: &fascicle_length,
        pennation: &pennation,
        activation: &delayed,
        sample_interval: dt,
        boundary: Boundary::Periodic,
    })?;

    println!("musculotendon quickstart: MG, Table 3-1 subject 1 (F_max = 1179 N), l0 = 55 mm (assumed)");
    println!(
        "SYNTHETIC one-cycle input at {cadence_rpm} r.p.m., {n} samples; reference = a different synthetic muscle"
    );
    println!("slow + fast activation scale factor (3.2.4): {k:.3}");
    println!();
    println!("{:>10} {:>10} {:>10} {:>12}", "crank (°)", "one (N)", "two (N)", "reference (N)");
    for i in (0..n).step_by(30) {
        println!("{:>10} {:>10.1} {:>10.1} {:>12.1}", i, f_one[i], f_two[i], reference[i]);
    }
    println!();
    let f_max = params.max_isometric_force();
    for (name, force) in [("one-element", &f_one), ("two-element", &f_two)] {
        let c = Comparison::new(force, &reference, f_max)?;
        println!(
            "{name}: r² = {:.3}, RMSE = {:.1} N ({:.2} % F_max), peak difference = {:+.2} % F_max",
            c.r_squared,
            c.rmse,
            100.0 * c.normalized_rmse,
            100.0 * c.normalized_peak_difference
        );
    }
    Ok(())
}
