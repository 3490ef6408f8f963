//! The `serde` feature: models, parameters and results stored as JSON and
//! TOML and read back equal (and computing the same); a stored model that is
//! out of range is an error carrying the crate's message, never a component
//! that breaks its invariants.
#![cfg(feature = "serde")]

use approx::assert_relative_eq;
use musculotendon::geometry::{ConstantVolume, InitialState};
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, TwoElementMuscle};
use musculotendon::musculotendon::{
    DeGrooteParameters, DeGrooteUnit, EquilibriumVelocity, FixedStep, Millard2012Parameters, Millard2012Unit,
    MusculotendonTrial, MusculotendonUnit, Start, Thelen2003Parameters, Thelen2003Unit, ThesisPennation,
};
use musculotendon::roots::SolverSettings;
use musculotendon::thesis::TABLE_3_1;
use musculotendon::validation::Comparison;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// (serde_json with its `float_roundtrip` feature reads every f64 back exactly.)
fn json_round_trip<V: Serialize + DeserializeOwned>(value: &V) -> V {
    let text = serde_json::to_string_pretty(value).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn toml_round_trip<V: Serialize + DeserializeOwned>(value: &V) -> V {
    let text = toml::to_string(value).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn opensim_units_round_trip_and_compute_the_same() {
    let settings = SolverSettings::default();
    let thelen = MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(3500.0, 0.04, 0.3)).unwrap();
    let millard = MusculotendonUnit::millard2012(&Millard2012Parameters::new(700.0, 0.065, 0.33)).unwrap();
    let de_groote = MusculotendonUnit::de_groote(&DeGrooteParameters::new(1500.0, 0.055, 0.34)).unwrap();
    let back: Thelen2003Unit<f64> = json_round_trip(&thelen);
    assert_eq!(back, thelen);
    let back: Thelen2003Unit<f64> = toml_round_trip(&thelen);
    assert_eq!(back, thelen);
    let back: Millard2012Unit<f64> = json_round_trip(&millard);
    assert_eq!(back, millard);
    let back: DeGrooteUnit<f64> = toml_round_trip(&de_groote);
    assert_eq!(back, de_groote);
    let state = back.equilibrium(0.4, 0.5, EquilibriumVelocity::Fiber(0.0), &settings).unwrap();
    let original = de_groote.equilibrium(0.4, 0.5, EquilibriumVelocity::Fiber(0.0), &settings).unwrap();
    assert_eq!(state.tendon_force, original.tendon_force);
    // The parameter sets themselves, as a user stores a model definition.
    let p = Millard2012Parameters::new(700.0f64, 0.065, 0.33);
    assert_eq!(toml_round_trip(&p), p);
    // A model's units as read from its .osim, every class (the rigid-tendon muscle's
    // curves are stored as their knots and rebuilt through OpenSimFunction's constructor).
    #[cfg(feature = "io")]
    {
        let model =
            musculotendon::io::read_osim(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/leg.osim"))
                .unwrap();
        for (name, unit) in model.units().unwrap() {
            let back: musculotendon::musculotendon::OpenSimUnit<f64> = json_round_trip(&unit);
            assert_eq!(back, unit, "{name}");
        }
        let bad = r#"{"kind":"SimmSpline","x":[0.0,0.0],"y":[1.0,1.0]}"#;
        let e = serde_json::from_str::<musculotendon::opensim::OpenSimFunction<f64>>(bad).unwrap_err();
        assert!(e.to_string().contains("increasing"), "{e}");
    }
}

#[test]
fn thesis_models_round_trip_in_f64_and_f32() {
    let parameters = MuscleParameters::from_fascicle_slack_length(1179.0, 0.055).unwrap();
    let one = OneElementMuscle::thesis(parameters);
    assert_eq!(json_round_trip(&one), one);
    let two = TwoElementMuscle::thesis(parameters);
    assert_eq!(toml_round_trip(&two), two);
    let one_f32 =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0f32, 0.055).unwrap());
    assert_eq!(json_round_trip(&one_f32), one_f32);

    // The thesis's unit with its 3D geometry: the reference state is stored
    // as fibre length, pennation and belly length, and rebuilt to rounding.
    let reference = InitialState::new(0.055, 0.35, 0.25).unwrap();
    let pennation = ThesisPennation::constant_volume(&ConstantVolume::new(0.06, 0.3).unwrap(), &reference);
    let unit = MusculotendonUnit::thesis_medial_gastrocnemius(&TABLE_3_1[0], 0.055, pennation).unwrap();
    let back: musculotendon::musculotendon::ThesisUnit<f64, ThesisPennation<f64>> = json_round_trip(&unit);
    let settings = SolverSettings::default();
    let a = unit.equilibrium(0.45, 0.3, EquilibriumVelocity::Fiber(0.0), &settings).unwrap();
    let b = back.equilibrium(0.45, 0.3, EquilibriumVelocity::Fiber(0.0), &settings).unwrap();
    assert_relative_eq!(a.tendon_force, b.tendon_force, max_relative = 1e-12);
    assert_relative_eq!(a.fiber_length, b.fiber_length, max_relative = 1e-12);
}

#[test]
fn out_of_range_models_are_errors_with_the_crates_message() {
    let e = serde_json::from_str::<MuscleParameters<f64>>(
        r#"{"max_isometric_force": -5.0, "normalizing_length": 0.05, "normalizing_length_kind": "FascicleSlack"}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("max_isometric_force"), "{e}");
    let e = serde_json::from_str::<MuscleParameters<f64>>(
        r#"{"max_isometric_force": 5.0, "normalising_length": 0.05}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown field"), "{e}");
    let unit = MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(3500.0, 0.04, 0.3)).unwrap();
    let text = serde_json::to_string(&unit).unwrap().replace("\"af\":0.25", "\"af\":-1.0");
    let e = serde_json::from_str::<Thelen2003Unit<f64>>(&text).unwrap_err();
    assert!(e.to_string().contains("`Af`"), "{e}");
    let e = serde_json::from_str::<SolverSettings<f64>>(
        r#"{"tolerance": 1e-10, "residual_tolerance": 1e-10, "max_iterations": 0, "max_bracket_steps": 10}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("max_iterations"), "{e}");
}

#[test]
fn results_round_trip() {
    let unit = MusculotendonUnit::de_groote(&DeGrooteParameters::new(1500.0, 0.055, 0.34)).unwrap();
    let n = 50;
    let mtu: Vec<f64> = (0..n).map(|i| 0.39 + 0.01 * (i as f64 * 0.2).sin()).collect();
    let excitation = vec![0.4; n];
    let out = unit
        .simulate(
            &MusculotendonTrial {
                mtu_length: &mtu,
                excitation: &excitation,
                sample_interval: 0.01,
                start: Start::Equilibrium { activation: 0.4 },
            },
            &FixedStep::default(),
        )
        .unwrap();
    let back = json_round_trip(&out);
    assert_eq!(back.tendon_force, out.tendon_force);
    assert_eq!(back.fiber_length, out.fiber_length);
    assert_eq!(back.evaluations, out.evaluations);
    let score = Comparison::new(&out.tendon_force, &mtu, 1500.0).unwrap();
    assert_eq!(json_round_trip(&score), score);
    assert_eq!(toml_round_trip(&FixedStep::<f64>::default()), FixedStep::default());
}

#[cfg(feature = "io")]
#[test]
fn lab_data_round_trips() {
    use musculotendon::io;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/");
    let model = io::read_osim(format!("{dir}leg.osim")).unwrap();
    assert_eq!(json_round_trip(&model), model);
    let analysis = io::MuscleAnalysis::read(dir, "leg").unwrap();
    assert_eq!(json_round_trip(&analysis), analysis);
    let trial = analysis.lengths.to_trial(1e-6).unwrap();
    assert_eq!(toml_round_trip(&trial), trial);
    // A stored trial whose channel is shorter than its time base is an error.
    let mut value = serde_json::to_value(&trial).unwrap();
    value["samples"] = serde_json::json!(5);
    let e = serde_json::from_value::<musculotendon::lab::LabTrial<f64>>(value).unwrap_err();
    assert!(e.to_string().contains("samples"), "{e}");
    let mut value: serde_json::Value = serde_json::to_value(&analysis.lengths).unwrap();
    value["units"] = serde_json::json!(["m"]);
    assert!(serde_json::from_value::<io::Table>(value).is_err());
}
