"""The musculotendon units from Python (De Groote, Millard, Thelen), against OpenSim 4.6's
forward simulations of the same muscles and its muscle states (tests/data/*_forward_*.csv and
opensim_muscle_states.csv, written by tests/data/generate_references.py), with the Rust
tests' tolerances."""

import os
import pickle

import numpy as np
import pytest

import musculotendon as mt

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data")


def reference(name, parameters=True):
    path = os.path.join(DATA, name)
    if not os.path.exists(path):
        pytest.skip(f"{name} is not in this checkout (the crates.io package leaves tests/data out)")
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    header = lines[0].strip().split(",")
    rows = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    params = {}
    if not parameters:
        return header, rows, params
    with open(path) as f:
        first = f.readline()
    for item in first.split("parameters:")[1].split():
        key, value = item.split("=")
        params[key] = float(value)
    return header, rows, params


def test_the_de_groote_unit_follows_opensims_forward_simulation():
    header, rows, p, t, mtu, excitation = forward_case("degroote_forward_pennate.csv")
    unit = mt.DeGrooteUnit(max_isometric_force=p["fmax"], optimal_fiber_length=p["lopt"],
                           tendon_slack_length=p["ls"], pennation_angle_at_optimal=np.radians(p["alpha_deg"]),
                           tendon_strain_at_one_norm_force=p["strain"])
    out = unit.simulate(mtu_length=mtu, excitation=excitation, sample_interval=p["dt"], initial_activation=p["a0"])
    force_error = np.max(np.abs(out["tendon_force"] - rows[:, header.index("tendon_force")])) / p["fmax"]
    length_error = np.max(np.abs(out["fiber_length"] - rows[:, header.index("fiber_length")])) / p["lopt"]
    # tests/cross_validation.rs: within 1.3e-4 F_max and 1.1e-5 l_opt at the data's 1 kHz.
    assert force_error < 1.3e-4 and length_error < 1.1e-5, (force_error, length_error)
    back = pickle.loads(pickle.dumps(unit))
    again = back.simulate(mtu_length=mtu, excitation=excitation, sample_interval=p["dt"], initial_activation=p["a0"])
    np.testing.assert_array_equal(again["tendon_force"], out["tendon_force"])


def test_unit_errors():
    with pytest.raises(ValueError):
        mt.DeGrooteUnit(max_isometric_force=1000.0, optimal_fiber_length=0.1, tendon_slack_length=-0.2)
    unit = mt.DeGrooteUnit(max_isometric_force=1000.0, optimal_fiber_length=0.1, tendon_slack_length=0.2)
    with pytest.raises(ValueError, match="excitation"):
        unit.simulate(mtu_length=np.full(3, 0.3), excitation=np.array([0.5, 2.0, 0.5]), sample_interval=1e-3,
                      initial_activation=0.5)
    with pytest.raises(ValueError):
        unit.simulate(mtu_length=np.full(3, 0.3), excitation=np.full(2, 0.5), sample_interval=1e-3,
                      initial_activation=0.5)


def test_thelen_curves_match_opensims_muscle_states():
    # tests/data/opensim_muscle_states.csv: OpenSim's Thelen2003Muscle (F_max 1000 N, l_opt
    # 0.1 m, l_s 0.2 m) at random states; the closed forms agree to 1e-12, as in
    # tests/cross_validation.rs.
    header, rows, _ = reference("opensim_muscle_states.csv", parameters=False)
    col = {name: rows[:, header.index(name)] for name in header}
    thelen = col["muscle"] == 0
    l_hat = col["fiber_length"][thelen] / 0.1
    np.testing.assert_allclose(mt.thelen_active_force_length(l_hat), col["active_force_length"][thelen], atol=1e-12)
    np.testing.assert_allclose(mt.thelen_passive_force_length(l_hat), col["passive_force"][thelen], atol=1e-12)
    tendon = mt.thelen_tendon_force(col["tendon_length"][thelen] / 0.2) * 1000.0
    np.testing.assert_allclose(tendon, col["tendon_force"][thelen], atol=1e-9)
    # The multiplier at OpenSim's fibre velocity (v_max l_opt = 1 m/s), where OpenSim's is
    # not negative (OpenSim's state dynamics leave it unfloored; the crate floors it at 0).
    fv = col["force_velocity"][thelen]
    keep = fv >= 0.0
    ours = mt.thelen_force_velocity(col["fiber_velocity"][thelen][keep] / 1.0,
                                    activation=col["activation"][thelen][keep])
    np.testing.assert_allclose(ours, fv[keep], atol=1e-9)
    assert keep.sum() > 10


def forward_case(name):
    """The drive of an OpenSim forward simulation and its parameters."""
    header, rows, p = reference(name)
    t = rows[:, header.index("time")]
    mtu = p["mtu_offset"] + p["mtu_amp"] * np.sin(p["mtu_omega"] * t)
    excitation = p["u_offset"] + p["u_amp"] * np.sin(p["u_omega"] * t)
    np.testing.assert_allclose(mtu, rows[:, header.index("mtu_length")], atol=1e-12)
    return header, rows, p, t, mtu, excitation


@pytest.mark.parametrize("case", ["millard_forward_pennate", "millard_forward_classic", "millard_forward_rigid",
                                  "thelen_forward_pennate"])
def test_the_millard_and_thelen_units_follow_opensims_forward_simulations(case):
    header, rows, p, t, mtu, excitation = forward_case(f"{case}.csv")
    common = dict(max_isometric_force=p["fmax"], optimal_fiber_length=p["lopt"], tendon_slack_length=p["ls"],
                  pennation_angle_at_optimal=np.radians(p["alpha_deg"]))
    if p["muscle"] == 1.0:
        unit = mt.Thelen2003Unit(FmaxTendonStrain=p["strain"], **common)
    else:
        unit = mt.Millard2012Unit(fiber_damping=p["damping"], ignore_tendon_compliance=p["rigid"] == 1.0,
                                  tendon_force_length={"strain_at_one_norm_force": p["strain"]}, **common)
    # The default start is OpenSim's (Millard at rest, Thelen with the velocity split by stiffness).
    start = "default"
    out = unit.simulate(mtu_length=mtu, excitation=excitation, sample_interval=p["dt"], initial_activation=p["a0"])
    scored = t >= 0.0
    force_error = np.max(np.abs(out["tendon_force"] - rows[:, header.index("tendon_force")])[scored]) / p["fmax"]
    length_error = np.max(np.abs(out["fiber_length"] - rows[:, header.index("fiber_length")])[scored]) / p["lopt"]
    # tests/cross_validation.rs: within 3e-4 F_max and 2.5e-5 l_opt at the data's 1 kHz, from the first sample.
    assert force_error < 3e-4 and length_error < 2.5e-5, (force_error, length_error)
    # The output's identities: muscle length along the tendon and the tendon power.
    np.testing.assert_allclose(out["length_along_tendon"] + out["tendon_length"], mtu, atol=1e-12)
    np.testing.assert_allclose(out["tendon_power"], -out["tendon_force"] * out["tendon_velocity"], rtol=1e-12)
    assert out["evaluations"].dtype.kind == "i"
    back = pickle.loads(pickle.dumps(unit))
    assert back.parameters == unit.parameters
    again = back.simulate(mtu_length=mtu, excitation=excitation, sample_interval=p["dt"],
                          initial_activation=p["a0"], start=start)
    np.testing.assert_array_equal(again["tendon_force"], out["tendon_force"])


def test_unit_parameters_round_trip_and_reject_unknown_keys():
    unit = mt.Millard2012Unit(max_isometric_force=800.0, optimal_fiber_length=0.05, tendon_slack_length=0.3,
                              fiber_force_length={"strain_at_one_norm_force": 0.6},
                              tendon_force_length={"strain_at_one_norm_force": 0.04,
                                                   "stiffness_at_one_norm_force": 40.0,
                                                   "norm_force_at_toe_end": 0.6, "curviness": 0.5})
    p = unit.parameters
    assert p["fiber_force_length"]["strain_at_one_norm_force"] == 0.6
    assert p["tendon_force_length"]["stiffness_at_one_norm_force"] == 40.0
    assert mt.Millard2012Unit(**p).parameters == p
    with pytest.raises(ValueError, match="has no parameter `strain`"):
        mt.Millard2012Unit(max_isometric_force=800.0, optimal_fiber_length=0.05, tendon_slack_length=0.3,
                           tendon_force_length={"strain": 0.04})
    with pytest.raises(ValueError):
        mt.Thelen2003Unit(max_isometric_force=800.0, optimal_fiber_length=0.05, tendon_slack_length=0.3,
                          KshapePassive=-1.0)
    with pytest.raises(ValueError, match="start"):
        mt.Thelen2003Unit(max_isometric_force=800.0, optimal_fiber_length=0.05, tendon_slack_length=0.3).simulate(
            mtu_length=np.full(3, 0.35), excitation=np.full(3, 0.5), sample_interval=1e-3, initial_activation=0.5,
            start="rest")


def test_the_thesis_units_balance_the_thesis_muscles_force():
    # The unit's tendon force is the thesis muscle's force along the tendon at the unit's
    # fibre state (Eq. 3-1 and 3-2 in series with Eq. 3-11), to the force balance's tolerance.
    t = mt.synthetic_trial(subject=2, muscle="MG", cadence_rpm=80.0, crank_torque=26.0, seed=1, noise="none")
    f_max, l0, dt = t["max_isometric_force"], t["fascicle_slack_length"], t["sample_interval"]
    mtu = t["fascicle_length"] * np.cos(t["pennation"]) + t["tendon_length"]  # the synthetic MTU
    excitation = np.clip(t["activation_total"], 0.0, 1.0)
    one = mt.ThesisUnit(subject=2, fascicle_slack_length=l0, pennation_angle_at_optimal=np.radians(20.0))
    out = one.simulate(mtu_length=mtu, excitation=excitation, sample_interval=dt, initial_activation=float(excitation[0]))
    muscle = mt.OneElementThesisMuscle(max_isometric_force=f_max, fascicle_slack_length=l0)
    along = muscle.force(fascicle_length=out["fiber_length"], fascicle_velocity=out["fiber_velocity"],
                         pennation=out["pennation"], activation=out["activation"])
    np.testing.assert_allclose(out["tendon_force"], along, atol=1e-6 * f_max)
    assert out["tendon_force"].max() > 0.1 * f_max
    two = mt.ThesisTwoElementUnit(subject=2, fascicle_slack_length=l0, pennation_angle_at_optimal=np.radians(20.0))
    slow, fast = 0.6 * excitation, 0.4 * excitation
    out2 = two.simulate(mtu_length=mtu, slow_excitation=slow, fast_excitation=fast, sample_interval=dt,
                        initial_activation=0.0)
    assert out2["activation"].shape == (len(mtu), 2)
    muscle2 = mt.TwoElementThesisMuscle(max_isometric_force=f_max, fascicle_slack_length=l0)
    along2 = muscle2.force(fascicle_length=out2["fiber_length"], fascicle_velocity=out2["fiber_velocity"],
                           pennation=out2["pennation"], slow_activation=out2["activation"][:, 0].copy(),
                           fast_activation=out2["activation"][:, 1].copy())
    np.testing.assert_allclose(out2["tendon_force"], along2, atol=1e-6 * f_max)
    for unit in (one, two):
        assert repr(pickle.loads(pickle.dumps(unit))) == repr(unit)
    with pytest.raises(ValueError, match="subject 17"):
        mt.ThesisUnit(subject=17, fascicle_slack_length=l0, pennation_angle_at_optimal=0.3)
    with pytest.raises(ValueError, match="fast_excitation"):
        two.simulate(mtu_length=mtu, slow_excitation=slow, fast_excitation=fast[:-1], sample_interval=dt,
                     initial_activation=0.0)


@pytest.mark.parametrize("name, cls, keys", [
    ("opensim_first_order_activation.csv", "FirstOrderActivation",
     ["activation_time_constant", "deactivation_time_constant", "minimum_activation"]),
    ("degroote_activation.csv", "DeGrooteActivation",
     ["activation_time_constant", "deactivation_time_constant", "smoothing"]),
])
def test_opensims_activation_dynamics_match_its_derivatives(name, cls, keys):
    # OpenSim 4.6's calcDerivative at a grid of activations and excitations, per parameter set
    # (tests/cross_validation.rs: to 1e-12 relative, rates reaching ~300 /s).
    header, rows, _ = reference(name, parameters=False)
    col = {h: rows[:, header.index(h)] for h in header}
    sets = {tuple(r) for r in np.column_stack([col[k] for k in keys])}
    assert len(sets) >= 2
    for values in sets:
        dynamics = getattr(mt, cls)(**dict(zip(keys, values)))
        here = np.all(np.column_stack([col[k] for k in keys]) == values, axis=1)
        ours = dynamics.derivative(activation=col["activation"][here], excitation=col["excitation"][here])
        np.testing.assert_allclose(ours, col["derivative"][here], rtol=1e-12, atol=1e-10)
        back = pickle.loads(pickle.dumps(dynamics))
        assert [getattr(back, k) for k in keys] == list(values)
    # A step of full excitation from rest rises towards 1 and stays in [0, 1].
    a = getattr(mt, cls)().activation(np.ones(200), sample_interval=1e-3)
    assert np.all(np.diff(a) > 0) and 0.9 < a[-1] <= 1.0


def test_an_excitation_above_one_is_refused_unless_clamped_out_loud():
    unit = mt.DeGrooteUnit(max_isometric_force=1000.0, optimal_fiber_length=0.1, tendon_slack_length=0.2)
    u = 0.6 + 0.6 * np.sin(0.3 * np.arange(50))  # EMG normalised to an MVC: above 1 in places
    with pytest.raises(ValueError, match="excitation"):
        unit.simulate(mtu_length=np.full(50, 0.3), excitation=u, sample_interval=1e-3, initial_activation=0.6)
    clamped = mt.clamp_excitation(u)
    assert clamped["above"] == int(np.sum(u > 1.0)) and clamped["below"] == 0 and clamped["first"] == 3
    assert clamped["furthest"] == u.max()
    np.testing.assert_array_equal(clamped["excitation"], np.clip(u, 0.0, 1.0))
    out = unit.simulate(mtu_length=np.full(50, 0.3), excitation=clamped["excitation"], sample_interval=1e-3,
                        initial_activation=0.6)
    assert np.all(np.isfinite(out["tendon_force"]))


def test_messages_spell_opensims_names_as_the_keywords_do():
    with pytest.raises(ValueError, match="`optimal_fiber_length`"):
        mt.DeGrooteUnit(max_isometric_force=1000.0, optimal_fiber_length=-0.1, tendon_slack_length=0.2)
    with pytest.raises(ValueError, match="`Af`"):
        mt.Thelen2003Unit(max_isometric_force=1000.0, optimal_fiber_length=0.1, tendon_slack_length=0.2, Af=-1.0)


def test_a_fibre_is_held_at_opensims_clamp():
    # The soleus of leg.osim with a maximum pennation of 0.45 rad: OpenSim clamps its fibre at
    # 0.04 sin 0.4 / sin 0.45 m, above where the balance puts it at this MTU length.
    unit = mt.Thelen2003Unit(max_isometric_force=3500.0, optimal_fiber_length=0.04, tendon_slack_length=0.3,
                             pennation_angle_at_optimal=0.4, FmaxTendonStrain=0.05, FmaxMuscleStrain=0.5,
                             KshapeActive=0.5, KshapePassive=4.0, Af=0.3, Flen=1.5, maximum_pennation_angle=0.45)
    least = 0.04 * np.sin(0.4) / np.sin(0.45)
    assert unit.minimum_fiber_length == pytest.approx(least, rel=1e-15)
    out = unit.simulate(mtu_length=np.full(50, 0.3357), excitation=np.full(50, 0.3), sample_interval=1e-3,
                        initial_activation=0.3)
    np.testing.assert_array_equal(out["fiber_length"], np.full(50, least))
    np.testing.assert_array_equal(out["fiber_force"], np.zeros(50))
    assert np.all(out["tendon_force"] > 0.0)
