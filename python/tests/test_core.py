"""The binding against the crate: the values the Rust tests pin (thesis equations and
hand computations), the crate's errors as Python exceptions, pickling, threads."""

import pickle
import threading

import numpy as np
import pytest

import musculotendon as mt


def test_curves_match_the_thesis_equations():
    # Eq. 3-4 (Otten), as the crate's figure 1-3 prints: F_a(0.5) = 0.263, F_a(1) = 1.
    fa = mt.otten_force_length(np.array([0.5, 1.0]))
    assert fa[0] == pytest.approx(0.263, abs=5e-4)
    assert fa[1] == pytest.approx(1.0, abs=1e-12)
    # Eq. 3-5/3-6: the passive curve is 0 up to l0 and 0.65 at 1.5 l0.
    fp = mt.passive_force_length(np.array([1.0, 1.5]))
    assert fp[0] == pytest.approx(0.0, abs=1e-12)
    assert fp[1] == pytest.approx(0.65, abs=1e-12)
    # Eq. 3-7: isometric force is 1 for every element; shortening lowers it.
    for element in ("one", "slow", "fast"):
        fv = mt.hill_force_velocity(np.array([0.0, -1.0]), element=element)
        assert fv[0] == pytest.approx(1.0, abs=1e-12)
        assert 0.0 < fv[1] < 1.0


def test_non_contiguous_arrays_read_like_contiguous_ones():
    x = np.linspace(0.4, 1.8, 40)
    assert np.array_equal(mt.otten_force_length(x[::2]), mt.otten_force_length(np.ascontiguousarray(x[::2])))


def test_the_muscle_force_is_the_eq_3_1_product():
    m = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
    n = 5
    length = np.linspace(0.045, 0.065, n)
    velocity = np.linspace(-0.2, 0.1, n)
    pennation = np.full(n, 0.35)
    activation = np.linspace(0.0, 1.0, n)
    f = m.force(fascicle_length=length, fascicle_velocity=velocity, pennation=pennation, activation=activation)
    # F = F_max (a F_a F_v + F_p) cos β (Eq. 3-1), from the curves the module exposes.
    l_hat, v_hat = length / 0.055, velocity / 0.055
    expected = 1179.0 * (
        activation * mt.otten_force_length(l_hat) * mt.hill_force_velocity(v_hat, element="one")
        + mt.passive_force_length(l_hat)
    ) * np.cos(pennation)
    np.testing.assert_allclose(f, expected, rtol=1e-9)


def test_bad_input_raises_value_error_naming_the_sample():
    m = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
    ok = np.full(3, 0.05)
    with pytest.raises(ValueError, match="activation"):
        m.force(fascicle_length=ok, fascicle_velocity=np.zeros(3), pennation=np.zeros(3),
                activation=np.array([0.1, 1.5, 0.2]))
    with pytest.raises(ValueError):
        m.force(fascicle_length=ok, fascicle_velocity=np.zeros(2), pennation=np.zeros(3), activation=np.zeros(3))
    # F_max and l0 swapped (or l0 in mm) is caught by the constructor.
    with pytest.raises(ValueError, match="fascicle_slack_length"):
        mt.OneElementThesisMuscle(max_isometric_force=0.055, fascicle_slack_length=1179.0)
    with pytest.raises(ValueError, match="element"):
        mt.hill_force_velocity(np.zeros(2), element="medium")
    with pytest.raises(ValueError):
        mt.r_squared(predicted=np.ones(4), reference=np.ones(4))  # zero variance
    with pytest.raises(TypeError):
        mt.OneElementThesisMuscle(1179.0, 0.055)  # keywords only


def test_metrics():
    x = np.linspace(0.0, 1.0, 11)
    assert mt.r_squared(predicted=2.0 * x + 1.0, reference=x) == pytest.approx(1.0, abs=1e-12)
    assert mt.rmse(predicted=x + 0.5, reference=x) == pytest.approx(0.5, abs=1e-12)


def test_muscles_pickle_through_the_constructor():
    m = mt.OneElementThesisMuscle(max_isometric_force=900.0, fascicle_slack_length=0.06)
    back = pickle.loads(pickle.dumps(m))
    assert (back.max_isometric_force, back.fascicle_slack_length) == (900.0, 0.06)
    assert repr(back) == repr(m)


def test_threads_run_the_kernel_concurrently_and_agree():
    m = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
    rng = np.random.default_rng(1)
    n = 200_000
    states = dict(
        fascicle_length=rng.uniform(0.03, 0.08, n),
        fascicle_velocity=rng.uniform(-0.3, 0.3, n),
        pennation=rng.uniform(0.0, 0.6, n),
        activation=rng.uniform(0.0, 1.0, n),
    )
    serial = m.force(**states)
    results = [None] * 4

    def run(i):
        results[i] = m.force(**states)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, serial)


def test_array_likes_convert_and_out_is_filled_in_place():
    m = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
    states = dict(fascicle_length=[0.05, 0.06], fascicle_velocity=[0.0, -0.1], pennation=[0.3, 0.3],
                  activation=np.array([0.5, 1.0], dtype=np.float32))
    from_lists = m.force(**states)
    as_arrays = m.force(**{k: np.asarray(v, dtype=np.float64) for k, v in states.items()})
    np.testing.assert_array_equal(from_lists, as_arrays)
    out = np.empty(2)
    assert m.force(**states, out=out) is out
    np.testing.assert_array_equal(out, from_lists)
    with pytest.raises(ValueError, match="out"):
        m.force(**states, out=np.empty(3))
    with pytest.raises(ValueError, match="out"):
        m.force(**states, out=np.empty(4)[::2])
    with pytest.raises(ValueError, match="one-dimensional"):
        mt.otten_force_length(np.ones((2, 2)))
    with pytest.raises(ValueError):  # numpy's own message: "could not convert string to float"
        mt.otten_force_length(["a", "b"])


def test_two_element_force_is_the_eq_3_2_sum():
    m = mt.TwoElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
    n = 6
    length = np.linspace(0.045, 0.065, n)
    velocity = np.linspace(-0.3, 0.1, n)
    pennation = np.full(n, 0.3)
    slow = np.linspace(0.0, 0.6, n)
    fast = np.linspace(0.4, 0.0, n)
    f = m.force(fascicle_length=length, fascicle_velocity=velocity, pennation=pennation,
                slow_activation=slow, fast_activation=fast)
    l_hat, v_hat = length / 0.055, velocity / 0.055
    fa = mt.otten_force_length(l_hat)
    expected = 1179.0 * (
        # c1 = 2 scales the fast element (Eq. 3-2, THESIS_FAST_SCALE).
        fa * (slow * mt.hill_force_velocity(v_hat, element="slow")
              + 2.0 * fast * mt.hill_force_velocity(v_hat, element="fast"))
        + mt.passive_force_length(l_hat)
    ) * np.cos(pennation)
    np.testing.assert_allclose(f, expected, rtol=1e-9)
    assert pickle.loads(pickle.dumps(m)).max_isometric_force == 1179.0


def test_zajac_activation_matches_table_3_3():
    # A step of full excitation: after one time constant activation is 1 - 1/e (Eq. 3-10).
    dt = 0.0005
    for dynamics, tau in [(mt.ZajacActivation.slow(), 0.045), (mt.ZajacActivation.fast(), 0.025),
                          (mt.ZajacActivation.total(), 0.035)]:
        a = dynamics.activation(np.ones(400), sample_interval=dt)
        assert dynamics.time_constant == pytest.approx(tau)
        assert a[round(tau / dt)] == pytest.approx(1.0 - np.exp(-1.0), abs=1e-6)
        back = pickle.loads(pickle.dumps(dynamics))
        assert (back.time_constant, back.deactivation_ratio) == (dynamics.time_constant, dynamics.deactivation_ratio)
    # Eq. 3-10 by hand: da/dt = (u - (beta + (1 - beta) u) a) / tau; tau 35 ms and beta = 0.5
    # at a = 0.2, u = 0.7: (0.7 - 0.85 * 0.2) / 0.035 = 15.142857...
    total = mt.ZajacActivation(time_constant=0.035, deactivation_ratio=0.5)
    np.testing.assert_allclose(total.derivative(activation=[0.2], excitation=[0.7]), [0.53 / 0.035], rtol=1e-14)
    with pytest.raises(ValueError, match="excitation"):
        total.derivative(activation=[0.2, 0.3], excitation=[0.7])
    with pytest.raises(ValueError, match="excitation"):
        mt.ZajacActivation.total().activation(np.array([0.2, 1.2]), sample_interval=dt)
    with pytest.raises(ValueError):
        mt.ZajacActivation(time_constant=-1.0, deactivation_ratio=0.5)
    with pytest.raises(ValueError):
        mt.ZajacActivation.total().activation(np.ones(3), sample_interval=0.0)


def test_trial_forces_use_periodic_central_differences():
    t = mt.synthetic_trial(subject=1, muscle="MG", cadence_rpm=80.0, crank_torque=26.0, seed=3)
    dt = t["sample_interval"]
    m = mt.OneElementThesisMuscle(max_isometric_force=t["max_isometric_force"],
                                  fascicle_slack_length=t["fascicle_slack_length"])
    l, b, a = t["measured_fascicle_length"], t["measured_pennation"], t["measured_activation_total"]
    velocity = (np.roll(l, -1) - np.roll(l, 1)) / (2.0 * dt)
    np.testing.assert_allclose(
        m.force_trial(fascicle_length=l, pennation=b, activation=a, sample_interval=dt),
        m.force(fascicle_length=l, fascicle_velocity=velocity, pennation=b, activation=a), rtol=1e-9)
    two = mt.TwoElementThesisMuscle(max_isometric_force=t["max_isometric_force"],
                                    fascicle_slack_length=t["fascicle_slack_length"])
    slow, fast = t["measured_activation_slow"], t["measured_activation_fast"]
    np.testing.assert_allclose(
        two.force_trial(fascicle_length=l, pennation=b, slow_activation=slow, fast_activation=fast, sample_interval=dt),
        two.force(fascicle_length=l, fascicle_velocity=velocity, pennation=b, slow_activation=slow,
                  fast_activation=fast), rtol=1e-9)
    with pytest.raises(ValueError):
        m.force_trial(fascicle_length=l, pennation=b, activation=a, sample_interval=-dt)
    with pytest.raises(ValueError, match="subject"):
        mt.synthetic_trial(subject=17, muscle="MG", cadence_rpm=80.0, crank_torque=26.0, seed=3)
    with pytest.raises(ValueError, match="muscle"):
        mt.synthetic_trial(subject=1, muscle="SOL", cadence_rpm=80.0, crank_torque=26.0, seed=3)


def test_the_tendon_and_the_slack_length():
    tendon = mt.ThesisTendon(slack_length=0.2, stiffness=165_000.0)
    f = tendon.force(np.array([0.19, 0.2, 0.21, 0.211]))
    assert f[0] == 0.0 and f[1] == 0.0
    assert (f[3] - f[2]) / 0.001 == pytest.approx(165_000.0, rel=1e-9)  # the linear region (Eq. 2-1)
    with pytest.raises(ValueError):
        tendon.force(np.array([0.2, np.nan]))
    with pytest.raises(ValueError):
        mt.ThesisTendon(slack_length=200.0, stiffness=165_000.0)  # mm for m
    crank = np.radians(np.arange(0.0, 720.0, 1.0)) % (2 * np.pi)
    length = 0.2 + 0.01 * np.sin(crank)
    assert mt.slack_length_from_cycling(crank_angle=crank, tendon_length=length) == pytest.approx(
        0.2 + 0.01 * np.sin(np.radians(310.0)), abs=1e-9)
    assert pickle.loads(pickle.dumps(tendon)).stiffness == 165_000.0


def test_wavelet_intensity_of_a_tone_is_its_mean_power():
    # A sinusoid of amplitude A at a wavelet's centre frequency has intensity A²/2 there
    # (src/emg/intensity.rs), away from the ends.
    fs = 2000.0
    probe = mt.wavelet_intensities(np.zeros(2000), sampling_rate=fs)
    centres = probe["centre_frequencies"]
    assert len(centres) == 11 and probe["intensity"].shape == (11, 2000)
    k = 5
    t = np.arange(4000) / fs
    out = mt.wavelet_intensities(0.002 * np.sin(2 * np.pi * centres[k] * t), sampling_rate=fs)
    middle = out["intensity"][k, 1500:2500]
    np.testing.assert_allclose(middle, 0.002 ** 2 / 2, rtol=0.02)
    assert int(np.argmax(out["intensity"][:, 2000])) == k
    np.testing.assert_allclose(out["total"], out["intensity"].sum(axis=0), rtol=1e-12)
    with pytest.raises(ValueError):
        mt.wavelet_intensities(np.zeros(100), sampling_rate=500.0)  # the top wavelet above Nyquist
    with pytest.raises(ValueError):
        mt.wavelet_intensities(np.array([0.0, np.nan] * 100), sampling_rate=fs)
