"""The lab-data readers from Python, against the tools their users trust: ezc3d for C3D and
OpenSim for .sto/.mot/.trc/.osim, live where those packages install (skipped with the reason
where they do not), and the committed readings of tests/data/io otherwise (the comparisons
of tests/io.rs)."""

import os
import pickle

import numpy as np
import pytest

import musculotendon as mt

IO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data", "io")


def data(name):
    path = os.path.join(IO, name)
    if not os.path.exists(path):
        pytest.skip(f"{name} is not in this checkout (the crates.io package leaves tests/data out)")
    return path


def test_integer_and_dec_c3d_files_read_as_ezc3d_reads_them():
    rows = np.loadtxt(data("c3d_ezc3d_read.csv"), delimiter=",", skiprows=3)
    for k, name in enumerate(["integer_intel.c3d", "integer_dec.c3d", "float_dec.c3d"]):
        c3d = mt.read_c3d(data(name))
        markers, analog = c3d["markers"], c3d["analog"]
        assert (markers["rate"], 1.0 / np.diff(analog["time"]).mean()) == pytest.approx((50.0, 200.0))
        assert markers["positions"].shape == (2, 6, 3)
        ours = rows[(rows[:, 0] == k) & (rows[:, 1] == 0)]
        for m, label in enumerate(["HEEL", "TOE"]):
            p = markers["positions"][markers["labels"].index(label)]
            ezc3d = ours[:, 3 + 3 * m: 6 + 3 * m] * 1e-3
            np.testing.assert_array_equal(np.isnan(p), np.isnan(ezc3d))
            np.testing.assert_allclose(p[~np.isnan(p)], ezc3d[~np.isnan(ezc3d)], rtol=1e-12, atol=1e-15)
        samples = rows[(rows[:, 0] == k) & (rows[:, 1] == 1)]
        np.testing.assert_allclose(analog["columns"]["EMG_TA"][samples[:, 2].astype(int)], samples[:, 3], rtol=1e-12)
        np.testing.assert_allclose(analog["columns"]["FZ"][samples[:, 2].astype(int)], samples[:, 4], rtol=1e-12)
    # ezc3d does not read big-endian MIPS files: that one reads as the DEC float one.
    mips, dec = mt.read_c3d(data("float_mips.c3d")), mt.read_c3d(data("float_dec.c3d"))
    np.testing.assert_array_equal(mips["markers"]["positions"], dec["markers"]["positions"])
    assert mips["parameters"] == dec["parameters"]


@pytest.mark.parametrize("name", ["float.c3d", "cycling.c3d", "written_by_crate.c3d"])
def test_c3d_files_match_ezc3d_live(name):
    ezc3d = pytest.importorskip("ezc3d", reason="the ezc3d package does not install on this machine")
    theirs = ezc3d.c3d(data(name))
    ours = mt.read_c3d(data(name))
    labels = theirs["parameters"]["POINT"]["LABELS"]["value"]
    points = theirs["data"]["points"]  # 4 × markers × frames, in the file's unit
    unit = theirs["parameters"]["POINT"]["UNITS"]["value"][0].strip() if labels else "m"
    scale = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[unit]
    assert ours["markers"]["labels"] == [l.strip() for l in labels]
    assert ours["markers"]["rate"] == pytest.approx(theirs["parameters"]["POINT"]["RATE"]["value"][0])
    np.testing.assert_allclose(ours["markers"]["positions"], np.transpose(points[:3], (1, 2, 0)) * scale,
                               rtol=1e-6, atol=1e-9)
    analog_labels = [l.strip() for l in theirs["parameters"]["ANALOG"]["LABELS"]["value"]]
    if analog_labels:
        analogs = theirs["data"]["analogs"][0]  # channels × samples, scaled to the file's units
        units = [u.strip() for u in theirs["parameters"]["ANALOG"]["UNITS"]["value"]]
        to_si = {"V": 1.0, "mV": 1e-3, "uV": 1e-6, "N": 1.0, "Nmm": 1e-3, "N.mm": 1e-3}
        for label, unit, values in zip(analog_labels, units, analogs):
            np.testing.assert_allclose(ours["analog"]["columns"][label], values * to_si.get(unit, 1.0),
                                       rtol=1e-6, atol=1e-12)
        assert ours["analog"]["time"][0] == 0.0


def test_an_opensim_motion_reads_with_its_models_angles_in_radians():
    model = mt.read_osim(data("leg.osim"))
    motion = mt.read_sto(data("motion.mot"), model=data("leg.osim"))
    assert motion["in_degrees"] and motion["header"]["inDegrees"] == "yes"
    rotational = [n for n, c in model["coordinates"].items() if c["kind"] == "rotational"]
    assert set(rotational) <= set(motion["columns"])
    assert all(motion["units"][n] == "rad" for n in rotational)
    raw = mt.read_sto(data("motion.mot"), angles=[])  # "no column is an angle", said out loud
    for n in rotational:
        np.testing.assert_allclose(motion["columns"][n], np.radians(raw["columns"][n]), rtol=1e-15)
    with pytest.raises(ValueError, match="not both"):
        mt.read_sto(data("motion.mot"), angles=["knee_angle"], model=data("leg.osim"))
    # The model as read_osim returned it reads the same.
    as_read = mt.read_sto(data("motion.mot"), model=model)
    for n in motion["columns"]:
        np.testing.assert_array_equal(as_read["columns"][n], motion["columns"][n])
        assert as_read["units"][n] == motion["units"][n]


def test_a_file_in_degrees_is_refused_where_nothing_says_which_columns_are_angles(tmp_path):
    # Issue #32: these used to come back in degrees, with unit "".
    with pytest.raises(ValueError, match="in degrees"):
        mt.read_sto(data("motion.mot"))
    mot = tmp_path / "renamed.mot"
    mot.write_text("inDegrees=yes\nendheader\ntime\tankle_coord_0\tknee_angle\n0\t10\t20\n")
    with pytest.raises(ValueError, match="ankle_coord_0"):
        mt.read_sto(mot, model=mt.read_osim(data("leg.osim")))
    named = mt.read_sto(mot, angles=["ankle_coord_0", "knee_angle"])
    np.testing.assert_allclose(named["columns"]["ankle_coord_0"], np.radians([10.0]), rtol=1e-15)
    with pytest.raises(ValueError, match="kind"):
        mt.read_sto(mot, model={"coordinates": {"knee_angle": {"joint": "knee", "kind": "angular"}}})


def test_opensim_files_match_opensim_live():
    osim = pytest.importorskip("opensim", reason="the opensim package does not install on this machine")
    table = osim.TimeSeriesTable(data("motion.mot"))
    raw = mt.read_sto(data("motion.mot"), angles=[])
    np.testing.assert_allclose(raw["time"], np.array(table.getIndependentColumn()), rtol=0, atol=0)
    for label in table.getColumnLabels():
        column = table.getDependentColumn(label).to_numpy()
        np.testing.assert_allclose(raw["columns"][label], column, rtol=1e-15)
    markers = osim.TimeSeriesTableVec3(data("markers.trc"))
    ours = mt.read_trc(data("markers.trc"))
    assert ours["labels"] == list(markers.getColumnLabels())
    scale = {"mm": 1e-3, "m": 1.0}[markers.getTableMetaDataAsString("Units")]
    for m, label in enumerate(ours["labels"]):
        column = markers.getDependentColumn(label)
        theirs = np.array([[column[i].get(a) for a in range(3)] for i in range(column.size())]) * scale
        np.testing.assert_allclose(ours["positions"][m], theirs, rtol=1e-12, atol=1e-15)
    # Every muscle the crate models, with OpenSim's own reading of its properties.
    model = osim.Model(data("leg.osim"))
    ours = mt.read_osim(data("leg.osim"))
    assert set(ours["muscles"]) == {model.getMuscles().get(i).getName() for i in range(model.getMuscles().getSize())}
    for i in range(model.getMuscles().getSize()):
        muscle = model.getMuscles().get(i)
        entry = ours["muscles"][muscle.getName()]
        assert entry["class"] == muscle.getConcreteClassName()
        if entry["unit"] is None:
            assert entry["unsupported"]
            continue
        p = entry["unit"].parameters
        assert p["max_isometric_force"] == muscle.getMaxIsometricForce()
        assert p["optimal_fiber_length"] == muscle.getOptimalFiberLength()
        assert p["tendon_slack_length"] == muscle.getTendonSlackLength()
        assert p["pennation_angle_at_optimal"] == muscle.getPennationAngleAtOptimalFiberLength()


def test_a_muscle_analysis_and_the_models_units_give_the_tendon_force():
    analysis = mt.read_muscle_analysis(IO if os.path.isdir(IO) else data("leg.osim"), prefix="leg")
    lengths = analysis["lengths"]
    assert set(analysis["moment_arms"]) == {"ankle_angle", "knee_angle"}
    model = mt.read_osim(data("leg.osim"))
    units = {n: m["unit"] for n, m in model["muscles"].items() if m["unit"] is not None}
    assert len(units) == 4 and set(units) <= set(lengths["columns"])
    for name, unit in units.items():
        assert lengths["units"][name] == "m"
        out = unit.simulate(mtu_length=lengths["columns"][name], excitation=np.full(len(lengths["time"]), 0.3),
                            sample_interval=float(np.diff(lengths["time"]).mean()), initial_activation=0.3)
        assert np.all(out["tendon_force"] > 0.0)


def test_csv_units_convert_to_si(tmp_path):
    path = tmp_path / "us.csv"
    path.write_text("# ultrasound\ntime [ms];fascicle length [mm];pennation [deg]\n0;55.0;20\n10;55.5;20.5\n")
    table = mt.read_csv(path, delimiter=";")
    np.testing.assert_allclose(table["time"], [0.0, 0.01])
    np.testing.assert_allclose(table["columns"]["fascicle length"], [0.055, 0.0555], rtol=1e-15)
    assert table["units"]["pennation"] == "rad"
    by_rate = mt.read_csv(path, delimiter=";", rate=100.0, start=1.0)
    np.testing.assert_allclose(by_rate["time"], [1.0, 1.01])


def test_reader_errors_name_the_file():
    with pytest.raises(FileNotFoundError, match="nowhere.c3d"):
        mt.read_c3d("nowhere.c3d")
    with pytest.raises(ValueError, match="markers.trc"):
        mt.read_c3d(data("markers.trc"))
    with pytest.raises(ValueError, match="delimiter"):
        mt.read_csv(data("markers.trc"), delimiter=";;")


def test_written_files_read_back_and_opensim_and_ezc3d_read_them(tmp_path):
    time = np.arange(5) / 100.0
    columns = {"mg": 100.0 + 10.0 * np.arange(5), "knee_angle": np.linspace(-0.3, -0.2, 5)}
    units = {"mg": "N", "knee_angle": "rad"}
    sto = tmp_path / "forces.sto"
    mt.write_sto(sto, name="tendon_forces", time=time, columns=columns, units=units)
    back = mt.read_sto(sto, angles=["knee_angle"])
    np.testing.assert_array_equal(back["time"], time)
    for label in columns:
        np.testing.assert_array_equal(back["columns"][label], columns[label])
    csv_path = tmp_path / "forces.csv"
    mt.write_csv(csv_path, time=time, columns=columns, units=units)
    again = mt.read_csv(csv_path)
    np.testing.assert_array_equal(again["columns"]["mg"], columns["mg"])
    assert again["units"]["mg"] == "N"
    positions = np.array([[[0.1 + 0.01 * f, 0.25, -0.03] for f in range(4)],
                          [[0.3, 0.05 * f, 0.0] if f != 2 else [np.nan] * 3 for f in range(4)]])
    markers = dict(labels=["HEEL", "TOE"], rate=50.0, start_time=0.0, positions=positions)
    analog = dict(time=np.arange(16) / 200.0, columns={"EMG_MG": 1e-4 * (np.arange(16) - 7.5)}, units={"EMG_MG": "V"})
    c3d = tmp_path / "trial.c3d"
    mt.write_c3d(c3d, markers=markers, analog=analog)
    read = mt.read_c3d(c3d)
    np.testing.assert_allclose(read["markers"]["positions"], positions, rtol=1e-7)  # f32 in the file
    np.testing.assert_allclose(read["analog"]["columns"]["EMG_MG"], analog["columns"]["EMG_MG"], rtol=1e-6)
    with pytest.raises(ValueError, match="channel `mg`: 4 samples, where 5 are needed"):
        mt.write_sto(sto, name="x", time=time, columns={"mg": np.zeros(4)})
    with pytest.raises(ValueError, match="`units` names `ms`"):
        mt.write_csv(csv_path, time=time, columns=columns, units={"ms": "N"})
    with pytest.raises(ValueError, match="positions"):
        mt.write_c3d(c3d, markers=dict(markers, positions=positions[:1]))
    osim = pytest.importorskip("opensim", reason="the opensim package does not install on this machine")
    table = osim.TimeSeriesTable(str(sto))
    np.testing.assert_allclose(table.getDependentColumn("mg").to_numpy(), columns["mg"], rtol=1e-15)
    ezc3d = pytest.importorskip("ezc3d", reason="the ezc3d package does not install on this machine")
    theirs = ezc3d.c3d(str(c3d))
    scale = {"mm": 1e-3, "m": 1.0}[theirs["parameters"]["POINT"]["UNITS"]["value"][0].strip()]
    np.testing.assert_allclose(np.transpose(theirs["data"]["points"][:3], (1, 2, 0)) * scale, positions, rtol=1e-6)


def reference(name):
    """A CSV the reference scripts wrote (`#` lines skipped): its columns by label."""
    with open(data(name)) as f:
        lines = [line for line in f if not line.startswith("#")]
    header = lines[0].strip().split(",")
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return {label: rows[:, k] for k, label in enumerate(header)}


def test_every_leg_muscle_starts_at_opensims_equilibrium_as_in_rust():
    # Issue #32: the same .osim gives the same first-sample forces in Python, Rust and OpenSim
    # (tests/data/generate_osim_unit_references.py; tests/osim_units.rs checks the same numbers).
    opensim = reference("opensim_leg_equilibrium.csv")
    model = mt.read_osim(data("leg.osim"))
    names = list(model["muscles"])
    assert names == ["mg", "lg", "sol", "ta"]
    for i, name in enumerate(names):
        unit = model["muscles"][name]["unit"]
        l0, speed, dt = opensim["mtu_length"][i], opensim["mtu_speed"][i], 1e-4
        out = unit.simulate(mtu_length=l0 + speed * dt * np.arange(3), excitation=np.full(3, 0.3),
                            sample_interval=dt, initial_activation=0.3)
        f_max = unit.parameters["max_isometric_force"]
        assert abs(out["tendon_force"][0] - opensim["tendon_force"][i]) < 1e-7 * f_max, name
        assert abs(out["fiber_length"][0] - opensim["fiber_length"][i]) < 1e-9, name


def test_every_flag_of_an_osim_is_applied(tmp_path):
    text = open(data("leg.osim")).read()
    flagged = text.replace("<min_control>", "<ignore_activation_dynamics>true</ignore_activation_dynamics><min_control>")
    flagged = flagged.replace("<max_isometric_force>1500</max_isometric_force>",
                              "<max_isometric_force>1500</max_isometric_force>"
                              "<ignore_tendon_compliance>true</ignore_tendon_compliance>")
    path = tmp_path / "flagged.osim"
    path.write_text(flagged)
    model = mt.read_osim(path)
    mg = model["muscles"]["mg"]["unit"]
    assert mg.ignore_tendon_compliance and mg.ignore_activation_dynamics
    u = np.where(np.arange(100) < 50, 0.0, 0.8)
    out = mg.simulate(mtu_length=np.full(100, 0.39), excitation=u, sample_interval=1e-3, initial_activation=0.5)
    np.testing.assert_array_equal(out["activation"], u)
    np.testing.assert_array_equal(out["tendon_length"], np.full(100, 0.34))
    lg = model["muscles"]["lg"]["unit"]
    out = lg.simulate(mtu_length=np.full(100, 0.39), excitation=u, sample_interval=1e-3, initial_activation=0.5)
    assert out["activation"][10] == 0.01  # OpenSim's floor with the flag, not lg's minimum_activation 0.02
    # OpenSim's Thelen muscle implements neither flag; neither does the crate, and says so.
    assert model["muscles"]["sol"]["unit"] is None
    assert "ignore_activation_dynamics" in model["muscles"]["sol"]["unsupported"]
    # A property OpenSim's class does not have is named, never skipped.
    odd = tmp_path / "odd.osim"
    odd.write_text(text.replace("<KshapeActive>0.5</KshapeActive>", "<KshapeActive>0.5</KshapeActive><Kshape>1</Kshape>"))
    assert "Kshape" in mt.read_osim(odd)["muscles"]["sol"]["unsupported"]


def test_a_rigid_tendon_muscle_gives_opensims_forces():
    opensim = reference("opensim_rigid_tendon.csv")
    ta = mt.read_osim(data("leg.osim"))["muscles"]["ta"]["unit"]
    assert isinstance(ta, mt.RigidTendonUnit)
    for i in range(0, len(opensim["mtu_length"]), 10):
        l0, speed, dt = opensim["mtu_length"][i], opensim["mtu_speed"][i], 1e-4
        out = ta.simulate(mtu_length=l0 + speed * dt * np.arange(3), excitation=np.full(3, opensim["excitation"][i]),
                          sample_interval=dt)
        np.testing.assert_allclose(out["tendon_force"][0], opensim["tendon_force"][i], rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(out["fiber_length"][0], opensim["fiber_length"][i], rtol=1e-12)
    back = pickle.loads(pickle.dumps(ta))
    assert back.parameters["active_force_length_curve"] == ta.parameters["active_force_length_curve"]
    line = mt.RigidTendonUnit(max_isometric_force=900.0, optimal_fiber_length=0.09, tendon_slack_length=0.22,
                              force_velocity_curve={"function": "Constant", "value": 1.0})
    assert line.parameters["force_velocity_curve"] == {"function": "Constant", "value": 1.0}
    with pytest.raises(ValueError, match="increasing"):
        mt.RigidTendonUnit(max_isometric_force=900.0, optimal_fiber_length=0.09, tendon_slack_length=0.22,
                           force_velocity_curve={"function": "SimmSpline", "x": [0, 0], "y": [1, 1]})


def test_a_table_of_uneven_times_is_resampled_out_loud():
    t = np.array([0.0, 0.0071, 0.013, 0.0205, 0.031, 0.0402, 0.0496, 0.0612, 0.07, 0.081, 0.09, 0.1])
    f = lambda t: 0.3 + 0.01 * t - 0.02 * t**2 + 0.005 * t**3  # a cubic: SimmSpline reproduces it
    out = mt.resample({"time": t, "columns": {"mtu": f(t)}, "units": {"mtu": "m"}}, rate=1000.0)
    assert out["resampling"]["rows"] == 12 and out["resampling"]["samples"] == 101
    np.testing.assert_allclose(out["time"], np.arange(101) * 1e-3, atol=1e-15)
    np.testing.assert_allclose(out["columns"]["mtu"], f(out["time"]), atol=1e-14)
    assert out["units"]["mtu"] == "m"
    with pytest.raises(ValueError, match="rate"):
        mt.resample({"time": t, "columns": {"mtu": f(t)}}, rate=1e12)


def test_a_de_groote_units_outputs_carry_what_opensim_reports():
    # The same series as MusculotendonUnit::details (checked against OpenSim's getters in
    # tests/osim_units.rs); the parts add to the fibre force.
    unit = mt.read_osim(data("leg.osim"))["muscles"]["mg"]["unit"]
    out = unit.simulate(mtu_length=0.39 + 0.01 * np.sin(0.05 * np.arange(200)), excitation=np.full(200, 0.4),
                        sample_interval=1e-3, initial_activation=0.4)
    np.testing.assert_allclose(out["active_fiber_force"] + out["passive_fiber_force"], out["fiber_force"], rtol=1e-12)
    np.testing.assert_allclose(out["normalized_fiber_length"], out["fiber_length"] / 0.055, rtol=1e-15)
    assert np.all(out["muscle_stiffness"] < out["tendon_stiffness"])
    np.testing.assert_allclose(out["muscle_potential_energy"],
                               out["fiber_potential_energy"] + out["tendon_potential_energy"], rtol=1e-15)
    sol = mt.read_osim(data("leg.osim"))["muscles"]["sol"]["unit"]
    out = sol.simulate(mtu_length=np.full(20, 0.3357), excitation=np.full(20, 0.3), sample_interval=1e-3,
                       initial_activation=0.3)
    assert "force_velocity_multiplier" in out and "fiber_potential_energy" not in out


def test_the_sto_writer_keeps_units(tmp_path):
    path = tmp_path / "forces.sto"
    mt.write_sto(path, name="forces", time=np.arange(3) * 0.01, columns={"mg": np.ones(3), "knee": np.zeros(3)},
                 units={"mg": "N", "knee": "rad"})
    back = mt.read_sto(path)
    assert back["units"] == {"mg": "N", "knee": "rad"}
    osim = pytest.importorskip("opensim", reason="the opensim package does not install on this machine")
    assert osim.TimeSeriesTable(str(path)).getTableMetaDataAsString("columnUnits") == "N\trad"


def test_writers_reproduce_or_refuse(tmp_path):
    # The start time is the C3D's first frame (it was always 0).
    markers = {"labels": ["HEEL"], "rate": 100.0, "start_time": 0.5,
               "positions": np.array([[[0.1, 0.2, 0.3], [0.11, 0.2, 0.3]]])}
    mt.write_c3d(tmp_path / "t.c3d", markers=markers)
    assert mt.read_c3d(tmp_path / "t.c3d")["markers"]["start_time"] == 0.5
    with pytest.raises(ValueError, match="not a start time a C3D holds"):
        mt.write_c3d(tmp_path / "u.c3d", markers={**markers, "start_time": 0.505})
    # A unit the reader converts would read back scaled: refused, nothing written.
    with pytest.raises(ValueError, match="unit `mm` is read back as `m`"):
        mt.write_csv(tmp_path / "t.csv", time=[0.0, 0.01], columns={"length": [55.0, 56.0]}, units={"length": "mm"})
    assert not (tmp_path / "t.csv").exists()
    # -0, subnormals and the largest float come back bit for bit.
    values = np.array([-0.0, 5e-324, np.finfo(float).max])
    mt.write_sto(tmp_path / "t.sto", name="t", time=[0.0, 0.01, 0.02], columns={"a": values}, units={"a": "N"})
    back = mt.read_sto(tmp_path / "t.sto")
    assert back["columns"]["a"].tobytes() == values.tobytes() and back["units"]["a"] == "N"
