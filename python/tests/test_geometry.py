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


def sweep_trials(seeds):
    """Two noisy synthetic trials as the sweep takes them, each with its own muscle."""
    trials = []
    for subject, seed in seeds:
        t = mt.synthetic_trial(subject=subject, muscle="MG", cadence_rpm=80.0, crank_torque=26.0, seed=seed)
        muscle = mt.OneElementThesisMuscle(max_isometric_force=t["max_isometric_force"],
                                           fascicle_slack_length=t["fascicle_slack_length"])
        trials.append(dict(muscle=muscle, belly_length=t["belly_length"], activation=t["measured_activation_total"],
                           sample_interval=t["sample_interval"], start=t["initial_index"],
                           initial_fascicle_length=t["initial_fascicle_length"],
                           initial_pennation=t["initial_pennation"],
                           measured_fascicle_length=t["measured_fascicle_length"],
                           measured_pennation=t["measured_pennation"]))
    return trials


def test_the_sweep_scores_each_point_as_its_model_run_by_hand():
    trials = sweep_trials([(2, 11), (5, 12)])
    compliances, shape_factors = [0.0, 0.05], [0.0, 0.5, 1.0]
    result = mt.geometry_sweep(compliances=compliances, shape_factors=shape_factors, trials=trials)
    assert result["pennation_rmse"].shape == (2, 3)
    assert result["per_trial"]["pennation_rmse"].shape == (2, 3, 2)
    serial = mt.geometry_sweep(compliances=compliances, shape_factors=shape_factors, trials=trials, parallel=False)
    for name in ["fascicle_length_rmse", "pennation_rmse", "gearing_difference"]:
        np.testing.assert_array_equal(result[name], serial[name])
    # Each point is the 3D model's run scored with r^2 and RMSE (3.2.6): rebuild two by hand.
    for i, j in [(1, 1), (0, 1)]:
        model = mt.PennationModel.constant_volume(compliance=compliances[i], shape_factor=shape_factors[j])
        by_hand = []
        for k, t in enumerate(trials):
            run = {key: t[key] for key in ["belly_length", "activation", "sample_interval", "start",
                                           "initial_fascicle_length", "initial_pennation"]}
            out = model.solve_trial(t["muscle"], **run)
            l0 = t["muscle"].fascicle_slack_length
            scores = [mt.rmse(predicted=out["fascicle_length"], reference=t["measured_fascicle_length"]) / l0,
                      mt.rmse(predicted=out["pennation"], reference=t["measured_pennation"]),
                      mt.r_squared(predicted=out["pennation"], reference=t["measured_pennation"])]
            ours = [result["per_trial"][name][i, j, k]
                    for name in ["fascicle_length_rmse", "pennation_rmse", "pennation_r_squared"]]
            np.testing.assert_allclose(ours, scores, rtol=1e-12)
            by_hand.append(scores[1])
        assert result["pennation_rmse"][i, j] == pytest.approx(np.mean(by_hand), rel=1e-12)
    # n = 1 with C_apo = 0 keeps the pennation at its initial value: r^2 is undefined, NaN.
    assert np.isnan(result["pennation_r_squared"][0, 2])
    # Figure 4-8's pennation RMSE with thesis-like noise: about 3.3 degrees (docs/figures.md).
    assert 2.0 < np.degrees(result["pennation_rmse"][1, 1]) < 4.5


def test_sweep_errors_name_the_trial():
    trials = sweep_trials([(2, 11)])
    with pytest.raises(ValueError, match="trial 0 has no key `belly`"):
        mt.geometry_sweep(compliances=[0.0], shape_factors=[0.0], trials=[dict(trials[0], belly=1.0)])
    missing = dict(trials[0])
    del missing["measured_pennation"]
    with pytest.raises(ValueError, match="trial 0 has no `measured_pennation`"):
        mt.geometry_sweep(compliances=[0.0], shape_factors=[0.0], trials=[missing])
    with pytest.raises(ValueError, match="muscle"):
        mt.geometry_sweep(compliances=[0.0], shape_factors=[0.0], trials=[dict(trials[0], muscle=3.0)])
    with pytest.raises(ValueError):
        mt.geometry_sweep(compliances=[], shape_factors=[0.0], trials=trials)
    with pytest.raises(ValueError):
        mt.geometry_sweep(compliances=[0.0], shape_factors=[7.0], trials=trials)
