//! `.osim` muscles as units (issue #32): one way from a muscle to its unit,
//! every flag of the file applied, checked against OpenSim 4.6's own numbers
//! (`tests/data/generate_osim_unit_references.py` wrote `tests/data/io/opensim_*.csv`).
#![cfg(feature = "io")]

use approx::assert_relative_eq;
use musculotendon::io::{self, CsvOptions, TimeBase};
use musculotendon::musculotendon::{
    ActivationMode, FixedStep, MusculotendonTrial, MusculotendonUnit, OpenSimClass, OpenSimFlags,
    OpenSimUnit, Start, TendonCompliance,
};
use musculotendon::{Error, UnsupportedFault};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/io").join(name)
}

fn leg() -> String {
    std::fs::read_to_string(data("leg.osim")).unwrap()
}

/// The columns of a reference CSV, by label.
fn reference(name: &str) -> io::Table {
    io::read_csv(
        data(name),
        &CsvOptions { time: TimeBase::Rate { rate: 1.0, start: 0.0 }, ..Default::default() },
    )
    .unwrap()
}

/// A trial of three samples whose MTU length changes at `speed` (its one-sided
/// differences give exactly that speed), excitation `u`.
fn trial_at<'a>(
    length: &'a mut Vec<f64>,
    excitation: &'a [f64],
    speed: f64,
    dt: f64,
) -> MusculotendonTrial<'a, f64> {
    let l0 = length[0];
    *length = (0..3).map(|i| l0 + speed * dt * i as f64).collect();
    MusculotendonTrial::new(length, excitation, dt, excitation[0])
}

#[test]
fn the_first_sample_of_every_leg_muscle_is_opensims_equilibrium() {
    // Issue #32: the Millard muscle started at equilibrium with the MTU velocity (247.35 N)
    // where OpenSim starts it at rest (180.75 N). Start::Default is OpenSim's start.
    let model = io::read_osim(data("leg.osim")).unwrap();
    let units = model.units().unwrap();
    let names: Vec<&str> = units.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["mg", "lg", "sol", "ta"]);
    let opensim = reference("opensim_leg_equilibrium.csv");
    let column = |label: &str| opensim.column(label).unwrap();
    let excitation = [0.3; 3];
    for (i, (name, unit)) in units.iter().enumerate() {
        let mut l = vec![column("mtu_length")[i]];
        let trial = trial_at(&mut l, &excitation, column("mtu_speed")[i], 1e-4);
        let out = unit.simulate(&trial, &FixedStep::default()).unwrap();
        // OpenSim's equilibrium tolerances: 1e-8 F_max (Millard, Thelen), 1e-10 in F/F_max
        // bisected (De Groote).
        let f_max = unit.max_isometric_force();
        assert_relative_eq!(out.tendon_force[0], column("tendon_force")[i], epsilon = 1e-7 * f_max);
        assert_relative_eq!(out.fiber_length[0], column("fiber_length")[i], epsilon = 1e-9);
        assert_relative_eq!(out.tendon_length[0], column("tendon_length")[i], epsilon = 1e-9);
        assert_relative_eq!(out.pennation[0], column("pennation")[i], epsilon = 1e-6);
        assert_eq!(out.activation[0], 0.3, "{name}");
    }
    // Starting the Millard muscle at equilibrium with the MTU velocity is still a choice, and differs.
    let (_, lg) = &units[1];
    let mut l = vec![column("mtu_length")[1]];
    let trial = trial_at(&mut l, &excitation, column("mtu_speed")[1], 1e-4);
    let OpenSimClass::Millard(unit) = lg.class() else { panic!("lg is a Millard muscle") };
    let moving = unit
        .simulate(
            &MusculotendonTrial { start: Start::Equilibrium { activation: 0.3 }, ..trial },
            &FixedStep::default(),
        )
        .unwrap();
    assert!(moving.tendon_force[0] - column("tendon_force")[1] > 50.0, "{}", moving.tendon_force[0]);
}

#[test]
fn a_rigid_tendon_muscle_gives_opensims_forces() {
    let model = io::read_osim(data("leg.osim")).unwrap();
    let unit = model.muscle("ta").unwrap().unit().unwrap();
    let OpenSimClass::RigidTendon(ta) = unit.class() else { panic!("ta is a RigidTendonMuscle") };
    let opensim = reference("opensim_rigid_tendon.csv");
    let column = |label: &str| opensim.column(label).unwrap();
    for i in 0..opensim.len() {
        let s = ta.state(column("mtu_length")[i], column("mtu_speed")[i], column("excitation")[i]);
        // SimmSpline evaluated as OpenSim does: to rounding.
        assert_relative_eq!(s.fiber_length, column("fiber_length")[i], max_relative = 1e-14);
        assert_relative_eq!(s.pennation, column("pennation")[i], max_relative = 1e-12);
        assert_relative_eq!(s.tendon_force, column("tendon_force")[i], epsilon = 1e-9, max_relative = 1e-12);
        assert_relative_eq!(
            s.normalized_fiber_force * 900.0,
            column("fiber_force")[i],
            epsilon = 1e-9,
            max_relative = 1e-12
        );
    }
    // At the default curves' knots the spline returns OpenSim's values: F̂_a(1.045) = 0.993333, etc.
    let p = ta.parameters();
    assert_relative_eq!(p.active_force_length_curve.value(1.045), 0.993333, epsilon = 1e-15);
    assert_relative_eq!(p.force_velocity_curve.value(0.0), 1.0, epsilon = 1e-15);
    assert_relative_eq!(p.passive_force_length_curve.value(1.6), 2.0, epsilon = 1e-15);
    // A trial: activation is the excitation; the tendon stays at its slack length.
    let l: Vec<f64> = (0..50).map(|i| 0.3 + 0.001 * i as f64).collect();
    let u: Vec<f64> = (0..50).map(|i| 0.02 * i as f64).collect();
    let out = unit.simulate(&MusculotendonTrial::new(&l, &u, 1e-2, 0.0), &FixedStep::default()).unwrap();
    assert_eq!(out.activation, u);
    assert!(out.tendon_length.iter().all(|&t| t == 0.22));
    assert_relative_eq!(out.fiber_velocity[10], 0.1, max_relative = 1e-9); // the path's speed, as OpenSim
}

#[test]
fn every_flag_of_the_file_is_applied() {
    // Issue #32: `ignore_tendon_compliance` was dropped on the way through the per-class presets.
    let rigid = leg().replace(
        "<max_isometric_force>1500</max_isometric_force>",
        "<max_isometric_force>1500</max_isometric_force><ignore_tendon_compliance>true</ignore_tendon_compliance>",
    );
    let model = io::osim::parse_osim("rigid.osim", &rigid).unwrap();
    let mg = model.muscle("mg").unwrap();
    let unit = mg.unit().unwrap();
    let OpenSimClass::DeGroote(u) = unit.class() else { panic!("mg is a De Groote muscle") };
    assert_eq!(u.tendon_compliance(), TendonCompliance::Rigid);
    let by_hand = MusculotendonUnit::de_groote(mg.de_groote().unwrap())
        .unwrap()
        .with_tendon_compliance(TendonCompliance::Rigid);
    assert_eq!(u, &by_hand);
    let l: Vec<f64> = (0..100).map(|i| 0.39 + 0.01 * (i as f64 * 0.05).sin()).collect();
    let e = vec![0.3; 100];
    let out = unit.simulate(&MusculotendonTrial::new(&l, &e, 1e-3, 0.3), &FixedStep::default()).unwrap();
    assert!(out.tendon_length.iter().all(|&t| (t - 0.34).abs() < 1e-15));

    // `ignore_activation_dynamics`: De Groote's activation is the excitation; Millard's the
    // excitation clamped at 0.01 (OpenSim 4.6 then ignores the file's minimum_activation,
    // 0.02 for lg: its getActivation gives 0.01 at a control of 0); OpenSim's Thelen muscle
    // refuses it, so does the crate.
    let direct = leg().replace(
        "<min_control>",
        "<ignore_activation_dynamics>true</ignore_activation_dynamics><min_control>",
    );
    let model = io::osim::parse_osim("direct.osim", &direct).unwrap();
    let u: Vec<f64> = (0..100).map(|i| if i < 50 { 0.0 } else { 0.8 }).collect();
    let mg = model.muscle("mg").unwrap().unit().unwrap();
    let OpenSimClass::DeGroote(inner) = mg.class() else { panic!() };
    assert_eq!(inner.activation_mode(), ActivationMode::FollowsExcitation);
    let out = mg.simulate(&MusculotendonTrial::new(&l, &u, 1e-3, 0.5), &FixedStep::default()).unwrap();
    assert_eq!(out.activation, u);
    let lg = model.muscle("lg").unwrap().unit().unwrap();
    let out = lg.simulate(&MusculotendonTrial::new(&l, &u, 1e-3, 0.5), &FixedStep::default()).unwrap();
    assert_eq!(out.activation[10], 0.01); // OpenSim's, not lg's minimum_activation 0.02
    assert_eq!(out.activation[60], 0.8);
    let e = model.muscle("sol").unwrap().unit().unwrap_err();
    match &e {
        Error::Unsupported { file, item, fault: UnsupportedFault::Property { property, .. } } => {
            assert_eq!((file.as_str(), &**property), ("direct.osim", "ignore_activation_dynamics"));
            assert!(item.contains("`sol`"), "{e}");
        }
        other => panic!("{other}"),
    }
    // The explicit forms have activation as a state: they say so.
    let adaptive = inner.simulate_adaptive(&MusculotendonTrial::new(&l, &u, 1e-3, 0.5), &Default::default());
    assert!(matches!(adaptive, Err(Error::InvalidInput { name: "activation_mode", .. })), "{adaptive:?}");

    // A muscle switched off (`appliesForce` false) is left out of the model's units, as OpenSim leaves it out of its forces.
    let off = leg().replace(
        "<min_control>0.01</min_control>",
        "<appliesForce>false</appliesForce><min_control>0.01</min_control>",
    );
    let model = io::osim::parse_osim("off.osim", &off).unwrap();
    let names: Vec<String> = model.units().unwrap().into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["mg", "lg", "ta"]);
}

#[test]
fn a_property_the_crate_does_not_know_is_named() {
    for (class_text, property) in [
        ("<KshapeActive>0.5</KshapeActive>", "Kshape_active"),
        ("<minimum_activation>0.02</minimum_activation>", "tendon_model"),
    ] {
        let odd = leg().replace(class_text, &format!("{class_text}<{property}>3</{property}>"));
        let model = io::osim::parse_osim("odd.osim", &odd).unwrap();
        let errors: Vec<Error> = model.muscles.iter().filter_map(|m| m.unit().err()).collect();
        assert_eq!(errors.len(), 1, "{errors:?}");
        match &errors[0] {
            Error::Unsupported { fault: UnsupportedFault::Property { property: p, value, .. }, .. } => {
                assert_eq!((&**p, &**value), (property, "3"));
            }
            other => panic!("{other}"),
        }
        assert!(model.units().is_err());
    }
    // A rigid-tendon curve of a Function class the crate does not evaluate is named too;
    // a PiecewiseLinearFunction is read.
    let curve = |function: &str| {
        leg().replace(
            "<pennation_angle_at_optimal>0.10000000000000001</pennation_angle_at_optimal>",
            &format!("<pennation_angle_at_optimal>0.1</pennation_angle_at_optimal><force_velocity_curve>{function}</force_velocity_curve>"),
        )
    };
    let model =
        io::osim::parse_osim("gcv.osim", &curve("<GCVSpline><x>0 1</x><y>0 1</y></GCVSpline>")).unwrap();
    let e = model.muscle("ta").unwrap().unit().unwrap_err();
    assert!(e.to_string().contains("force_velocity_curve") && e.to_string().contains("GCVSpline"), "{e}");
    let linear = curve("<PiecewiseLinearFunction><x>-1 0 1</x><y>0 1 1.5</y></PiecewiseLinearFunction>");
    let model = io::osim::parse_osim("linear.osim", &linear).unwrap();
    let p = model.muscle("ta").unwrap().rigid_tendon().unwrap().clone();
    assert_relative_eq!(p.force_velocity_curve.value(0.5), 1.25, epsilon = 1e-15);
    let falling = curve("<SimmSpline><x>0 1 1</x><y>0 1 2</y></SimmSpline>");
    let e = io::osim::parse_osim("falling.osim", &falling).unwrap_err();
    assert!(matches!(e, Error::Format { line: Some(_), .. }), "{e}");
}

#[test]
fn a_fibre_shorter_than_opensims_clamp_is_held_there_as_opensim_holds_it() {
    // OpenSim clamps a Millard fibre at max(min_norm_active_fiber_length l_opt, h / sin β_max)
    // and a Thelen fibre at h / sin β_max; so do the units built from an .osim. (Issue #32: the
    // crate's fibre went below, giving a force OpenSim does not.)
    let model = io::read_osim(data("leg.osim")).unwrap();
    let lg = model.muscle("lg").unwrap().unit().unwrap();
    assert_relative_eq!(lg.minimum_fiber_length(), 0.45 * 0.065, max_relative = 1e-15);
    let sol = model.muscle("sol").unwrap().unit().unwrap();
    assert_relative_eq!(
        sol.minimum_fiber_length(),
        0.04 * 0.4f64.sin() / 0.99f64.sqrt(),
        max_relative = 1e-12
    );
    // A Thelen muscle whose maximum pennation is 0.45 rad clamps at 0.04 sin 0.4 / sin 0.45 m = 0.895 l_opt,
    // above the soleus's fibre at the committed motion's first frame: held there, at rest,
    // without force, the tendon taking the rest of the MTU length.
    let clamped = leg().replace(
        "<KshapeActive>0.5</KshapeActive>",
        "<KshapeActive>0.5</KshapeActive><maximum_pennation_angle>0.45</maximum_pennation_angle>",
    );
    let model = io::osim::parse_osim("clamped.osim", &clamped).unwrap();
    let sol = model.muscle("sol").unwrap().unit().unwrap();
    let minimum = 0.04 * 0.4f64.sin() / 0.45f64.sin();
    assert_relative_eq!(sol.minimum_fiber_length(), minimum, max_relative = 1e-15);
    let l = vec![0.3357; 100];
    let e = vec![0.3; 100];
    let out = sol.simulate(&MusculotendonTrial::new(&l, &e, 1e-3, 0.3), &FixedStep::default()).unwrap();
    let OpenSimClass::Thelen(unit) = sol.class() else { panic!("sol is a Thelen muscle") };
    use musculotendon::Tendon;
    for k in [0, 50, 99] {
        assert_eq!((out.fiber_length[k], out.fiber_velocity[k], out.fiber_force[k]), (minimum, 0.0, 0.0));
        let along = minimum * (1.0 - (0.04 * 0.4f64.sin() / minimum).powi(2)).sqrt();
        assert_relative_eq!(out.length_along_tendon[k], along, max_relative = 1e-12);
        assert_relative_eq!(out.tendon_force[k], unit.tendon().force(0.3357 - along), max_relative = 1e-12);
    }
    // The explicit forms do not clamp, and say so.
    let p = musculotendon::musculotendon::DeGrooteParameters::new(1000.0, 0.1, 0.2);
    let de_groote = MusculotendonUnit::de_groote(&p).unwrap().with_minimum_fiber_length(Some(0.05));
    let e = de_groote
        .simulate_adaptive(&MusculotendonTrial::new(&l, &[0.3; 100], 1e-3, 0.3), &Default::default());
    assert!(matches!(e, Err(Error::InvalidInput { name: "minimum_fiber_length", .. })), "{e:?}");
}

#[test]
fn the_per_class_constructors_take_the_flags_too() {
    let p = musculotendon::musculotendon::Thelen2003Parameters::new(1000.0, 0.1, 0.2);
    let flags = OpenSimFlags { ignore_tendon_compliance: true, ..Default::default() };
    assert!(matches!(OpenSimUnit::thelen2003(&p, flags), Err(Error::Unsupported { .. })));
    let unit = OpenSimUnit::<f32>::de_groote(
        &musculotendon::musculotendon::DeGrooteParameters::new(1000.0, 0.1, 0.2),
        flags,
    )
    .unwrap();
    assert_eq!(unit.class_name(), "DeGrooteFregly2016Muscle");
    let l = vec![0.3f32; 10];
    let u = vec![0.5f32; 10];
    let out = unit.simulate(&MusculotendonTrial::new(&l, &u, 1e-3, 0.5), &FixedStep::default()).unwrap();
    assert!(out.tendon_length.iter().all(|&t| t == 0.2));
}

#[test]
fn an_excitation_above_one_is_refused_unless_clamped_out_loud() {
    let model = io::read_osim(data("leg.osim")).unwrap();
    let unit = model.muscle("mg").unwrap().unit().unwrap();
    let l = vec![0.39; 50];
    // EMG normalised to a maximum voluntary contraction: above 1 in places.
    let u: Vec<f64> = (0..50).map(|i| 0.6 + 0.6 * (i as f64 * 0.3).sin()).collect();
    let e = unit.simulate(&MusculotendonTrial::new(&l, &u, 1e-3, 0.6), &FixedStep::default()).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { series: "excitation", index: 3, .. }), "{e}");
    let clamped = musculotendon::musculotendon::clamp_excitation(&u).unwrap();
    let above = u.iter().filter(|&&x| x > 1.0).count();
    assert_eq!((clamped.above, clamped.below, clamped.first), (above, 0, Some(3)));
    assert_relative_eq!(clamped.furthest, u.iter().cloned().fold(0.0, f64::max), max_relative = 1e-15);
    let out =
        unit.simulate(&MusculotendonTrial::new(&l, &clamped.excitation, 1e-3, 0.6), &FixedStep::default());
    assert!(out.is_ok());
    assert!(musculotendon::musculotendon::clamp_excitation(&[0.1, f64::NAN]).is_err());
}

#[test]
fn a_table_of_uneven_times_becomes_a_trial_by_resampling_said_out_loud() {
    // OpenSim's forward simulations write the integrator's own times; to_trial refuses them,
    // resample makes them uniform through OpenSim's SimmSpline and reports what it did.
    let f = |t: f64| 0.3 + 0.01 * t - 0.02 * t * t + 0.005 * t * t * t; // a cubic: SimmSpline reproduces it
    let times = [0.0, 0.0071, 0.013, 0.0205, 0.031, 0.0402, 0.0496, 0.0612, 0.07, 0.081, 0.09, 0.1];
    let mut table = io::Table::new(vec!["mtu".into()], vec!["m".into()]).unwrap();
    for &t in &times {
        table.push_row(t, &[f(t)]).unwrap();
    }
    assert!(table.to_trial(1e-6).is_err());
    let (trial, report) = table.resample(1000.0).unwrap();
    assert_eq!((report.rows, report.samples, report.rate), (12, 101, 1000.0));
    assert_relative_eq!(report.smallest_interval, 0.0059, max_relative = 1e-9);
    assert_relative_eq!(report.largest_interval, 0.0116, max_relative = 1e-9);
    let mtu = trial.channel("mtu").unwrap();
    for (k, &v) in mtu.iter().enumerate() {
        assert_relative_eq!(v, f(k as f64 * 1e-3), epsilon = 1e-14);
    }
    assert_eq!(trial.sample_interval(), 1e-3);
    // A rate that would make far more samples than the table has rows is refused before allocating.
    assert!(matches!(table.resample(1e12), Err(Error::InvalidInput { name: "rate", .. })));
    assert!(table.resample(f64::NAN).is_err());
    // Rows closer than OpenSim's SimmSpline resolves (a repeated frame) are refused, naming the gap.
    let mut repeated = io::Table::new(vec!["mtu".into()], vec!["m".into()]).unwrap();
    for &t in &[0.0, 0.01, 0.01 + 1e-9, 0.02] {
        repeated.push_row(t, &[0.3]).unwrap();
    }
    assert!(matches!(repeated.resample(100.0), Err(Error::InvalidInput { name: "time", .. })));
}

#[test]
fn a_de_groote_units_details_are_opensims_getters() {
    use musculotendon::musculotendon::{DeGrooteParameters, UnitState};
    let unit = MusculotendonUnit::de_groote(&DeGrooteParameters {
        pennation_angle_at_optimal: 0.2,
        ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
    })
    .unwrap();
    let opensim = reference("opensim_degroote_getters.csv");
    let c = |label: &str, i: usize| opensim.column(label).unwrap()[i];
    for i in 0..opensim.len() {
        let state = UnitState {
            activation: c("activation", i),
            fiber_length: c("fiber_length", i),
            fiber_velocity: c("fiber_velocity", i),
            pennation: c("pennation", i),
            length_along_tendon: c("fiber_length", i) * c("pennation", i).cos(),
            tendon_length: c("tendon_length", i),
            tendon_force: c("tendon_force", i),
            normalized_fiber_force: f64::NAN,
            evaluations: 0,
            residual: 0.0,
        };
        let d = unit.details_at(&state);
        assert_relative_eq!(d.normalized_fiber_length, c("normalized_fiber_length", i), max_relative = 1e-14);
        // OpenSim's normalised velocity is also over max_contraction_velocity (10 l_opt/s).
        assert_relative_eq!(
            d.normalized_fiber_velocity / 10.0,
            c("normalized_fiber_velocity", i),
            epsilon = 1e-14,
            max_relative = 1e-12
        );
        let p = d.parts.expect("De Groote's fibre splits its force");
        assert_relative_eq!(
            p.active_force_length_multiplier,
            c("active_force_length_multiplier", i),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            p.force_velocity_multiplier,
            c("force_velocity_multiplier", i),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            p.passive_force_multiplier,
            c("passive_force_multiplier", i),
            epsilon = 1e-14,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            1000.0 * p.active(),
            c("active_fiber_force", i),
            epsilon = 1e-10,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            1000.0 * p.passive(),
            c("passive_fiber_force", i),
            epsilon = 1e-10,
            max_relative = 1e-12
        );
        // Stiffnesses: the fibre's by central differences (about 1e-9 relative), the tendon's closed.
        let k = |ours: f64, label: &str| {
            assert_relative_eq!(ours, c(label, i), epsilon = 1e-3, max_relative = 1e-7);
        };
        k(d.fiber_stiffness, "fiber_stiffness");
        k(d.fiber_stiffness_along_tendon, "fiber_stiffness_along_tendon");
        k(d.muscle_stiffness, "muscle_stiffness");
        assert_relative_eq!(d.tendon_stiffness, c("tendon_stiffness", i), max_relative = 1e-12);
        let fiber = d.fiber_potential_energy.expect("De Groote's passive curve integrates");
        let tendon = d.tendon_potential_energy.expect("De Groote's tendon integrates");
        assert_relative_eq!(fiber, c("fiber_potential_energy", i), epsilon = 1e-12, max_relative = 1e-9);
        assert_relative_eq!(tendon, c("tendon_potential_energy", i), epsilon = 1e-12, max_relative = 1e-9);
        assert_relative_eq!(
            fiber + tendon,
            c("muscle_potential_energy", i),
            epsilon = 1e-12,
            max_relative = 1e-9
        );
    }
    // Over a trial: one entry per sample, the parts' sum the fibre force.
    let l: Vec<f64> = (0..200).map(|i| 0.3 + 0.01 * (i as f64 * 0.05).sin()).collect();
    let e = vec![0.4; 200];
    let out = unit.simulate(&MusculotendonTrial::new(&l, &e, 1e-3, 0.4), &FixedStep::default()).unwrap();
    let details = unit.details(&out).unwrap();
    assert_eq!(details.muscle_potential_energy.len(), 200);
    for k in 0..200 {
        assert_relative_eq!(
            details.active_fiber_force[k] + details.passive_fiber_force[k],
            out.fiber_force[k],
            max_relative = 1e-12
        );
    }
    // The Thelen and Millard fibres split theirs; their curves have no closed-form energy (empty).
    let model = io::read_osim(data("leg.osim")).unwrap();
    let sol = model.muscle("sol").unwrap().unit().unwrap();
    let out = sol
        .simulate(&MusculotendonTrial::new(&[0.3357; 20], &[0.3; 20], 1e-3, 0.3), &FixedStep::default())
        .unwrap();
    let details = sol.details(&out).unwrap();
    assert_eq!((details.active_force_length_multiplier.len(), details.fiber_potential_energy.len()), (20, 0));
}

#[test]
fn messages_spell_opensims_names_as_the_api_does() {
    // Issue #32: the keyword `optimal_fiber_length` was reported as `optimal_fibre_length`.
    use musculotendon::musculotendon::DeGrooteParameters;
    let e = OpenSimUnit::de_groote(&DeGrooteParameters::new(1000.0, -0.1, 0.2), OpenSimFlags::default())
        .unwrap_err();
    assert!(e.to_string().contains("`optimal_fiber_length`"), "{e}");
    let p = musculotendon::musculotendon::Thelen2003Parameters {
        af: -1.0,
        ..musculotendon::musculotendon::Thelen2003Parameters::new(1000.0, 0.1, 0.2)
    };
    let e = OpenSimUnit::thelen2003(&p, OpenSimFlags::default()).unwrap_err();
    assert!(e.to_string().contains("`Af`"), "{e}");
}

#[test]
fn opensim_models_gait_and_arm_models_build_every_unit() {
    // Models OpenSim distributes (tests/data/opensim-models/README.md; not in the crates.io package).
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/opensim-models");
    if !dir.exists() {
        eprintln!("tests/data/opensim-models is not in this checkout: skipped");
        return;
    }
    for (file, muscles, class) in [
        ("gait10dof18musc.osim", 18, "Millard2012EquilibriumMuscle"),
        ("arm26.osim", 6, "Thelen2003Muscle"),
        ("Tug_of_War_Millard.osim", 2, "Millard2012EquilibriumMuscle"),
    ] {
        let model = io::read_osim(dir.join(file)).unwrap();
        let units = model.units().unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(units.len(), muscles, "{file}");
        assert!(units.iter().all(|(_, u)| u.class_name() == class), "{file}");
        // Each muscle at its slack-length-plus-optimal MTU length, half active, gives a finite force.
        for (name, unit) in &units {
            let p = model.muscle(name).unwrap();
            let (l_s, l_opt) = match p.class.as_str() {
                "Millard2012EquilibriumMuscle" => {
                    let m = p.millard().unwrap();
                    (m.tendon_slack_length, m.optimal_fiber_length)
                }
                _ => {
                    let m = p.thelen().unwrap();
                    (m.tendon_slack_length, m.optimal_fiber_length)
                }
            };
            let l = vec![l_s + l_opt; 20];
            let out =
                unit.simulate(&MusculotendonTrial::new(&l, &[0.5; 20], 1e-3, 0.5), &FixedStep::default());
            let out = out.unwrap_or_else(|e| panic!("{file}, {name}: {e}"));
            assert!(out.tendon_force.iter().all(|f| f.is_finite() && *f > 0.0), "{file}, {name}");
        }
    }
}

#[test]
fn a_fibre_at_opensims_clamp_follows_opensims_forward_simulation() {
    use musculotendon::musculotendon::{Millard2012Parameters, Thelen2003Parameters};
    // OpenSim 4.6's Thelen (0) and Millard (1) muscles, β_opt 0.5 rad and maximum pennation
    // 0.6 rad, driven so that their fibre spends about 44 % of the second at the clamp.
    let opensim = reference("opensim_clamped_forward.csv");
    let column = |label: &str| opensim.column(label).unwrap();
    let least = 0.1 * 0.5f64.sin() / 0.6f64.sin();
    for kind in [0.0, 1.0] {
        let rows: Vec<usize> = (0..opensim.len()).filter(|&i| column("muscle")[i] == kind).collect();
        let unit = if kind == 0.0 {
            let p = Thelen2003Parameters {
                pennation_angle_at_optimal: 0.5,
                maximum_pennation_angle: 0.6,
                ..Thelen2003Parameters::new(1000.0, 0.1, 0.2)
            };
            OpenSimUnit::thelen2003(&p, OpenSimFlags::default()).unwrap()
        } else {
            let p = Millard2012Parameters {
                pennation_angle_at_optimal: 0.5,
                maximum_pennation_angle: 0.6,
                ..Millard2012Parameters::new(1000.0, 0.1, 0.2)
            };
            OpenSimUnit::millard2012(&p, OpenSimFlags::default()).unwrap()
        };
        assert_relative_eq!(unit.minimum_fiber_length(), least, max_relative = 1e-15);
        for refine in [1usize, 4] {
            let n = (rows.len() - 1) * refine + 1;
            let dt = 1e-3 / refine as f64;
            let mtu: Vec<f64> =
                (0..n).map(|k| 0.28 + 0.03 * (4.0 * std::f64::consts::PI * k as f64 * dt).sin()).collect();
            let u = vec![0.6; mtu.len()];
            let out =
                unit.simulate(&MusculotendonTrial::new(&mtu, &u, dt, 0.6), &FixedStep::default()).unwrap();
            let (mut force, mut clamped_both, mut clamped_one) = (0.0f64, 0, 0);
            for (k, &i) in rows.iter().enumerate() {
                let k = k * refine;
                force = force.max((out.tendon_force[k] - column("tendon_force")[i]).abs() / 1000.0);
                let ours = out.fiber_length[k] <= least;
                let theirs = column("fiber_length")[i] <= least + 1e-12;
                if ours && theirs {
                    clamped_both += 1;
                } else if ours != theirs {
                    clamped_one += 1;
                }
            }
            println!(
                "muscle {kind} refine {refine}: worst tendon force {force:e} F_max, clamped in both {clamped_both}, in one {clamped_one}"
            );
            // Clamped at the same samples as OpenSim (measured 440 and 436 of 1001); the force
            // within 4.7e-3 F_max at 1 kHz (measured: the steps that leave the clamp), and
            // converging to OpenSim's as the step is refined (3.3e-4 at 4 kHz).
            assert_eq!(clamped_one, 0, "muscle {kind}");
            assert!(clamped_both > 400, "muscle {kind}: {clamped_both}");
            assert!(force < if refine == 1 { 6e-3 } else { 5e-4 }, "muscle {kind} at {refine}: {force}");
        }
    }
}
