//! The OpenSim and MuJoCo components against values computed by OpenSim 4.6 and
//! MuJoCo 4.0.1 themselves (`tests/data/*.csv`, written by
//! `tests/data/generate_references.py`; see `docs/validation.md`).
//!
//! Every formula compared here is closed-form, so the tolerance is 10⁻¹²
//! relative, with an absolute floor of 10⁻¹² times the curve's scale for values
//! that cross zero (a relative error is undefined there). The largest
//! differences seen are printed with `cargo test -- --nocapture`. The
//! musculotendon unit is compared with OpenSim's forward simulations
//! (`degroote_forward_*.csv`) at the fixed-step integrator's stated order.

#[path = "../examples/curve_comparison.rs"]
mod curve_comparison;

use approx::relative_eq;
use musculotendon::geometry::{
    ConstantThickness, Geometry, InitialState, SolverSettings, StepProblem, constant_thickness_pennation,
};
use musculotendon::mujoco::{
    MujocoActivation, MujocoForceLength, MujocoForceVelocity, MujocoMuscle, MujocoPassiveForceLength,
};
use musculotendon::opensim::{
    DeGrooteActivation, DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength,
    DeGrooteTendon, DeGrooteTendonCurve, FirstOrderActivation, MillardActiveForceLength,
    MillardActiveForceLengthParameters, MillardFiberForceLength, MillardFiberForceLengthParameters,
    MillardForceVelocity, MillardForceVelocityParameters, MillardPassiveShape, MillardTendonCurve,
    MillardTendonParameters, MillardTendonShape,
};
use musculotendon::{Activation, Excitation};
use musculotendon::{ActivationDynamics, ForceLength, ForceVelocity, Tendon, TendonCurve};

const RELATIVE: f64 = 1e-12;

/// The numeric rows of `tests/data/<name>`, with its column names.
fn table(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<String> = lines.next().expect("header").split(',').map(str::to_owned).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',').map(|x| x.parse::<f64>().unwrap_or_else(|e| panic!("{name}: {x}: {e}"))).collect()
        })
        .collect();
    // (The per-muscle tables hold one row per muscle.)
    let small =
        name.contains("pennation") || name.starts_with("rajagopal_ankle_m") || name.contains("polynomials");
    assert!(rows.len() > 100 || small, "{name}: only {} rows", rows.len());
    assert!(rows.iter().all(|r| r.len() == header.len()), "{name}: ragged rows");
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))
}

/// The indices of several columns, in the order named.
fn columns<const N: usize>(header: &[String], names: [&str; N]) -> [usize; N] {
    names.map(|name| column(header, name))
}

/// Tracks the largest relative difference of one comparison and fails on the first beyond tolerance.
struct Agreement {
    what: &'static str,
    scale: f64,
    worst: f64,
    count: usize,
}

impl Agreement {
    fn new(what: &'static str, scale: f64) -> Self {
        Self { what, scale, worst: 0.0, count: 0 }
    }

    fn check(&mut self, ours: f64, reference: f64, at: &str) {
        assert!(
            relative_eq!(ours, reference, epsilon = RELATIVE * self.scale, max_relative = RELATIVE),
            "{}: {ours} vs reference {reference} at {at}",
            self.what
        );
        let diff = (ours - reference).abs() / reference.abs().max(self.scale);
        self.worst = self.worst.max(diff);
        self.count += 1;
    }
}

impl Agreement {
    /// As [`check`](Self::check), with `extra` added to the allowed absolute
    /// difference (a bound that comes from how the reference was computed).
    fn check_within(&mut self, ours: f64, reference: f64, extra: f64, at: &str) {
        let allowed = RELATIVE * reference.abs().max(self.scale) + extra;
        let diff = (ours - reference).abs();
        assert!(
            diff <= allowed,
            "{}: {ours} vs reference {reference} at {at} (allowed {allowed:.1e})",
            self.what
        );
        self.worst = self.worst.max(diff / reference.abs().max(self.scale));
        self.count += 1;
    }
}

impl Drop for Agreement {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            assert!(self.count > 0, "{}: nothing compared", self.what);
            println!("{:<48} {:5} values, largest difference {:.1e}", self.what, self.count, self.worst);
        }
    }
}

#[test]
fn de_groote_force_length_curves_match_opensim() {
    let (h, rows) = table("degroote_force_length.csv");
    let [x, a, p, aw, pw] =
        columns(&h, ["normalized_length", "active", "passive", "active_width_1_5", "passive_strain_0_4"]);
    let active = DeGrooteActiveForceLength::<f64>::default();
    let passive = DeGrootePassiveForceLength::<f64>::default();
    let active_wide = DeGrooteActiveForceLength::new(1.5).unwrap();
    let passive_stiff = DeGrootePassiveForceLength::new(0.4).unwrap();
    let mut checks = [
        Agreement::new("De Groote active force-length", 1.0),
        Agreement::new("De Groote passive force-length", 1.0),
        Agreement::new("De Groote active force-length, width 1.5", 1.0),
        Agreement::new("De Groote passive force-length, e0 = 0.4", 1.0),
    ];
    for r in &rows {
        let at = format!("l̂ = {}", r[x]);
        checks[0].check(active.force(r[x]), r[a], &at);
        checks[1].check(passive.force(r[x]), r[p], &at);
        checks[2].check(active_wide.force(r[x]), r[aw], &at);
        checks[3].check(passive_stiff.force(r[x]), r[pw], &at);
    }
}

/// Millard's force-velocity parameters from OpenSim's constructor order
/// (concentric slope at and near v_max, isometric slope, eccentric slope at and
/// near v_max, eccentric force, concentric and eccentric curviness).
fn millard_force_velocity(p: [f64; 8]) -> MillardForceVelocity<f64> {
    MillardForceVelocity::new(&MillardForceVelocityParameters {
        concentric_slope_at_vmax: p[0],
        concentric_slope_near_vmax: p[1],
        isometric_slope: p[2],
        eccentric_slope_at_vmax: p[3],
        eccentric_slope_near_vmax: p[4],
        max_eccentric_velocity_force_multiplier: p[5],
        concentric_curviness: p[6],
        eccentric_curviness: p[7],
        ..MillardForceVelocityParameters::default()
    })
    .unwrap()
}

/// Millard2012's curves against OpenSim's (`millard_curves.csv`; the parameter
/// sets are `MILLARD_SETS` in the generator). OpenSim solves the Bézier
/// parameter to |x(u) − x| ≤ 100 ε, the crate to the last bit: the values may
/// differ by 100 ε |dy/dx| beyond the 10⁻¹² relative, the derivatives by
/// that step in x times the curvature |d²y/dx²| (estimated nearby).
#[test]
fn millard_curves_match_opensim() {
    let (h, rows) = table("millard_curves.csv");
    let [curve, set, x, value, derivative] =
        columns(&h, ["curve", "parameter_set", "x", "value", "derivative"]);
    let active = [
        MillardActiveForceLength::default(),
        MillardActiveForceLength::new(&MillardActiveForceLengthParameters {
            min_norm_active_fiber_length: 0.5,
            transition_norm_fiber_length: 0.8,
            max_norm_active_fiber_length: 1.6,
            shallow_ascending_slope: 0.5,
            minimum_value: 0.0,
        })
        .unwrap(),
    ];
    let passive = [
        MillardFiberForceLength::default(),
        MillardFiberForceLength::new(&MillardFiberForceLengthParameters {
            strain_at_zero_force: 0.1,
            strain_at_one_norm_force: 0.5,
            shape: Some(MillardPassiveShape {
                stiffness_at_low_force: 0.3,
                stiffness_at_one_norm_force: 5.0,
                curviness: 0.4,
            }),
        })
        .unwrap(),
    ];
    let velocity =
        [MillardForceVelocity::default(), millard_force_velocity([0.05, 0.3, 4.0, 0.05, 0.2, 1.6, 0.3, 0.7])];
    let inverse = [
        millard_force_velocity([0.1, 0.25, 5.0, 0.1, 0.15, 1.4, 0.6, 0.9]),
        millard_force_velocity([0.05, 0.3, 4.0, 0.05, 0.2, 1.6, 0.3, 0.7]),
    ];
    let tendon = [
        MillardTendonCurve::default(),
        MillardTendonCurve::new(&MillardTendonParameters {
            strain_at_one_norm_force: 0.1,
            shape: Some(MillardTendonShape {
                stiffness_at_one_norm_force: 20.0,
                norm_force_at_toe_end: 0.5,
                curviness: 0.7,
            }),
        })
        .unwrap(),
    ];
    let names = [
        "active force-length",
        "fibre force-length",
        "force-velocity",
        "force-velocity inverse",
        "tendon force-length",
    ];
    let slope_names = [
        "active force-length, derivative",
        "fibre force-length, derivative",
        "force-velocity, derivative",
        "force-velocity inverse, derivative",
        "tendon force-length, derivative",
    ];
    let mut values: Vec<Agreement> = names.iter().map(|n| Agreement::new(n, 1.0)).collect();
    let mut slopes: Vec<Agreement> = slope_names.iter().map(|n| Agreement::new(n, 1.0)).collect();
    let u_tolerance = 100.0 * f64::EPSILON;
    for r in &rows {
        let (c, s, x) = (r[curve] as usize, r[set] as usize, r[x]);
        let ours = |x: f64| match c {
            0 => active[s].value_and_derivative(x),
            1 => passive[s].value_and_derivative(x),
            2 => velocity[s].multiplier_and_derivative(x),
            3 => {
                let v = inverse[s].inverse_multiplier(x);
                (v, 1.0 / inverse[s].multiplier_and_derivative(v).1)
            }
            _ => tendon[s].normalized_force_and_stiffness(x),
        };
        let (y, dy) = ours(x);
        // The curvature nearby, by a difference of the derivative.
        let h = 1e-6;
        let curvature = (ours(x + h).1 - ours(x - h).1).abs() / (2.0 * h);
        let at = format!("set {s}, x = {x}");
        let slope = r[derivative].abs();
        values[c].check_within(y, r[value], u_tolerance * slope, &at);
        slopes[c].check_within(dy, r[derivative], u_tolerance * curvature, &at);
    }
}

#[test]
fn de_groote_force_velocity_matches_opensim() {
    let (h, rows) = table("degroote_force_velocity.csv");
    let [v, f] = columns(&h, ["velocity_over_vmax", "multiplier"]);
    let curve = DeGrooteForceVelocity::<f64>::default(); // v_max = 10 l₀/s
    let mut raw = Agreement::new("De Groote force-velocity multiplier", 1.0);
    let mut component = Agreement::new("De Groote force-velocity (v̂ in l₀/s)", 1.0);
    for r in &rows {
        let at = format!("v/v_max = {}", r[v]);
        raw.check(DeGrooteForceVelocity::default().multiplier(r[v]), r[f], &at);
        // Through the trait, v̂ = 10 (v/v_max): one extra rounding in the scaling.
        component.check(curve.force(10.0 * r[v]), r[f], &at);
    }
    let (h, rows) = table("degroote_force_velocity_inverse.csv");
    let [f, v] = columns(&h, ["multiplier", "velocity_over_vmax"]);
    let mut inverse = Agreement::new("De Groote force-velocity inverse", 1.0);
    for r in &rows {
        inverse.check(
            DeGrooteForceVelocity::default().inverse_multiplier(r[f]),
            r[v],
            &format!("f = {}", r[f]),
        );
    }
}

#[test]
fn de_groote_tendon_matches_opensim() {
    let (h, rows) = table("degroote_tendon.csv");
    let x = column(&h, "normalized_length");
    let slack = 0.25;
    let f_max = 5000.0;
    for (strain, force, derivative, what_f, what_k) in [
        (
            0.049,
            "force",
            "derivative",
            "De Groote tendon, e_T = 0.049",
            "De Groote tendon stiffness, e_T = 0.049",
        ),
        (
            0.1,
            "force_strain_0_1",
            "derivative_strain_0_1",
            "De Groote tendon, e_T = 0.1",
            "De Groote tendon stiffness, e_T = 0.1",
        ),
    ] {
        let tendon = DeGrooteTendon::new(DeGrooteTendonCurve::new(strain).unwrap(), slack, f_max).unwrap();
        let (f, k) = (column(&h, force), column(&h, derivative));
        let mut normalized = Agreement::new(what_f, 1.0);
        let mut stiffness = Agreement::new(what_k, 1.0);
        for r in &rows {
            let at = format!("l̃ = {}", r[x]);
            normalized.check(tendon.curve().normalized_force(r[x]), r[f], &at);
            stiffness.check(tendon.curve().normalized_stiffness(r[x]), r[k], &at);
            // In SI through the Tendon trait: F_max times the multiplier, to rounding.
            let si = tendon.force(slack * r[x]) / f_max;
            assert!((si - r[f]).abs() <= 1e-12 * r[f].abs().max(1.0), "SI force at {at}");
            let si_k = tendon.stiffness(slack * r[x]) * slack / f_max;
            assert!((si_k - r[k]).abs() <= 1e-12 * r[k].abs().max(1.0), "SI stiffness at {at}");
        }
    }
}

#[test]
fn first_order_activation_matches_opensim() {
    let (h, rows) = table("opensim_first_order_activation.csv");
    let [ta, td, amin, a, u, d] = columns(
        &h,
        [
            "activation_time_constant",
            "deactivation_time_constant",
            "minimum_activation",
            "activation",
            "excitation",
            "derivative",
        ],
    );
    // Rates reach ~300 /s: the absolute floor scales with that.
    let mut check = Agreement::new("OpenSim first-order activation derivative", 100.0);
    for r in &rows {
        let dynamics = FirstOrderActivation::new(r[ta], r[td], r[amin]).unwrap();
        check.check(
            dynamics.derivative(Activation(r[a]), Excitation(r[u])),
            r[d],
            &format!("a = {}, u = {}", r[a], r[u]),
        );
    }
}

#[test]
fn de_groote_activation_matches_opensim() {
    let (h, rows) = table("degroote_activation.csv");
    let [ta, td, b, a, u, d] = columns(
        &h,
        [
            "activation_time_constant",
            "deactivation_time_constant",
            "smoothing",
            "activation",
            "excitation",
            "derivative",
        ],
    );
    let mut check = Agreement::new("De Groote activation derivative", 100.0);
    for r in &rows {
        let dynamics = DeGrooteActivation::new(r[ta], r[td], r[b]).unwrap();
        check.check(
            dynamics.derivative(Activation(r[a]), Excitation(r[u])),
            r[d],
            &format!("b = {}, a = {}, u = {}", r[b], r[a], r[u]),
        );
    }
}

#[test]
fn constant_thickness_is_opensims_fixed_width_pennation() {
    let (h, rows) = table("opensim_fixed_width_pennation.csv");
    let [lopt, alpha, lf, beta, lmin, along, lf_along] = columns(
        &h,
        [
            "optimal_fiber_length",
            "pennation_at_optimal",
            "fiber_length",
            "pennation",
            "minimum_fiber_length",
            "fiber_length_along_tendon",
            "fiber_length_from_along",
        ],
    );
    let mut angle = Agreement::new("constant thickness vs fixed-width pennation", 1.0);
    let mut length = Agreement::new("constant thickness vs fixed-width fibre length", 0.01);
    let mut angle_2 = Agreement::new("ConstantThickness solve vs fixed-width pennation", 1.0);
    let settings = SolverSettings::default();
    let no_force = |_: f64| 0.0;
    let mut clamped = 0;
    for r in &rows {
        let thickness = r[lopt] * r[alpha].sin(); // OpenSim's parallelogram height
        let at = format!("l_opt = {}, α = {}, l_f = {}", r[lopt], r[alpha], r[lf]);
        if r[lf] > r[lmin] {
            angle.check(constant_thickness_pennation(thickness, r[lf]).unwrap(), r[beta], &at);
        } else {
            // OpenSim clamps to its maximum pennation; this crate reports the angle
            // (or an error for a fibre no longer than the thickness).
            clamped += 1;
            match constant_thickness_pennation(thickness, r[lf]) {
                Ok(b) => assert!(b >= r[beta] - 1e-12, "{at}: {b} below OpenSim's clamp {}", r[beta]),
                Err(_) => assert!(r[lf] <= thickness),
            }
        }
        // Fibre length from its projection along the tendon, through the Geometry trait:
        // a muscle starting at (l_opt, α) with aponeurosis l_apo; belly = l_apo + projection.
        // OpenSim returns its minimum fibre length for projections below its minimum; compare above.
        if r[lf_along] <= r[lmin] || r[along] <= 0.0 {
            continue;
        }
        let l_apo = 0.1;
        let initial = InitialState::new(r[lopt], r[alpha], l_apo + r[lopt] * r[alpha].cos()).unwrap();
        let belly = initial.aponeurosis_length() + r[along];
        let solution = ConstantThickness
            .solve(&StepProblem {
                sample: 0,
                initial: &initial,
                belly_length: belly,
                fascicle_force: &no_force,
                warm_start: r[lopt],
                search_step: 0.0,
                settings: &settings,
            })
            .unwrap();
        // The belly is built by one addition, so the projection carries ~1e-17 m of rounding.
        length.check(solution.fascicle_length, r[lf_along], &at);
        let from_projection = (thickness / r[lf_along]).asin();
        angle_2.check(solution.pennation, from_projection, &at);
    }
    assert!(clamped > 0, "the grid should reach OpenSim's clamp");
}

/// The parameter sets of `mujoco_gain_bias.csv`, in its order (see the script).
fn mujoco_sets() -> [MujocoMuscle<f64>; 2] {
    [
        MujocoMuscle::new(MujocoMuscle::<f64>::DEFAULT_PRM, [0.20, 0.26], 25.0).unwrap(),
        MujocoMuscle::new([0.6, 1.2, 1179.0, 200.0, 0.4, 1.8, 7.5, 1.0, 1.5], [0.04, 0.08], 10.0).unwrap(),
    ]
}

#[test]
fn mujoco_gain_and_bias_match_mujoco() {
    let (h, rows) = table("mujoco_gain_bias.csv");
    let [set, len, vel, gain, bias] = columns(&h, ["parameter_set", "length", "velocity", "gain", "bias"]);
    let sets = mujoco_sets();
    let mut g = Agreement::new("MuJoCo mju_muscleGain", 1000.0);
    let mut b = Agreement::new("MuJoCo mju_muscleBias", 1000.0);
    for r in &rows {
        let m = &sets[r[set] as usize];
        let at = format!("set {}, len = {}, vel = {}", r[set], r[len], r[vel]);
        g.check(m.gain(r[len], r[vel]), r[gain], &at);
        b.check(m.bias(r[len]), r[bias], &at);
    }
}

#[test]
fn mujoco_components_match_mujoco_in_normalised_units() {
    // The ForceLength/ForceVelocity components reproduce gain = −F·FL·FV and
    // bias = −F·FP from the reference values, with v̂ in L0/s.
    let (h, rows) = table("mujoco_gain_bias.csv");
    let [set, len, vel, gain, bias] = columns(&h, ["parameter_set", "length", "velocity", "gain", "bias"]);
    let sets = mujoco_sets();
    let mut g = Agreement::new("MuJoCo curves as components (gain)", 1000.0);
    let mut b = Agreement::new("MuJoCo curves as components (bias)", 1000.0);
    for r in &rows {
        let m = &sets[r[set] as usize];
        let (fl, fv, fp) = (m.active_force_length(), m.force_velocity(), m.passive_force_length());
        let l_hat = m.normalized_length(r[len]);
        let v_hat = r[vel] / m.optimal_length();
        let at = format!("set {}, len = {}, vel = {}", r[set], r[len], r[vel]);
        g.check(-m.peak_force() * fl.force(l_hat) * fv.force(v_hat), r[gain], &at);
        b.check(-m.peak_force() * fp.force(l_hat), r[bias], &at);
    }
}

#[test]
fn mujoco_activation_dynamics_match_mujoco() {
    let (h, rows) = table("mujoco_dynamics.csv");
    let [ta, td, w, act, ctrl, d] =
        columns(&h, ["tau_act", "tau_deact", "smoothing_width", "activation", "control", "derivative"]);
    let mut hard = Agreement::new("MuJoCo mju_muscleDynamics, hard switch", 100.0);
    let mut smooth = Agreement::new("MuJoCo mju_muscleDynamics, smoothed", 100.0);
    for r in &rows {
        let dynamics = MujocoActivation::new([r[ta], r[td], r[w]]).unwrap();
        let at = format!("dynprm = ({}, {}, {}), act = {}, ctrl = {}", r[ta], r[td], r[w], r[act], r[ctrl]);
        let check = if r[w] == 0.0 { &mut hard } else { &mut smooth };
        check.check(dynamics.derivative(Activation(r[act]), Excitation(r[ctrl])), r[d], &at);
    }
}

#[test]
fn f32_components_track_the_references() {
    // f32 evaluates the same expressions: agreement to single-precision rounding.
    let (h, rows) = table("degroote_force_length.csv");
    let [x, a] = columns(&h, ["normalized_length", "active"]);
    let active = DeGrooteActiveForceLength::<f32>::default();
    for r in rows.iter().filter(|r| r[x] > 0.3) {
        let ours = f64::from(active.force(r[x] as f32));
        assert!(
            (ours - r[a]).abs() <= 1e-5 * r[a].abs().max(1e-2),
            "f32 active at {}: {ours} vs {}",
            r[x],
            r[a]
        );
    }
    // Millard's default curves in f32: the Bézier parameter solved in f32 is
    // off by the rounding of x(u) (a few ε at the control points' scale, about
    // 1), which moves the value by its slope.
    let (h, rows) = table("millard_curves.csv");
    let [curve, set, x, value, derivative] =
        columns(&h, ["curve", "parameter_set", "x", "value", "derivative"]);
    let (fl, fp) = (MillardActiveForceLength::<f32>::default(), MillardFiberForceLength::<f32>::default());
    let (fv, ft) = (MillardForceVelocity::<f32>::default(), MillardTendonCurve::<f32>::default());
    for r in rows.iter().filter(|r| r[set] == 0.0 && r[curve] != 3.0) {
        let at = r[x] as f32;
        let ours = f64::from(match r[curve] as usize {
            0 => fl.force(at),
            1 => fp.force(at),
            2 => fv.multiplier(at),
            _ => ft.normalized_force(at),
        });
        let allowed = 8.0
            * f64::from(f32::EPSILON)
            * (r[value].abs().max(1.0) + r[derivative].abs() * r[x].abs().max(1.0));
        assert!(
            (ours - r[value]).abs() <= allowed,
            "f32 Millard curve {} at {}: {ours} vs {}",
            r[curve],
            r[x],
            r[value]
        );
    }
    let (h, rows) = table("mujoco_gain_bias.csv");
    let [set, len, vel, gain] = columns(&h, ["parameter_set", "length", "velocity", "gain"]);
    let m = MujocoMuscle::<f32>::new([0.6, 1.2, 1179.0, 200.0, 0.4, 1.8, 7.5, 1.0, 1.5], [0.04, 0.08], 10.0)
        .unwrap();
    for r in rows.iter().filter(|r| r[set] == 1.0) {
        let ours = f64::from(m.gain(r[len] as f32, r[vel] as f32));
        // Inputs rounded to f32 move the curve by its slope (≤ ~10⁴ N/m · 10⁻⁹ m).
        assert!(
            (ours - r[gain]).abs() <= 2e-4 * 1179.0,
            "f32 gain at {}, {}: {ours} vs {}",
            r[len],
            r[vel],
            r[gain]
        );
    }
}

/// Invariants of the peer components for f64 and f32: the shapes their
/// libraries document, and activation steps that never overshoot.
macro_rules! peer_invariants {
    ($modname:ident, $t:ty, $tol:expr) => {
        mod $modname {
            use super::*;
            use proptest::prelude::*;
            type F = $t;

            proptest! {
                // De Groote's force-velocity curve increases through (−1, 0) and (0, 1).
                #[test]
                fn de_groote_force_velocity_increases(v in -1.0f64..1.0, dv in 1e-3f64..0.5) {
                    let fv = DeGrooteForceVelocity::<F>::default();
                    prop_assert!(fv.force((10.0 * (v + dv)) as F) >= fv.force((10.0 * v) as F) - $tol);
                    let fv = DeGrooteForceVelocity::<F>::default();
                    let f = fv.multiplier(v as F);
                    let back = fv.inverse_multiplier(f);
                    prop_assert!((f64::from(back) - v).abs() < 1e3 * $tol);
                }

                // The active curve is 1 at l̂ = 1 and stays in [0, 1.0011]: its maximum,
                // 1.00107 (OpenSim's value), lies at l̂ = 1 + 0.0133 w, not at 1.
                #[test]
                fn de_groote_active_stays_below_its_maximum(x in 0.3f64..2.0, w in 1.0f64..3.0) {
                    let fl = DeGrooteActiveForceLength::<F>::new(w as F).unwrap();
                    let v = f64::from(fl.force(x as F));
                    prop_assert!((0.0..=1.001074 + $tol).contains(&v), "{v} at {x}");
                    prop_assert!((f64::from(fl.force(1.0)) - 1.0).abs() < 10.0 * $tol);
                }

                // The active curve's local expansion (used by the geometry solvers)
                // agrees with the curve wherever it accepts a point.
                #[test]
                fn de_groote_active_expansion_agrees(x0 in 0.3f64..2.0, t in -1.0f64..1.0, scale in -12.0f64..-2.0, w in 1.0f64..2.5) {
                    let fl = DeGrooteActiveForceLength::<F>::new(w as F).unwrap();
                    let e = fl.local_expansion(x0 as F).unwrap();
                    prop_assert_eq!(e.value(), fl.force(x0 as F));
                    let x = (x0 * (1.0 + t * 10f64.powf(scale))) as F;
                    if let Some(v) = e.value_at(x) {
                        let exact = fl.force(x);
                        prop_assert!((v - exact).abs() <= 64.0 * F::EPSILON * exact.abs().max(1e-3), "{} vs {} at {}", v, exact, x);
                    }
                    // A solver step's spacing is accepted wherever the curve is not tiny.
                    if F::EPSILON < 1e-10 && fl.force(x0 as F) > 1e-3 {
                        prop_assert!(e.value_at((x0 * (1.0 + 2e-7)) as F).is_some());
                    }
                }

                // The passive and tendon curves increase; the tendon curve is 0 at slack, F_max at e_T.
                #[test]
                fn de_groote_passive_and_tendon_increase(x in 0.2f64..2.0, dx in 1e-3f64..0.3, e in 0.02f64..0.2) {
                    let fp = DeGrootePassiveForceLength::<F>::default();
                    prop_assert!(fp.force((x + dx) as F) > fp.force(x as F));
                    let tendon = DeGrooteTendon::<F>::new(DeGrooteTendonCurve::new(e as F).unwrap(), 0.3, 1000.0).unwrap();
                    let l = 0.3 * (0.95 + 0.1 * x / 2.0);
                    prop_assert!(tendon.force((l + 1e-3) as F) > tendon.force(l as F));
                    prop_assert!(tendon.stiffness(l as F) > 0.0);
                    prop_assert!((tendon.curve().normalized_force((1.0 + e) as F) - 1.0).abs() < 1e3 * $tol);
                }

                // MuJoCo's curves: length curve in [0, 1], velocity curve nondecreasing in [0, fvmax],
                // passive curve nondecreasing and ≥ 0.
                #[test]
                fn mujoco_curve_shapes(x in 0.0f64..2.5, dx in 1e-3f64..0.3, v in -3.0f64..3.0, dv in 1e-3f64..0.5) {
                    let (fl, fv, fp) = (
                        MujocoForceLength::<F>::default(),
                        MujocoForceVelocity::<F>::default(),
                        MujocoPassiveForceLength::<F>::default(),
                    );
                    prop_assert!((0.0..=1.0).contains(&fl.force(x as F)));
                    prop_assert!(fv.force((v + dv) as F) >= fv.force(v as F));
                    prop_assert!((0.0..=1.2 + $tol).contains(&fv.force(v as F)));
                    prop_assert!(fp.force((x + dx) as F) >= fp.force(x as F));
                    prop_assert!(fp.force(x as F) >= 0.0);
                }

                // Every activation step lands between its start and the (clamped) excitation.
                #[test]
                fn activation_steps_do_not_overshoot(a in 0.0f64..1.0, u in 0.0f64..1.0, dt in 1e-4f64..0.05, w in 0.0f64..0.5) {
                    let (a, u, dt) = (a as F, u as F, dt as F);
                    let thelen = FirstOrderActivation::<F>::new(0.01, 0.04, 0.0).unwrap();
                    let de_groote = DeGrooteActivation::<F>::default();
                    let mujoco = MujocoActivation::<F>::new([0.01, 0.04, w as F]).unwrap();
                    for next in [thelen.step(Activation(a), Excitation(u), dt).0, de_groote.step(Activation(a), Excitation(u), dt).0, mujoco.step(Activation(a), Excitation(u), dt).0] {
                        prop_assert!((a.min(u) - $tol..=a.max(u) + $tol).contains(&next), "{a} → {next} towards {u}");
                    }
                }
            }
        }
    };
}

peer_invariants!(invariants_f64, f64, 1e-12);
peer_invariants!(invariants_f32, f32, 1e-5);

#[test]
fn peer_constructors_reject_invalid_parameters() {
    assert!(DeGrootePassiveForceLength::new(0.0f64).is_err());
    assert!(DeGrooteForceVelocity::new(-1.0f64).is_err());
    assert!(DeGrooteTendonCurve::new(f64::INFINITY).is_err());
    assert!(DeGrooteTendon::opensim(0.0f64, 1000.0).is_err());
    // The slack length and F_max swapped: 1000 m is no slack length.
    assert!(DeGrooteTendon::opensim(1000.0f64, 0.3).is_err());
    assert!(DeGrooteActivation::new(0.015f64, 0.06, -0.1).is_err());
    assert!(FirstOrderActivation::new(0.01f64, f64::NAN, 0.01).is_err());
    assert!(MujocoActivation::new([0.01f64, 0.0, 0.0]).is_err());
    assert!(MujocoActivation::new([0.01f64, 0.04, -1.0]).is_err());
    assert!(MujocoForceLength::new(1.0f64, 1.6).is_err());
    assert!(MujocoForceVelocity::new(1.5f64, 0.9).is_err());
    assert!(MujocoPassiveForceLength::new(1.6f64, -0.1).is_err());
    let mut prm = MujocoMuscle::<f64>::DEFAULT_PRM;
    prm[6] = 0.0; // vmax
    let err = MujocoMuscle::new(prm, [0.2, 0.26], 1.0).unwrap_err();
    assert!(err.to_string().contains("vmax"), "{err}");
    assert!(MujocoMuscle::with_force(-5.0f64, [0.2, 0.26]).is_err());
    assert!(MujocoMuscle::with_force(500.0f64, [0.2, f64::NAN]).is_err());
}

#[test]
fn curve_comparison_example_supports_docs_validation_md() {
    // docs/validation.md quotes these (synthetic cycle, subject 1, 80 r.p.m. at 14 N m).
    let (_, _, rows) = curve_comparison::compare().unwrap();
    let r2 = |name: &str| rows.iter().find(|r| r.name.starts_with(name)).unwrap().comparison.r_squared;
    let rmse =
        |name: &str| rows.iter().find(|r| r.name.starts_with(name)).unwrap().comparison.normalized_rmse;
    assert!(
        (r2("De Groote (OpenSim") - 0.94).abs() < 0.01 && (rmse("De Groote (OpenSim") - 0.037).abs() < 0.002
    );
    assert!((r2("De Groote, v_max") - 0.96).abs() < 0.01 && (rmse("De Groote, v_max") - 0.026).abs() < 0.002);
    assert!((r2("Millard (OpenSim") - 0.98).abs() < 0.01 && (rmse("Millard (OpenSim") - 0.010).abs() < 0.002);
    assert!((r2("Thelen (OpenSim") - 0.95).abs() < 0.01 && (rmse("Thelen (OpenSim") - 0.023).abs() < 0.002);
    assert!(r2("MuJoCo (defaults") < 0.05);
    assert!((r2("MuJoCo, v_max") - 0.85).abs() < 0.01 && (rmse("MuJoCo, v_max") - 0.044).abs() < 0.002);
}

/// The `# ... parameters: k=v ...` line of a forward-simulation CSV.
fn parameters(name: &str) -> std::collections::HashMap<String, f64> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let line =
        text.lines().find(|l| l.starts_with('#') && l.contains("parameters:")).expect("a parameters line");
    let list = &line[line.find("parameters:").unwrap() + "parameters:".len()..];
    list.split_whitespace()
        .map(|kv| {
            let (k, v) = kv.split_once('=').unwrap_or_else(|| panic!("{name}: {kv}"));
            (k.to_owned(), v.parse::<f64>().unwrap_or_else(|e| panic!("{name}: {kv}: {e}")))
        })
        .collect()
}

/// The `DeGrooteFregly2016Muscle` of a forward-simulation CSV's parameters.
fn forward_unit(
    p: &std::collections::HashMap<String, f64>,
) -> musculotendon::musculotendon::DeGrooteUnit<f64> {
    use musculotendon::musculotendon::{DeGrooteParameters, MusculotendonUnit, TendonCompliance};
    let compliance = if p["rigid"] == 1.0 { TendonCompliance::Rigid } else { TendonCompliance::Compliant };
    MusculotendonUnit::de_groote(&DeGrooteParameters {
        pennation_angle_at_optimal: p["alpha_deg"].to_radians(),
        tendon_strain_at_one_norm_force: p["strain"],
        ..DeGrooteParameters::new(p["fmax"], p["lopt"], p["ls"])
    })
    .expect("the CSV's parameters are OpenSim's valid ones")
    .with_tendon_compliance(compliance)
}

mod musculotendon_forward {
    use super::{columns, forward_unit, parameters, table};
    use musculotendon::musculotendon::{
        FixedStep, MusculotendonOutput, MusculotendonTrial, Start, StepOrder,
    };

    /// Worst |Δ tendon force| / F_max and |Δ fibre length| / l_opt of the
    /// fixed-step integrator at `refine` steps per sample against OpenSim.
    fn errors(case: &str, refine: usize) -> (f64, f64) {
        let name = format!("degroote_forward_{case}.csv");
        let unit = forward_unit(&parameters(&name));
        errors_of(&name, refine, 0.0, |trial, settings| unit.simulate(trial, settings).unwrap())
    }

    /// As [`errors`], for the forward simulation `name` and the unit that
    /// `simulate` runs, started as OpenSim starts it ([`Start::Default`]: the
    /// preset's), from time `from` on.
    pub(super) fn errors_of(
        name: &str,
        refine: usize,
        from: f64,
        simulate: impl Fn(&MusculotendonTrial<'_, f64>, &FixedStep<f64>) -> MusculotendonOutput<f64>,
    ) -> (f64, f64) {
        let p = parameters(name);
        let case = name;
        let (header, rows) = table(name);
        let [t, l_f, f_t, mtu] = columns(&header, ["time", "fiber_length", "tendon_force", "mtu_length"]);
        let dt = p["dt"] / refine as f64;
        let n = (rows.len() - 1) * refine + 1;
        let time = |i: usize| i as f64 * dt;
        let mtu_length: Vec<f64> =
            (0..n).map(|i| p["mtu_offset"] + p["mtu_amp"] * (p["mtu_omega"] * time(i)).sin()).collect();
        let excitation: Vec<f64> =
            (0..n).map(|i| p["u_offset"] + p["u_amp"] * (p["u_omega"] * time(i)).sin()).collect();
        let out = simulate(
            &MusculotendonTrial {
                mtu_length: &mtu_length,
                excitation: &excitation,
                sample_interval: dt,
                start: Start::Default { activation: p["a0"] },
            },
            &FixedStep { order: StepOrder::Second, ..FixedStep::default() },
        );
        let (mut force, mut length) = (0.0f64, 0.0f64);
        for (k, row) in rows.iter().enumerate() {
            assert!((row[t] - time(k * refine)).abs() < 1e-12, "{case}: {} at sample {k}", row[t]);
            // (OpenSim lands on the output times within about 1e-13 s.)
            assert!(
                (row[mtu] - mtu_length[k * refine]).abs() < 1e-12,
                "{case}: {} vs {} m at {}",
                row[mtu],
                mtu_length[k * refine],
                row[t]
            );
            if row[t] >= from {
                force = force.max((out.tendon_force[k * refine] - row[f_t]).abs() / p["fmax"]);
                length = length.max((out.fiber_length[k * refine] - row[l_f]).abs() / p["lopt"]);
            }
        }
        (force, length)
    }

    /// The implicit fixed-step integrator (BDF2) against OpenSim 4.6's forward
    /// simulation of the same `DeGrooteFregly2016Muscle` (explicit tendon
    /// compliance, accuracy 1e-10): at the data's 1 kHz within 1.3e-4 F_max in
    /// tendon force and 1.1e-5 l_opt in fibre length (measured 0.7–1.2e-4 and
    /// 3.5–9.9e-6), and converging to OpenSim's answer at second order as the
    /// step is refined (each halving cuts both errors about fourfold; at 8 steps
    /// per sample within 2.5e-6 F_max and 1.7e-7 l_opt). A rigid tendon's fibre
    /// length is kinematic: it agrees to rounding at any step.
    #[test]
    fn fixed_step_converges_to_opensim_at_second_order() {
        for case in ["pennate", "stiff", "soft", "rigid"] {
            let errors: Vec<(f64, f64)> = [1, 2, 4, 8].iter().map(|&refine| errors(case, refine)).collect();
            println!("{case}: {errors:?}");
            let (force, length) = errors[0];
            assert!(force < 1.3e-4 && length < 1.1e-5, "{case} at 1 kHz: {errors:?}");
            let (force, length) = errors[3];
            assert!(force < 2.5e-6 && length < 1.7e-7, "{case} at 8 kHz: {errors:?}");
            for pair in errors.windows(2) {
                let force_ratio = pair[0].0 / pair[1].0;
                assert!((3.2..4.8).contains(&force_ratio), "{case}: {errors:?}");
                if case != "rigid" {
                    let length_ratio = pair[0].1 / pair[1].1;
                    assert!((3.2..4.8).contains(&length_ratio), "{case}: {errors:?}");
                }
            }
            if case == "rigid" {
                assert!(errors.iter().all(|e| e.1 < 1e-11), "{errors:?}");
            }
        }
    }
}

mod musculotendon_adaptive {
    use super::{columns, forward_unit, parameters, table};
    use musculotendon::musculotendon::{Adaptive, MusculotendonTrial, Start};

    /// The adaptive integrator (Dormand–Prince 5(4) on the explicit form)
    /// against OpenSim 4.6's forward simulations, inputs read from the 1 kHz
    /// samples: over 1 s within 1e-5 F_max in tendon force and 1e-6 l_opt in
    /// fibre length (the target) at tolerance 1e-6 already, and within 5e-8
    /// F_max and 1e-8 l_opt at the default 1e-8 (measured up to 1.3e-8 and
    /// 2.7e-9); the error falls with the tolerance, to OpenSim's own accuracy.
    #[test]
    fn adaptive_agrees_with_opensim() {
        for case in ["pennate", "stiff", "soft", "rigid"] {
            let name = format!("degroote_forward_{case}.csv");
            let p = parameters(&name);
            let (header, rows) = table(&name);
            let [l_f, f_t, mtu] = columns(&header, ["fiber_length", "tendon_force", "mtu_length"]);
            let unit = forward_unit(&p);
            let mtu_length: Vec<f64> = rows.iter().map(|r| r[mtu]).collect();
            let excitation: Vec<f64> = (0..rows.len())
                .map(|i| p["u_offset"] + p["u_amp"] * (p["u_omega"] * i as f64 * p["dt"]).sin())
                .collect();
            let mut previous = f64::INFINITY;
            for (tolerance, force_bound, length_bound) in
                [(1e-6, 1e-5, 1e-6), (1e-8, 5e-8, 1e-8), (1e-10, 2e-9, 3e-10)]
            {
                let out = unit
                    .simulate_adaptive(
                        &MusculotendonTrial {
                            mtu_length: &mtu_length,
                            excitation: &excitation,
                            sample_interval: p["dt"],
                            start: Start::Equilibrium { activation: p["a0"] },
                        },
                        &Adaptive {
                            relative_tolerance: tolerance,
                            absolute_tolerance: tolerance,
                            ..Adaptive::default()
                        },
                    )
                    .unwrap();
                let (mut force, mut length) = (0.0f64, 0.0f64);
                for (k, row) in rows.iter().enumerate() {
                    force = force.max((out.tendon_force[k] - row[f_t]).abs() / p["fmax"]);
                    length = length.max((out.fiber_length[k] - row[l_f]).abs() / p["lopt"]);
                }
                println!(
                    "{case} at {tolerance:e}: {force:e} F_max, {length:e} l_opt, {} evaluations",
                    out.evaluations.iter().sum::<usize>()
                );
                assert!(
                    force < force_bound && length < length_bound,
                    "{case} at {tolerance:e}: {force:e} F_max, {length:e} l_opt"
                );
                assert!(force < previous, "{case}: the error does not fall with the tolerance");
                previous = force;
            }
        }
    }
}

/// Thelen2003Muscle and Millard2012EquilibriumMuscle at random states
/// (`opensim_muscle_states.csv`: F_max 1000 N, l₀ 0.1 m, l_s 0.2 m, 0.17 rad
/// at l₀): the pennation, the tendon length and force, the multipliers, and
/// the fibre velocity OpenSim solves for from the force balance, from the
/// crate's components. Closed forms agree to 10⁻¹²; the damped Millard fibre's
/// velocity to OpenSim's Newton tolerance (a force error of 10⁻¹⁰ F_max,
/// 10⁻¹⁰/β v_max l₀ in velocity), and its reported multiplier (from the
/// iteration before the last) to the same step times the curve's slope.
#[test]
fn thelen_and_millard_muscles_match_opensim_at_random_states() {
    use musculotendon::force_length::GaussianForceLength;
    use musculotendon::muscle::{FascicleForce, MuscleParameters};
    use musculotendon::opensim::{MillardFiber, MillardTendon, ThelenFiber, ThelenTendon};
    let (h, rows) = table("opensim_muscle_states.csv");
    let [kind, a, lce, mtu, phi, tl, fal, fpe, fv, ft, ff, vf] = columns(
        &h,
        [
            "muscle",
            "activation",
            "fiber_length",
            "mtu_length",
            "pennation",
            "tendon_length",
            "active_force_length",
            "passive_force",
            "force_velocity",
            "tendon_force",
            "fiber_force",
            "fiber_velocity",
        ],
    );
    let (f_max, l0, l_s, alpha) = (1000.0, 0.1, 0.2, 0.17);
    let parameters = MuscleParameters::from_optimal_fiber_length(f_max, l0).unwrap();
    let thelen = ThelenFiber::opensim(parameters);
    let thelen_tendon = ThelenTendon::opensim(l_s, f_max).unwrap();
    let millard =
        [MillardFiber::opensim(parameters, 0.1).unwrap(), MillardFiber::opensim(parameters, 0.0).unwrap()];
    let millard_tendon = MillardTendon::new(MillardTendonCurve::default(), l_s, f_max).unwrap();
    let names = ["Thelen2003Muscle", "Millard2012 (damped)", "Millard2012 (no damping)"];
    let mut geometry = Agreement::new("Thelen/Millard pennation and tendon length", 1.0);
    let mut forces: Vec<Agreement> = names.iter().map(|n| Agreement::new(n, f_max)).collect();
    let mut multipliers = Agreement::new("Thelen/Millard multipliers", 1.0);
    let mut velocities = Agreement::new("Thelen/Millard fibre velocity (m/s)", 1.0);
    let thickness = l0 * f64::sin(alpha);
    for r in &rows {
        let at = format!("{} at a = {}, l_f = {}, l_MTU = {}", names[r[kind] as usize], r[a], r[lce], r[mtu]);
        let pennation = constant_thickness_pennation(thickness, r[lce]).unwrap();
        geometry.check(pennation, r[phi], &at);
        let tendon_length = r[mtu] - r[lce] * pennation.cos();
        geometry.check(tendon_length, r[tl], &at);
        let l_hat = r[lce] / l0;
        let k = r[kind] as usize;
        let (active, passive, tendon_force) = if k == 0 {
            (
                GaussianForceLength::thelen2003().force(l_hat),
                thelen.passive_force_length().force(l_hat),
                thelen_tendon.force(tendon_length),
            )
        } else {
            let m = &millard[k - 1];
            (
                m.active_force_length().force(l_hat),
                m.passive_force_length().force(l_hat),
                millard_tendon.force(tendon_length),
            )
        };
        multipliers.check(active, r[fal], &at);
        multipliers.check(passive, r[fpe], &at);
        forces[k].check(tendon_force, r[ft], &at);
        let fiber_force = tendon_force / (f_max * pennation.cos());
        let v_hat = if k == 0 {
            thelen.velocity_carrying(l_hat, fiber_force, r[a])
        } else {
            millard[k - 1].velocity_carrying(l_hat, fiber_force, r[a])
        };
        // Damped: 10⁻¹⁰ F_max of force error over dF̂/dx ≥ β, in m/s (v_max l₀
        // = 1 m/s). Undamped: the multiplier OpenSim inverts carries its
        // curves' differences (below 10⁻¹³, `millard_curves_match_opensim`)
        // and its inverse curve solves the Bézier parameter to 100 ε: both
        // divided by the curve's slope F̂_v′ in x.
        let velocity_bound = match k {
            1 => 1e-10 / 0.1,
            2 => {
                (1e-13 + 100.0 * f64::EPSILON)
                    / millard[1].force_velocity().multiplier_and_derivative(v_hat / 10.0).1
            }
            _ => 0.0,
        };
        velocities.check_within(v_hat * l0, r[vf], velocity_bound, &at);
        let x = v_hat / 10.0;
        let multiplier = if k == 0 {
            thelen.force_velocity().multiplier(x, r[a])
        } else {
            millard[k - 1].force_velocity().multiplier(x)
        };
        // OpenSim's state dynamics use Thelen's multiplier unfloored (negative
        // where the tendon pulls less than the passive fibre: the velocity is
        // then that of the linear extension); the crate's multiplier and fibre
        // force floor it at 0, as OpenSim's calcfvInv does.
        if r[fv] >= 0.0 {
            let slope =
                if k == 0 { 0.0 } else { millard[k - 1].force_velocity().multiplier_and_derivative(x).1 };
            multipliers.check_within(multiplier, r[fv], velocity_bound * slope, &at);
            let ours = if k == 0 {
                thelen.normalized_fascicle_force(l_hat, v_hat, r[a])
            } else {
                millard[k - 1].normalized_fascicle_force(l_hat, v_hat, r[a])
            };
            forces[k].check_within(ours * f_max, r[ff], velocity_bound * f_max, &at);
        }
    }
}

/// The Thelen2003Muscle and Millard2012EquilibriumMuscle presets against
/// OpenSim 4.6's forward simulations of the same muscles (OpenSim's defaults,
/// F_max 1000 N, l_opt 0.1 m, l_s 0.2 m, 10° at l_opt; the DeGroote cases'
/// drive): the fixed-step integrator (BDF2) at the data's 1 kHz and refined,
/// converging to OpenSim's answer at second order as for the DeGroote muscle.
/// (OpenSim integrates the fibre length of these equilibrium muscles; Thelen's
/// has no rigid-tendon mode.)
#[test]
fn thelen_and_millard_presets_converge_to_opensim() {
    use musculotendon::musculotendon::{
        Millard2012Parameters, MusculotendonUnit, TendonCompliance, Thelen2003Parameters,
    };
    for case in [
        "thelen_forward_pennate",
        "millard_forward_pennate",
        "millard_forward_classic",
        "millard_forward_rigid",
    ] {
        let name = format!("{case}.csv");
        let p = parameters(&name);
        let compliance =
            if p["rigid"] == 1.0 { TendonCompliance::Rigid } else { TendonCompliance::Compliant };
        // Each starts as OpenSim starts it (Start::Default): the Millard muscle
        // at rest, the Thelen muscle with the MTU velocity split between fibre
        // and tendon by their stiffnesses.
        let from = 0.0;
        let errors: Vec<(f64, f64)> = [1, 2, 4]
            .iter()
            .map(|&refine| {
                if p["muscle"] == 1.0 {
                    let unit = MusculotendonUnit::thelen2003(&Thelen2003Parameters {
                        pennation_angle_at_optimal: p["alpha_deg"].to_radians(),
                        fmax_tendon_strain: p["strain"],
                        ..Thelen2003Parameters::new(p["fmax"], p["lopt"], p["ls"])
                    })
                    .unwrap();
                    musculotendon_forward::errors_of(&name, refine, from, |t, s| unit.simulate(t, s).unwrap())
                } else {
                    let mut q = Millard2012Parameters::new(p["fmax"], p["lopt"], p["ls"]);
                    q.pennation_angle_at_optimal = p["alpha_deg"].to_radians();
                    q.fiber_damping = p["damping"];
                    q.tendon_force_length.strain_at_one_norm_force = p["strain"];
                    let unit = MusculotendonUnit::millard2012(&q).unwrap().with_tendon_compliance(compliance);
                    musculotendon_forward::errors_of(&name, refine, from, |t, s| unit.simulate(t, s).unwrap())
                }
            })
            .collect();
        println!("{case}: {errors:?}");
        // At 1 kHz (measured: Millard 2.2–2.5e-4 F_max and 2e-5 l_opt, Thelen
        // from its first sample 1.6e-4 and 7.2e-6), and each halving of the step
        // cutting the force error about fourfold.
        let (force, length) = errors[0];
        assert!(force < 3e-4 && length < 2.5e-5, "{case} at 1 kHz: {errors:?}");
        for pair in errors.windows(2) {
            let ratio = pair[0].0 / pair[1].0;
            assert!((3.0..4.8).contains(&ratio), "{case}: {errors:?}");
        }
        if compliance == TendonCompliance::Rigid {
            assert!(errors.iter().all(|e| e.1 < 1e-11), "{case}: {errors:?}");
        }
    }
}

/// The synthetic chapter 2 lab's paths are OpenSim's: the Rajagopal (2016) ankle muscles'
/// polynomials carried in `synthetic` equal numpy's fits (`rajagopal_ankle_polynomials.csv`),
/// `PolynomialPath::fit` on OpenSim's grid reproduces them, and the lengths and moment arms
/// match OpenSim's own (`Muscle.getLength`, `computeMomentArm`) to 0.6 mm and 0.1 mm.
#[test]
fn rajagopal_paths_match_opensim() {
    use musculotendon::musculotendon::PolynomialPath;
    use musculotendon::synthetic::{
        AnkleMuscle, RAJAGOPAL_HEIGHT, RAJAGOPAL_MASS, RAJAGOPAL_SPECIFIC_TENSION, ScaledLeg,
    };
    let leg = ScaledLeg::new(RAJAGOPAL_HEIGHT, RAJAGOPAL_MASS).unwrap();
    let (header, grid) = table("rajagopal_ankle_paths.csv");
    let (_, polynomials) = table("rajagopal_ankle_polynomials.csv");
    let (_, properties) = table("rajagopal_ankle_muscles.csv");
    let [knee, ankle] = columns(&header, ["knee_angle_deg", "ankle_angle_deg"]);
    let q: Vec<[f64; 2]> = grid.iter().map(|r| [r[knee].to_radians(), r[ankle].to_radians()]).collect();
    for (k, muscle) in AnkleMuscle::ALL.into_iter().enumerate() {
        let name = muscle.opensim_name();
        let path = leg.path(muscle);
        // The constants are numpy's coefficients.
        for (c, e) in path.coefficients().iter().zip(&polynomials[k][1..]) {
            assert!(relative_eq!(*c, *e, max_relative = 1e-15), "{name}: {c} vs {e}");
        }
        // The Rust fit of OpenSim's grid is numpy's (a well-conditioned design: 1e-9 m).
        let lengths: Vec<f64> = grid.iter().map(|r| r[column(&header, &format!("{name}_length"))]).collect();
        let refit = PolynomialPath::fit(path.degree(), &q, &lengths).unwrap();
        for sample in q.iter().step_by(37) {
            assert!((refit.length(sample) - path.length(sample)).abs() < 1e-9, "{name} refit at {sample:?}");
        }
        // And both are OpenSim's path: length to 0.6 mm, moment arm to 0.1 mm.
        let arm_column = column(&header, &format!("{name}_ankle_moment_arm"));
        for (r, sample) in grid.iter().zip(&q) {
            let (l, arms) = path.length_and_moment_arms(sample);
            assert!(
                (l - r[column(&header, &format!("{name}_length"))]).abs() < 6e-4,
                "{name} length at {sample:?}"
            );
            assert!(
                (arms[1] - r[arm_column]).abs() < 1e-4,
                "{name} moment arm at {sample:?}: {} vs {}",
                arms[1],
                r[arm_column]
            );
        }
        // The unscaled leg's properties are the model's.
        assert!(relative_eq!(leg.optimal_fiber_length(muscle), properties[k][2], max_relative = 1e-12));
        assert!(relative_eq!(
            leg.max_isometric_force(muscle, RAJAGOPAL_SPECIFIC_TENSION),
            properties[k][1],
            max_relative = 1e-12
        ));
    }
}
