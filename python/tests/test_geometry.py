"""Chapter 4's pennation models from Python: the 1D model keeps thickness, the 3D model with
n = 0 is the 2D model (the reductions the Rust proptests check), on a synthetic cycle."""

import pickle

import numpy as np
import pytest

import musculotendon as mt


@pytest.fixture(scope="module")
def cycle():
    t = mt.synthetic_trial(subject=3, muscle="MG", cadence_rpm=80.0, crank_torque=26.0, seed=5, noise="none")
    muscle = mt.OneElementThesisMuscle(max_isometric_force=t["max_isometric_force"],
                                       fascicle_slack_length=t["fascicle_slack_length"])
    start = 3 * len(t["crank_angle"]) // 4  # 270°
    trial = dict(belly_length=t["belly_length"], activation=t["activation_total"], sample_interval=t["sample_interval"],
                 start=start, initial_fascicle_length=float(t["fascicle_length"][start]),
                 initial_pennation=float(t["pennation"][start]))
    return muscle, trial


def test_the_1d_model_keeps_the_thickness(cycle):
    muscle, trial = cycle
    out = mt.PennationModel.constant_thickness().solve_trial(muscle, **trial)
    thickness = out["fascicle_length"] * np.sin(out["pennation"])
    expected = trial["initial_fascicle_length"] * np.sin(trial["initial_pennation"])
    np.testing.assert_allclose(thickness, expected, rtol=1e-9)
    assert np.ptp(out["pennation"]) > 0.01  # the cycle moves the fascicle


def test_3d_with_n_0_is_2d_and_models_pickle(cycle):
    muscle, trial = cycle
    area = mt.PennationModel.constant_area(compliance=0.05)
    volume = mt.PennationModel.constant_volume(compliance=0.05, shape_factor=0.0)
    a, v = area.solve_trial(muscle, **trial), volume.solve_trial(muscle, **trial)
    np.testing.assert_allclose(v["pennation"], a["pennation"], rtol=1e-8)
    np.testing.assert_allclose(v["fascicle_length"], a["fascicle_length"], rtol=1e-8)
    for model in (area, volume, mt.PennationModel.constant_thickness()):
        back = pickle.loads(pickle.dumps(model))
        assert repr(back) == repr(model)


def test_geometry_errors(cycle):
    muscle, trial = cycle
    with pytest.raises(ValueError):
        mt.PennationModel.constant_volume(compliance=0.05, shape_factor=5.0)
    with pytest.raises(ValueError, match="initial_load"):
        mt.PennationModel.constant_thickness().solve_trial(muscle, **trial, initial_load="half")
    with pytest.raises(ValueError):
        mt.PennationModel.constant_thickness().solve_trial(muscle, **dict(trial, initial_pennation=2.0))
