"""Calibration from Python: bounded least squares against scipy's curve_fit (values and
standard errors), a prior's pull by hand, bounds, a Python model's exception raised as it
was, and the thesis muscle's F_max recovered from synthetic trials by calibrate and
cross_validate (whose model calls run on the crate's worker threads)."""

import numpy as np
import pytest

import musculotendon as mt

T = np.linspace(0.0, 2.0, 40)


def test_least_squares_matches_scipys_curve_fit():
    rng = np.random.default_rng(1)
    y = 2.0 * np.exp(-1.5 * T) + rng.normal(0.0, 0.02, T.size)
    fit = mt.least_squares(lambda p: p[0] * np.exp(-p[1] * T) - y,
                           parameters=[("a", 1.0, 0.1, 10.0), ("k", 0.5, 0.01, 5.0)])
    assert fit["names"] == ["a", "k"] and fit["termination"] in ("converged", "orthogonal")
    assert fit["identifiable"] and not any(fit["at_bound"])
    optimize = pytest.importorskip("scipy.optimize", reason="scipy does not install on this machine")
    values, covariance = optimize.curve_fit(lambda t, a, k: a * np.exp(-k * t), T, y, p0=[1.0, 0.5])
    np.testing.assert_allclose(fit["values"], values, rtol=1e-7)
    np.testing.assert_allclose(fit["standard_errors"], np.sqrt(np.diag(covariance)), rtol=1e-4)
    assert fit["rms"] == pytest.approx(np.sqrt(np.mean((values[0] * np.exp(-values[1] * T) - y) ** 2)), rel=1e-8)
    assert fit["jacobian"].shape == (T.size, 2)


def test_a_prior_pulls_as_by_hand_and_a_bound_holds():
    y = np.array([1.0, 2.0, 3.0, 6.0])
    # r = p - y_i and the prior (p - 5)/0.5: p = (sum y + 5/0.25) / (n + 1/0.25) = 32/8.
    fit = mt.least_squares(lambda p: p[0] - y, parameters=[("p", 0.0, -10.0, 10.0)], priors={"p": (5.0, 0.5)})
    assert fit["values"][0] == pytest.approx(4.0, rel=1e-8)
    bounded = mt.least_squares(lambda p: p[0] - y, parameters=[("p", 0.0, -10.0, 2.0)])
    assert bounded["values"][0] == pytest.approx(2.0, abs=1e-5) and bounded["at_bound"] == [True]
    with pytest.raises(ValueError, match="prior `q`"):
        mt.least_squares(lambda p: p[0] - y, parameters=[("p", 0.0, -10.0, 10.0)], priors={"q": (5.0, 0.5)})
    with pytest.raises(ValueError, match="start"):
        mt.least_squares(lambda p: p[0] - y, parameters=[("p", 20.0, -10.0, 10.0)])


def test_the_models_exception_is_raised_as_it_was():
    calls = []

    def model(p):
        calls.append(p.copy())
        if len(calls) > 3:
            raise ZeroDivisionError("the model's own")
        return p - 1.0

    with pytest.raises(ZeroDivisionError, match="the model's own"):
        mt.least_squares(model, parameters=[("a", 0.5, 0.0, 2.0), ("b", 0.5, 0.0, 2.0)])
    with pytest.raises(ValueError, match="returned 3 values"):
        mt.least_squares(lambda p: np.zeros(2 if p[0] == 0.5 else 3), parameters=[("a", 0.5, 0.0, 2.0)])


def synthetic_trials():
    """Two pedalling conditions of one subject, the force measured without noise."""
    out = []
    for k, (cadence, torque) in enumerate([(60.0, 30.0), (100.0, 20.0)]):
        t = mt.synthetic_trial(subject=4, muscle="MG", cadence_rpm=cadence, crank_torque=torque, seed=20 + k,
                               noise="none")
        out.append(t)
    return out


def test_calibrate_and_cross_validate_recover_f_max():
    data = synthetic_trials()
    true_f_max, l0 = data[0]["max_isometric_force"], data[0]["fascicle_slack_length"]

    def predict(p, k):
        muscle = mt.OneElementThesisMuscle(max_isometric_force=p[0], fascicle_slack_length=l0)
        t = data[k]
        return [muscle.force_trial(fascicle_length=t["fascicle_length"], pennation=t["pennation"],
                                   activation=t["activation_total"], sample_interval=t["sample_interval"])]

    trials = [dict(name=f"condition {k}", measured=[dict(name="force", values=predict([true_f_max], k)[0],
                                                         weight=1.0 / 10.0, scale=true_f_max)])
              for k in range(len(data))]
    parameters = [("max_isometric_force", 0.6 * true_f_max, 100.0, 5000.0)]
    result = mt.calibrate(predict, parameters=parameters, trials=trials, starts=2)
    assert result["fit"]["values"][0] == pytest.approx(true_f_max, rel=1e-8)
    assert [s["trial"] for s in result["scores"]] == ["condition 0", "condition 1"]
    assert all(s["r_squared"] == pytest.approx(1.0) and s["normalized_rmse"] < 1e-8 for s in result["scores"])
    assert len(result["starts"]) == 2
    cv = mt.cross_validate(predict, parameters=parameters, trials=trials, training=[0])
    assert cv["calibration"]["fit"]["values"][0] == pytest.approx(true_f_max, rel=1e-8)
    assert [s["trial"] for s in cv["held_out"]] == ["condition 1"] and cv["held_out"][0]["rmse"] < 1e-6
    with pytest.raises(ValueError, match="1 series|2 series"):
        mt.calibrate(lambda p, k: predict(p, k) * 2, parameters=parameters, trials=trials)
    with pytest.raises(KeyError):
        mt.calibrate(lambda p, k: {}["missing"], parameters=parameters, trials=trials)
    with pytest.raises(ValueError, match="trial 0 has no `measured`"):
        mt.calibrate(predict, parameters=parameters, trials=[dict(name="x")])
