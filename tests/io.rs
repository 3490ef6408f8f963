//! The lab-file readers and writers (`musculotendon::io`) against files the
//! real tools wrote (OpenSim 4.6, ezc3d 1.7.2; tests/data/generate_io_files.py)
//! and against what those tools read back from files the crate wrote.
//!
//! The crate's writers are checked against committed golden files
//! (`written_by_crate.*`), which the generator script hands to OpenSim and
//! ezc3d; run with `MUSCULOTENDON_BLESS=1` to rewrite the golden files after a
//! deliberate change of the writers, then rerun the script.
#![cfg(feature = "io")]

use approx::assert_relative_eq;
use musculotendon::io::osim::CoordinateKind;
use musculotendon::io::{self, Angles, CsvOptions, Gaps, Markers, MuscleAnalysis, Table};
use musculotendon::lab::LabTrial;
use musculotendon::musculotendon::MusculotendonUnit;
use musculotendon::{Error, FormatFault, IoFault, TimeFault, UnsupportedFault};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/io").join(name)
}

/// The rows of a CSV the generator wrote (`#` lines skipped, header dropped).
fn reference_rows(name: &str) -> Vec<Vec<f64>> {
    let table = io::read_csv(
        data(name),
        &CsvOptions { time: io::TimeBase::Rate { rate: 1.0, start: 0.0 }, ..Default::default() },
    )
    .unwrap();
    (0..table.len()).map(|i| table.columns().iter().map(|c| c[i]).collect()).collect()
}

#[test]
fn a_mot_in_degrees_reads_its_angles_in_radians_by_the_models_coordinates() {
    let model = io::read_osim(data("leg.osim")).unwrap();
    let motion = io::read_sto(data("motion.mot"), Angles::Model(&model)).unwrap();
    assert!(motion.in_degrees);
    assert_eq!(motion.name, None); // an OpenSim 4 header
    let table = &motion.table;
    assert_eq!(table.len(), 101);
    for (i, &t) in table.time().iter().enumerate() {
        let phase = 2.0 * std::f64::consts::PI * t;
        // The generator's motion (tests/data/generate_io_files.py), in degrees there.
        assert_relative_eq!(
            table.column("knee_angle").unwrap()[i],
            (-20.0 + 15.0 * phase.sin()).to_radians(),
            max_relative = 1e-13
        );
        assert_relative_eq!(
            table.column("ankle_angle").unwrap()[i],
            (10.0 * (phase + 0.5).sin()).to_radians(),
            epsilon = 1e-14
        );
        assert_relative_eq!(table.column("slide_tx").unwrap()[i], 0.01 * t, epsilon = 1e-15);
    }
    assert_eq!(table.unit("knee_angle").unwrap(), "rad");
    assert_eq!(table.unit("slide_tx").unwrap(), "");
    let trial = table.to_trial(1e-6).unwrap();
    assert_relative_eq!(trial.sampling_rate(), 100.0, max_relative = 1e-12);

    // Naming the columns does the same; a column the file lacks is named in the error.
    let named = io::read_sto(data("motion.mot"), Angles::Columns(&["knee_angle", "ankle_angle"])).unwrap();
    assert_eq!(named.table.columns(), table.columns());
    let missing = io::read_sto(data("motion.mot"), Angles::Columns(&["hip_angle"])).unwrap_err();
    assert!(matches!(missing, Error::Channel { ref channel, .. } if channel == "hip_angle"), "{missing}");
}

/// Issue #32's trap: a file in degrees whose columns the reader cannot all
/// classify is refused, naming them; it used to return them in degrees.
#[test]
fn a_file_in_degrees_is_refused_where_nothing_says_which_columns_are_angles() {
    let model = io::read_osim(data("leg.osim")).unwrap();
    let text = "inDegrees=yes\nendheader\ntime\tankle_coord_0\tknee_angle\tpedal\n0\t10\t20\t5\n";
    // A column named as no coordinate (`ankle_coord_0`, `pedal` against leg.osim).
    let e = io::sto::parse_sto("ik.mot", text, Angles::Model(&model)).unwrap_err();
    match &e {
        Error::Unsupported { fault: UnsupportedFault::AnglesUnclassified { columns }, .. } => {
            assert_eq!(columns.iter().map(|c| &**c).collect::<Vec<_>>(), ["ankle_coord_0", "pedal"]);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("ankle_coord_0, pedal"), "{e}");
    // Angles::None says no column is an angle, which a file in degrees contradicts.
    let e = io::sto::parse_sto("ik.mot", text, Angles::None).unwrap_err();
    assert!(
        matches!(e, Error::Unsupported { fault: UnsupportedFault::AnglesUnclassified { .. }, .. }),
        "{e}"
    );
    // Naming the angle columns converts exactly those; `Columns(&[])` reads the file as it is.
    let named =
        io::sto::parse_sto("ik.mot", text, Angles::Columns(&["ankle_coord_0", "knee_angle"])).unwrap();
    assert_relative_eq!(
        named.table.column("ankle_coord_0").unwrap()[0],
        10f64.to_radians(),
        max_relative = 1e-15
    );
    assert_relative_eq!(
        named.table.column("knee_angle").unwrap()[0],
        20f64.to_radians(),
        max_relative = 1e-15
    );
    assert_eq!(named.table.column("pedal").unwrap()[0], 5.0);
    let none = io::sto::parse_sto("ik.mot", text, Angles::Columns(&[])).unwrap();
    assert_eq!(none.table.column("knee_angle").unwrap()[0], 20.0);
    // The same file in radians needs no classification: the model marks what it knows.
    let radians = text.replace("inDegrees=yes", "inDegrees=no");
    let read = io::sto::parse_sto("ik.sto", &radians, Angles::Model(&model)).unwrap();
    assert_eq!(read.table.column("knee_angle").unwrap()[0], 20.0);
    assert_eq!(read.table.unit("knee_angle").unwrap(), "rad");
    assert_eq!(read.table.unit("pedal").unwrap(), "");
    // A states file's values and speeds are classified by their coordinate.
    let states = "inDegrees=yes\nendheader\ntime\t/jointset/knee/knee_angle/value\t/jointset/knee/knee_angle/speed\t/jointset/slide/slide_tx/value\n0\t90\t180\t0.5\n";
    let read = io::sto::parse_sto("states.sto", states, Angles::Coordinates(&model.coordinates)).unwrap();
    let t = &read.table;
    assert_relative_eq!(
        t.column("/jointset/knee/knee_angle/value").unwrap()[0],
        std::f64::consts::FRAC_PI_2,
        max_relative = 1e-15
    );
    assert_eq!(t.unit("/jointset/knee/knee_angle/speed").unwrap(), "rad/s");
    assert_relative_eq!(
        t.column("/jointset/knee/knee_angle/speed").unwrap()[0],
        std::f64::consts::PI,
        max_relative = 1e-15
    );
    assert_eq!(t.column("/jointset/slide/slide_tx/value").unwrap()[0], 0.5);
}

#[test]
fn the_osim_reader_maps_every_property_opensim_printed() {
    let model = io::read_osim(data("leg.osim")).unwrap();
    assert_eq!(model.name, "leg");
    let kinds: Vec<(&str, CoordinateKind)> =
        model.coordinates.iter().map(|c| (c.name.as_str(), c.kind)).collect();
    assert_eq!(
        kinds,
        [
            ("slide_tx", CoordinateKind::Translational),
            ("knee_angle", CoordinateKind::Rotational),
            ("ankle_angle", CoordinateKind::Rotational)
        ]
    );
    // The values set in the generator.
    let mg = model.muscle("mg").unwrap().de_groote().unwrap();
    assert_eq!(
        (
            mg.max_isometric_force,
            mg.optimal_fiber_length,
            mg.tendon_slack_length,
            mg.max_contraction_velocity
        ),
        (1500.0, 0.055, 0.34, 12.0)
    );
    assert_eq!(
        (
            mg.tendon_strain_at_one_norm_force,
            mg.passive_fiber_strain_at_one_norm_force,
            mg.active_force_width_scale
        ),
        (0.06, 0.7, 1.2)
    );
    assert_eq!(
        (mg.activation_time_constant, mg.deactivation_time_constant, mg.activation_dynamics_smoothing),
        (0.02, 0.07, 0.2)
    );
    assert_relative_eq!(mg.pennation_angle_at_optimal, 0.3, max_relative = 1e-15);

    let lg = model.muscle("lg").unwrap().millard().unwrap();
    assert_eq!(
        (lg.max_isometric_force, lg.optimal_fiber_length, lg.tendon_slack_length),
        (700.0, 0.065, 0.33)
    );
    assert_eq!((lg.fiber_damping, lg.max_contraction_velocity, lg.minimum_activation), (0.05, 11.0, 0.02));
    assert_eq!((lg.activation_time_constant, lg.deactivation_time_constant), (0.012, 0.045));
    let a = &lg.active_force_length;
    assert_eq!(
        (a.min_norm_active_fiber_length, a.transition_norm_fiber_length, a.max_norm_active_fiber_length),
        (0.45, 0.8, 1.7)
    );
    // OpenSim's damped Millard muscle sets its curve's minimum to 0 (printed so, whatever was set).
    assert_eq!((a.shallow_ascending_slope, a.minimum_value), (0.9, 0.0));
    assert_eq!(
        (lg.fiber_force_length.strain_at_zero_force, lg.fiber_force_length.strain_at_one_norm_force),
        (0.02, 0.65)
    );
    assert_eq!(
        (lg.force_velocity.concentric_curviness, lg.force_velocity.max_eccentric_velocity_force_multiplier),
        (0.5, 1.6)
    );
    assert_eq!(lg.tendon_force_length.strain_at_one_norm_force, 0.045);

    let sol = model.muscle("sol").unwrap().thelen().unwrap();
    assert_eq!(
        (sol.max_isometric_force, sol.optimal_fiber_length, sol.tendon_slack_length),
        (3500.0, 0.04, 0.3)
    );
    assert_eq!(
        (sol.fmax_tendon_strain, sol.fmax_muscle_strain, sol.kshape_active, sol.kshape_passive),
        (0.05, 0.5, 0.5, 4.0)
    );
    assert_eq!(
        (sol.af, sol.flen, sol.activation_time_constant, sol.deactivation_time_constant),
        (0.3, 1.5, 0.02, 0.06)
    );

    // Each builds the crate's unit.
    MusculotendonUnit::de_groote(mg).unwrap();
    MusculotendonUnit::millard2012(lg).unwrap();
    MusculotendonUnit::thelen2003(sol).unwrap();

    // The RigidTendonMuscle is read with OpenSim's default curves; asked for another class, the error says which it is.
    let ta = model.muscle("ta").unwrap();
    assert_eq!(ta.class, "RigidTendonMuscle");
    let p = ta.rigid_tendon().unwrap();
    assert_eq!((p.max_isometric_force, p.optimal_fiber_length, p.tendon_slack_length), (900.0, 0.09, 0.22));
    assert_eq!(p.active_force_length_curve.x().len(), 21);
    let e = ta.thelen().unwrap_err();
    match &e {
        Error::Unsupported { file, item, fault: UnsupportedFault::NotClass { class, wanted } } => {
            assert_eq!((&**class, &**wanted), ("RigidTendonMuscle", "Thelen2003Muscle"));
            assert!(
                file.ends_with("leg.osim") && item.contains("`ta`") && item.contains("RigidTendonMuscle"),
                "{e}"
            )
        }
        other => panic!("{other}"),
    }
    assert!(model.muscle("rf").unwrap_err().to_string().contains("mg, lg, sol, ta"));
}

#[test]
fn unsupported_properties_are_named() {
    let text = std::fs::read_to_string(data("leg.osim")).unwrap();
    let damped = text.replace(
        "<max_contraction_velocity>12</max_contraction_velocity>",
        "<max_contraction_velocity>12</max_contraction_velocity><fiber_damping>0.1</fiber_damping>",
    );
    let model = io::osim::parse_osim("damped.osim", &damped).unwrap();
    let e = model.muscle("mg").unwrap().de_groote().unwrap_err();
    assert!(
        matches!(&e, Error::Unsupported { fault: UnsupportedFault::Property { property, .. }, .. } if &**property == "fiber_damping"),
        "{e}"
    );
    assert!(e.to_string().contains("fiber_damping"), "{e}");
    // OpenSim prints an optional property without a value as an empty element (opensim-models'
    // Tug_of_War_Millard.osim): read as absent, as OpenSim reads it.
    let empty = text.replace(
        "<strain_at_one_norm_force>0.65000000000000002</strain_at_one_norm_force>",
        "<strain_at_one_norm_force>0.65000000000000002</strain_at_one_norm_force><stiffness_at_low_force></stiffness_at_low_force><stiffness_at_one_norm_force></stiffness_at_one_norm_force><curviness></curviness>",
    );
    let model = io::osim::parse_osim("empty.osim", &empty).unwrap();
    let lg = model.muscle("lg").unwrap().millard().unwrap();
    assert_eq!(lg.fiber_force_length.shape, None);
    assert_eq!(lg.fiber_force_length.strain_at_one_norm_force, 0.65);
    let bad = text.replace(
        "<max_isometric_force>3500</max_isometric_force>",
        "<max_isometric_force>lots</max_isometric_force>",
    );
    let e = io::osim::parse_osim("bad.osim", &bad).unwrap_err();
    assert!(
        matches!(&e, Error::Format { line: Some(_), fault: FormatFault::NotANumber { text, .. }, .. } if text == "lots"),
        "{e}"
    );
}

#[test]
fn muscle_analysis_moments_sum_as_opensims() {
    let analysis = MuscleAnalysis::read(data(""), "leg").unwrap();
    assert_eq!(
        analysis.moment_arms.iter().map(|(c, _)| c.as_str()).collect::<Vec<_>>(),
        ["ankle_angle", "knee_angle"]
    );
    let forces = io::read_sto(data("leg_MuscleAnalysis_TendonForce.sto"), Angles::None).unwrap().table;
    for coordinate in ["ankle_angle", "knee_angle"] {
        let opensim =
            io::read_sto(data(&format!("leg_MuscleAnalysis_Moment_{coordinate}.sto")), Angles::None)
                .unwrap()
                .table;
        let by_muscle: Vec<(&str, &[f64])> =
            forces.labels().iter().map(|m| (m.as_str(), forces.column(m).unwrap())).collect();
        let moment = analysis.joint_moment(coordinate, &by_muscle).unwrap();
        for (i, m) in moment.iter().enumerate() {
            let expected: f64 = opensim.columns().iter().map(|c| c[i]).sum();
            // The files print 8 decimals: moment arms to 5e-9 m, at forces up to 750 N.
            assert_relative_eq!(*m, expected, epsilon = 1e-5);
        }
        assert!(moment.iter().any(|m| m.abs() > 1.0));
    }
    let e = analysis.joint_moment("hip", &[]).unwrap_err();
    assert!(e.to_string().contains("ankle_angle, knee_angle"), "{e}");
    let short = [("mg", &[1.0][..])];
    assert!(matches!(analysis.joint_moment("ankle_angle", &short), Err(Error::Channel { .. })));
}

#[test]
fn trc_markers_read_in_metres_with_their_gaps() {
    let markers = io::read_trc(data("markers.trc")).unwrap();
    assert_eq!(markers.frames(), 11);
    assert_eq!(markers.rate, 100.0);
    for i in 0..11 {
        let heel = markers.marker("HEEL").unwrap()[i];
        let expected = [100.0 + 10.0 * i as f64, 50.0, 20.0 - i as f64].map(|mm| mm * 1e-3);
        for a in 0..3 {
            assert_relative_eq!(heel[a], expected[a], max_relative = 1e-15);
        }
    }
    assert!(markers.marker("TOE").unwrap()[5].iter().all(|v| v.is_nan()));
    let e = markers.to_trial(Gaps::Reject).unwrap_err();
    assert!(e.to_string().contains("TOE") && e.to_string().contains("frame 5"), "{e}");
    let filled = markers.to_trial(Gaps::Linear { max_frames: 1 }).unwrap();
    assert_relative_eq!(filled.channel("TOE.y").unwrap()[5], 0.060, max_relative = 1e-12);
    assert_eq!(filled.unit("TOE.y").unwrap(), "m");
}

#[test]
fn ezc3d_files_read_as_ezc3d_reads_them() {
    let c3d = io::read_c3d(data("float.c3d")).unwrap();
    assert_eq!(c3d.markers.labels, ["HEEL", "TOE"]);
    assert_eq!(c3d.markers.frames(), 20);
    for f in 0..20 {
        let t = f as f64 / 100.0;
        let heel = c3d.markers.marker("HEEL").unwrap()[f];
        // The generator's values, in mm there, stored as f32.
        assert_relative_eq!(heel[0], (100.0 + 10.0 * t) * 1e-3, max_relative = 1e-7);
        assert_relative_eq!(heel[2], 300.0 * t * 1e-3, epsilon = 1e-9);
    }
    let analog = c3d.analog.as_ref().unwrap();
    assert_eq!(analog.len(), 200);
    for s in 0..200 {
        let t = s as f64 / 1000.0;
        assert_relative_eq!(
            analog.channel("EMG_MG").unwrap()[s],
            (2.0 * std::f64::consts::PI * 50.0 * t).sin() * 1e-3,
            epsilon = 1e-10
        );
        // EMG_LG is written in mV: read in V.
        assert_relative_eq!(analog.channel("EMG_LG").unwrap()[s], t * 1e-3, epsilon = 1e-10);
    }
    assert_eq!(analog.unit("EMG_LG").unwrap(), "V");
    assert!(c3d.parameter("point", "rate").is_some());

    // Integer (Intel, DEC) and DEC float files, against ezc3d's reading of each.
    let rows = reference_rows("c3d_ezc3d_read.csv");
    for (k, name) in ["integer_intel.c3d", "integer_dec.c3d", "float_dec.c3d"].iter().enumerate() {
        let c3d = io::read_c3d(data(name)).unwrap();
        let analog = c3d.analog.as_ref().unwrap();
        assert_eq!((c3d.markers.rate, analog.sampling_rate()), (50.0, 200.0), "{name}");
        let mut checked = 0;
        for row in rows.iter().filter(|r| r[0] == k as f64) {
            let i = row[2] as usize;
            if row[1] == 0.0 {
                for (m, label) in ["HEEL", "TOE"].iter().enumerate() {
                    let p = c3d.markers.marker(label).unwrap()[i];
                    for a in 0..3 {
                        let ezc3d = row[3 + 3 * m + a];
                        if ezc3d.is_nan() {
                            assert!(p[a].is_nan(), "{name} {label} frame {i}");
                        } else {
                            assert_relative_eq!(p[a], ezc3d * 1e-3, max_relative = 1e-12, epsilon = 1e-15);
                        }
                    }
                }
            } else {
                assert_relative_eq!(analog.channel("EMG_TA").unwrap()[i], row[3], max_relative = 1e-12);
                assert_relative_eq!(analog.channel("FZ").unwrap()[i], row[4], max_relative = 1e-12);
            }
            checked += 1;
        }
        assert_eq!(checked, 6 + 24, "{name}");
    }
    // ezc3d does not read MIPS files: the big-endian one reads as the DEC float one.
    let mips = io::read_c3d(data("float_mips.c3d")).unwrap();
    let dec = io::read_c3d(data("float_dec.c3d")).unwrap();
    assert_eq!(mips.analog, dec.analog);
    assert_eq!(mips.parameters, dec.parameters);
    let bits = |m: &Markers| m.positions.iter().flatten().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&mips.markers), bits(&dec.markers));
}

fn example_trial() -> LabTrial<f64> {
    let mut trial = LabTrial::new(0.0, 200.0, 6).unwrap();
    trial.add_channel("mg_force", "N", (0..6).map(|i| 100.0 + 12.5 * i as f64).collect()).unwrap();
    trial.add_channel("knee_angle", "rad", (0..6).map(|i| -0.3 + 0.01 * i as f64).collect()).unwrap();
    trial
}

fn example_markers() -> Markers {
    let positions = vec![
        (0..4).map(|f| [0.1 + 0.01 * f as f64, 0.25, -0.03]).collect(),
        (0..4).map(|f| if f == 2 { [f64::NAN; 3] } else { [0.3, 0.05 * f as f64, 0.0] }).collect(),
    ];
    Markers { labels: vec!["HEEL".into(), "TOE".into()], rate: 50.0, start_time: 0.0, positions }
}

fn example_analog() -> LabTrial<f64> {
    let mut analog = LabTrial::new(0.0, 200.0, 16).unwrap();
    analog.add_channel("EMG_MG", "V", (0..16).map(|s| 1e-4 * (s as f64 - 7.5)).collect()).unwrap();
    analog
}

/// Compares `bytes` with the golden file `name`, or rewrites it under MUSCULOTENDON_BLESS.
fn golden(name: &str, bytes: &[u8]) {
    if std::env::var_os("MUSCULOTENDON_BLESS").is_some() {
        std::fs::write(data(name), bytes).unwrap();
    }
    let committed = std::fs::read(data(name)).unwrap();
    assert!(
        committed == bytes,
        "{name} differs from what the writer writes: bless it and rerun tests/data/generate_io_files.py"
    );
}

#[test]
fn opensim_reads_back_the_sto_the_crate_writes() {
    let table = Table::from_trial(&example_trial());
    golden("written_by_crate.sto", io::sto::sto_text("tendon_forces", &table).unwrap().as_bytes());
    let back = reference_rows("opensim_read_back.csv");
    assert_eq!(back.len(), table.len());
    for (i, row) in back.iter().enumerate() {
        assert_eq!(row[0], table.time()[i]);
        assert_eq!(&row[1..], &[table.columns()[0][i], table.columns()[1][i]]);
    }
    // OpenSim keeps the units as the table's `columnUnits` metadata (the CSV's [unit]s).
    let opensim = io::read_csv(data("opensim_read_back.csv"), &CsvOptions::default()).unwrap();
    assert_eq!(opensim.units(), ["N", "rad"]);
    // And the crate reads its own file back exactly, units included.
    let mine =
        io::sto::parse_sto("written_by_crate.sto", &io::sto::sto_text("x", &table).unwrap(), Angles::None)
            .unwrap();
    assert_eq!(mine.table.columns(), table.columns());
    assert_eq!(mine.table.time(), table.time());
    assert_eq!(mine.table.units(), ["N", "rad"]);
    // An empty unit at an end survives; a units line of the wrong length is the file's error.
    let mut odd = Table::new(vec!["a".into(), "b".into()], vec!["".into(), "m".into()]).unwrap();
    odd.push_row(0.0, &[1.0, 2.0]).unwrap();
    let text = io::sto::sto_text("x", &odd).unwrap();
    assert_eq!(io::sto::parse_sto("odd.sto", &text, Angles::None).unwrap().table.units(), ["", "m"]);
    // A file in degrees that declares its units is taken at its word, converted once.
    let declared = "inDegrees=yes\ncolumnUnits=deg\tm\nendheader\ntime\tknee_angle\tslide_tx\n0\t90\t0.5\n";
    let model = io::read_osim(data("leg.osim")).unwrap();
    for angles in [Angles::Model(&model), Angles::Columns(&["knee_angle"]), Angles::None] {
        let read = io::sto::parse_sto("declared.mot", declared, angles).unwrap();
        assert_relative_eq!(
            read.table.column("knee_angle").unwrap()[0],
            std::f64::consts::FRAC_PI_2,
            max_relative = 1e-15
        );
        assert_eq!(read.table.units(), ["rad", "m"]);
    }
    let short = text.replace("columnUnits=\tm", "columnUnits=m");
    assert!(matches!(io::sto::parse_sto("odd.sto", &short, Angles::None), Err(Error::Format { .. })));
}

#[test]
fn ezc3d_reads_back_the_c3d_the_crate_writes() {
    let markers = example_markers();
    let analog = example_analog();
    golden("written_by_crate.c3d", &io::c3d::c3d_bytes(&markers, Some(&analog)).unwrap());
    let back = reference_rows("ezc3d_read_back.csv");
    for row in back.iter().filter(|r| r[0] == 0.0) {
        let f = row[1] as usize;
        for (m, p) in markers.positions.iter().enumerate() {
            for a in 0..3 {
                let written = p[f][a];
                let read = row[2 + 3 * m + a];
                if written.is_nan() {
                    assert!(read.is_nan());
                } else {
                    assert_relative_eq!(read * 1e-3, written, max_relative = 1e-7, epsilon = 1e-9);
                }
            }
        }
    }
    let samples: Vec<f64> = back.iter().filter(|r| r[0] == 1.0).map(|r| r[2]).collect();
    assert_eq!(samples.len(), 16);
    for (read, written) in samples.iter().zip(analog.channel("EMG_MG").unwrap()) {
        assert_relative_eq!(*read, *written, max_relative = 1e-7);
    }
    // The crate reads its own file back.
    let mine = io::c3d::parse_c3d("mine.c3d", &io::c3d::c3d_bytes(&markers, Some(&analog)).unwrap()).unwrap();
    assert_eq!(mine.markers.labels, markers.labels);
    assert!(mine.markers.positions[1][2][0].is_nan());
    assert_relative_eq!(mine.markers.positions[0][3][0], 0.13, max_relative = 1e-7);
    assert_eq!(mine.analog.unwrap().channel("EMG_MG").unwrap().len(), 16);
}

#[test]
fn csv_round_trips_and_converts_units() {
    let table = Table::from_trial(&example_trial());
    let bytes = io::csv::csv_bytes(&table).unwrap();
    let back = io::csv::parse_csv("t.csv", &bytes, &CsvOptions::default()).unwrap();
    assert_eq!(back.labels(), table.labels());
    assert_eq!(back.units(), ["N", "rad"]);
    assert_eq!(back.columns(), table.columns());
    assert_eq!(back.time(), table.time());
    let trial = back.to_trial(1e-9).unwrap();
    assert_relative_eq!(trial.sampling_rate(), 200.0, max_relative = 1e-12);

    // An ultrasound export: semicolons, no time column, a gap.
    let export = "# exported\nfascicle (mm);pennation (deg)\n55.0;20\n;21\n56.0;22\n";
    let options = CsvOptions {
        delimiter: b';',
        time: io::TimeBase::Rate { rate: 50.0, start: 1.0 },
        ..Default::default()
    };
    let table = io::csv::parse_csv("us.csv", export.as_bytes(), &options).unwrap();
    assert_eq!(table.time(), [1.0, 1.02, 1.04]);
    assert!(table.column("fascicle").unwrap()[1].is_nan());
    assert_relative_eq!(table.column("pennation").unwrap()[2], 22f64.to_radians(), max_relative = 1e-15);
    let e = table.to_trial(1e-6).unwrap_err();
    assert_eq!(
        e,
        Error::Format {
            file: "us.csv".into(),
            line: Some(4),
            fault: FormatFault::NonFinite { item: "column `fascicle`".into(), time: Some(1.02) }
        }
    );
    assert!(e.to_string().ends_with("column `fascicle` is not finite at time 1.02 s"), "{e}");
}

#[test]
fn bad_files_are_named_by_file_and_line() {
    type Case = (&'static str, &'static str, Option<usize>, fn(&FormatFault) -> bool);
    let cases: [Case; 5] = [
        (
            "no_end.sto",
            "name\nversion=1\ntime\ta\n0\t1\n",
            None,
            |f| matches!(f, FormatFault::Missing { part } if part.contains("endheader")),
        ),
        (
            "wrong_first.sto",
            "endheader\nframe\ta\n0\t1\n",
            Some(2),
            |f| matches!(f, FormatFault::Invalid { value, .. } if value == "frame"),
        ),
        ("short_row.sto", "endheader\ntime\ta\tb\n0\t1\t2\n1\t2\n", Some(4), |f| {
            *f == FormatFault::RowLength { found: 1, expected: 2 }
        }),
        ("text.sto", "endheader\ntime\ta\n0\tabc\n", Some(3), |f| {
            *f == FormatFault::NotANumber { field: "column `a`".into(), text: "abc".into() }
        }),
        (
            "degrees.sto",
            "inDegrees=maybe\nendheader\ntime\ta\n0\t1\n",
            None,
            |f| matches!(f, FormatFault::Invalid { field, value, .. } if field == "inDegrees" && value == "maybe"),
        ),
    ];
    for (file, text, line, expected) in cases {
        match io::sto::parse_sto(file, text, Angles::None) {
            Err(Error::Format { file: f, line: l, fault }) => {
                assert_eq!((f.as_str(), l), (file, line), "{fault}");
                assert!(expected(&fault), "{file}: {fault:?}");
            }
            other => panic!("{file}: {other:?}"),
        }
    }
    // Non-uniform time: the dropped frame's line.
    let dropped = "endheader\ntime\ta\n0\t1\n0.01\t1\n0.03\t1\n0.04\t1\n";
    let e =
        io::sto::parse_sto("dropped.sto", dropped, Angles::None).unwrap().table.to_trial(0.01).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Format { line: Some(4 | 5), fault: FormatFault::Time(TimeFault::OffGrid { .. }), .. }
        ),
        "{e}"
    );
    // A truncated C3D names what it lacked.
    let bytes = std::fs::read(data("float.c3d")).unwrap();
    let e = io::c3d::parse_c3d("cut.c3d", &bytes[..bytes.len() - 600]).unwrap_err();
    assert!(
        matches!(&e, Error::Format { fault: FormatFault::Truncated { length, .. }, .. } if *length == bytes.len() - 600),
        "{e}"
    );
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = io::read_c3d(data("no_such.c3d")).unwrap_err();
    assert!(
        matches!(e, Error::Io { fault: IoFault::System { kind: std::io::ErrorKind::NotFound, .. }, .. }),
        "{e}"
    );
}

#[test]
fn a_trial_read_in_f64_drives_an_f32_model() {
    use musculotendon::musculotendon::{DeGrooteParameters, FixedStep, MusculotendonTrial, Start};
    let analysis = MuscleAnalysis::read(data(""), "leg").unwrap();
    let trial64 = analysis.lengths.to_trial(1e-6).unwrap();
    let trial = trial64.convert::<f32>().unwrap();
    assert_eq!(trial.len(), trial64.len());
    for (a, b) in trial.channel("mg").unwrap().iter().zip(trial64.channel("mg").unwrap()) {
        assert_relative_eq!(f64::from(*a), *b, max_relative = 1e-7);
    }
    let model = io::read_osim(data("leg.osim")).unwrap();
    let p = model.muscle("mg").unwrap().de_groote().unwrap();
    let p32 = DeGrooteParameters::<f32>::new(
        p.max_isometric_force as f32,
        p.optimal_fiber_length as f32,
        p.tendon_slack_length as f32,
    );
    let unit = MusculotendonUnit::de_groote(&p32).unwrap();
    let mtu = trial.channel("mg").unwrap();
    let excitation = vec![0.3f32; mtu.len()];
    let out = unit
        .simulate(
            &MusculotendonTrial {
                mtu_length: mtu,
                excitation: &excitation,
                sample_interval: trial.sample_interval(),
                start: Start::Equilibrium { activation: 0.3 },
            },
            &FixedStep::default(),
        )
        .unwrap();
    assert!(out.tendon_force.iter().all(|f| f.is_finite() && *f >= 0.0));
}

/// Each writer reproduces what it is given or refuses it, named (#33): the
/// cases the random round trips found, by hand.
#[test]
fn writers_reproduce_or_refuse_by_name() {
    use musculotendon::WriteFault;
    let table = |labels: &[&str], units: &[&str], column: Vec<f64>| {
        Table::from_columns(
            labels.iter().map(|l| (*l).to_owned()).collect(),
            units.iter().map(|u| (*u).to_owned()).collect(),
            (0..column.len()).map(|i| i as f64 * 0.01).collect(),
            labels.iter().map(|_| column.clone()).collect(),
        )
        .unwrap()
    };
    // A label the CSV reader would split (`force (left)` is `force` in `left`) is written `force (left) []`.
    let t = table(&["force (left)", "x"], &["", "N"], vec![-0.0, 5e-324, f64::MAX, f64::NAN]);
    let csv = io::csv::csv_bytes(&t).unwrap();
    assert!(String::from_utf8_lossy(&csv).starts_with("time [s],force (left) [],x [N]\n"));
    let back = io::csv::parse_csv("t.csv", &csv, &CsvOptions::default()).unwrap();
    assert_eq!(back.labels(), t.labels());
    assert_eq!(back.column("x").unwrap()[0].to_bits(), (-0.0f64).to_bits());
    assert_eq!(back.column("x").unwrap()[2], f64::MAX);
    assert!(back.column("x").unwrap()[3].is_nan());
    // The STO keeps the units, and reads back bit for bit.
    let text = io::sto::sto_text("forces", &t).unwrap();
    let back = io::sto::parse_sto("t.sto", &text, Angles::None).unwrap().table;
    assert_eq!((back.labels(), back.units()), (t.labels(), t.units()));
    assert_eq!(back.column("x").unwrap()[1], 5e-324);
    // A unit the readers convert (mm → m × 10⁻³) would come back scaled: refused, in every writer.
    let mm = table(&["length"], &["mm"], vec![55.0]);
    for e in [io::csv::csv_bytes(&mm).unwrap_err(), io::sto::sto_text("l", &mm).unwrap_err()] {
        assert!(
            matches!(&e, Error::Unwritable { fault: WriteFault::NotSi { si: "m", factor, .. }, .. } if *factor == 1e-3),
            "{e}"
        );
    }
    // An infinity (which every reader refuses) is not written.
    let inf = table(&["a"], &[""], vec![1.0, f64::INFINITY]);
    let e = io::csv::csv_bytes(&inf).unwrap_err();
    assert!(matches!(e, Error::Unwritable { fault: WriteFault::Value { sample: 1, .. }, .. }), "{e}");
    // An STO name the reader would take for a header line.
    let e = io::sto::sto_text("nRows=3", &t).unwrap_err();
    assert!(matches!(e, Error::Unwritable { format: "STO", fault: WriteFault::Text { .. }, .. }), "{e}");
    // C3D: the start time is the first frame (0.5 s at 100 Hz: frame 51), and reads back.
    let markers = Markers {
        labels: vec!["HEEL".into(), "TOE".into()],
        rate: 100.0,
        start_time: 0.5,
        positions: vec![vec![[0.1, 0.2, 0.3], [f64::NAN; 3]], vec![[-0.0, 1e-3, 2.0], [0.5, 0.5, 0.5]]],
    };
    let bytes = io::c3d::c3d_bytes(&markers, None).unwrap();
    assert_eq!(u16::from_le_bytes([bytes[6], bytes[7]]), 51);
    let back = io::c3d::parse_c3d("t.c3d", &bytes).unwrap().markers;
    assert_eq!((back.start_time, back.rate), (0.5, 100.0));
    assert!(back.positions[0][1].iter().all(|v| v.is_nan()));
    assert_relative_eq!(back.positions[1][0][1], 1e-3, max_relative = 6e-8);
    // A start between frames, a partly missing sample, 255 labels of 255 characters: refused, named.
    let off_grid = Markers { start_time: 0.505, ..markers.clone() };
    let e = io::c3d::c3d_bytes(&off_grid, None).unwrap_err();
    assert!(matches!(e, Error::Unwritable { fault: WriteFault::TimeBase { .. }, .. }), "{e}");
    let mut partial = markers.clone();
    partial.positions[1][1][2] = f64::NAN;
    let e = io::c3d::c3d_bytes(&partial, None).unwrap_err();
    assert!(
        matches!(&e, Error::Unwritable { item, fault: WriteFault::Value { sample: 1, .. }, .. } if item == "marker `TOE`"),
        "{e}"
    );
    let wide = Markers {
        labels: (0..255).map(|i| format!("{i:0>255}")).collect(),
        rate: 100.0,
        start_time: 0.0,
        positions: vec![vec![[0.0; 3]]; 255],
    };
    let e = io::c3d::c3d_bytes(&wide, None).unwrap_err();
    assert!(matches!(e, Error::Unwritable { fault: WriteFault::TooMany { limit: 32_000, .. }, .. }), "{e}");
    let blank = Markers { labels: vec![" HEEL".into(), "TOE".into()], ..markers };
    assert!(matches!(
        io::c3d::c3d_bytes(&blank, None),
        Err(Error::Unwritable { fault: WriteFault::Text { .. }, .. })
    ));
}

/// A table cannot be built inconsistent: its fields are read through accessors, its
/// constructors check the shape.
#[test]
fn tables_are_consistent_by_construction() {
    let e =
        Table::from_columns(vec!["a".into()], vec!["".into()], vec![0.0, 1.0], vec![vec![1.0]]).unwrap_err();
    assert!(matches!(&e, Error::Channel { channel, .. } if channel == "a"), "{e}");
    assert!(
        Table::from_columns(vec!["a".into(), "a".into()], vec!["".into(); 2], vec![], vec![vec![]; 2])
            .is_err()
    );
    let mut t = Table::from_columns(vec!["a".into()], vec!["N".into()], vec![0.0], vec![vec![1.0]]).unwrap();
    t.column_mut("a").unwrap()[0] = 2.0;
    t.set_unit("a", "kN").unwrap();
    assert_eq!((t.column("a").unwrap(), t.unit("a").unwrap()), (&[2.0][..], "kN"));
    let (labels, units, time, columns) = t.into_parts();
    assert_eq!((labels.len(), units.len(), time.len(), columns.len()), (1, 1, 1, 1));
}
