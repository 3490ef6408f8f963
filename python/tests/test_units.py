"""The De Groote musculotendon unit from Python, against OpenSim 4.6's forward simulation
of the same DeGrooteFregly2016Muscle (tests/data/degroote_forward_pennate.csv, written by
tests/data/generate_references.py), with the Rust test's tolerances."""

import os
import pickle

import numpy as np
import pytest

import musculotendon as mt

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data")


def reference(name):
    path = os.path.join(DATA, name)
    if not os.path.exists(path):
        pytest.skip(f"{name} is not in this checkout (the crates.io package leaves tests/data out)")
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    header = lines[0].strip().split(",")
    rows = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    params = {}
    with open(path) as f:
        first = f.readline()
    for item in first.split("parameters:")[1].split():
        key, value = item.split("=")
        params[key] = float(value)
    return header, rows, params


def test_the_de_groote_unit_follows_opensims_forward_simulation():
    header, rows, p = reference("degroote_forward_pennate.csv")
    unit = mt.DeGrooteUnit(max_isometric_force=p["fmax"], optimal_fiber_length=p["lopt"],
                           tendon_slack_length=p["ls"], pennation_angle_at_optimal=np.radians(p["alpha_deg"]),
                           tendon_strain_at_one_norm_force=p["strain"])
    t = rows[:, header.index("time")]
    mtu = p["mtu_offset"] + p["mtu_amp"] * np.sin(p["mtu_omega"] * t)
    excitation = p["u_offset"] + p["u_amp"] * np.sin(p["u_omega"] * t)
    np.testing.assert_allclose(mtu, rows[:, header.index("mtu_length")], atol=1e-12)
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
