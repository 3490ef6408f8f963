"""MuJoCo's muscle from Python, against the mujoco package itself (tests/cross_validation.rs
compares the crate with committed tables; this repeats it live)."""

import pickle

import numpy as np
import pytest

import musculotendon as mt

mujoco = pytest.importorskip("mujoco", reason="the mujoco package does not install on this machine")

SETS = [
    dict(prm=None, lengthrange=[0.20, 0.26], acc0=25.0),
    dict(prm=[0.6, 1.2, 1179.0, 200.0, 0.4, 1.8, 7.5, 1.0, 1.5], lengthrange=[0.04, 0.08], acc0=10.0),
]
DEFAULT_PRM = [0.75, 1.05, -1.0, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2]


@pytest.mark.parametrize("params", SETS)
def test_gain_bias_and_force_match_mujoco(params):
    muscle = mt.MujocoMuscle(**params)
    prm = np.array(params["prm"] or DEFAULT_PRM)
    lr = np.array(params["lengthrange"])
    rng = np.random.default_rng(4)
    span = lr[1] - lr[0]
    length = rng.uniform(lr[0] - 0.5 * span, lr[1] + 0.5 * span, 500)
    velocity = rng.uniform(-2.0, 2.0, 500)
    activation = rng.uniform(0.0, 1.0, 500)
    gain = [mujoco.mju_muscleGain(l, v, lr, params["acc0"], prm) for l, v in zip(length, velocity)]
    bias = [mujoco.mju_muscleBias(l, lr, params["acc0"], prm) for l in length]
    np.testing.assert_allclose(muscle.gain(length=length, velocity=velocity), gain, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(muscle.bias(length), bias, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(muscle.actuator_force(length=length, velocity=velocity, activation=activation),
                               np.array(gain) * activation + np.array(bias), rtol=1e-12, atol=1e-9)
    back = pickle.loads(pickle.dumps(muscle))
    np.testing.assert_array_equal(back.bias(length), muscle.bias(length))


def test_mujoco_errors():
    with pytest.raises(ValueError):
        mt.MujocoMuscle(lengthrange=[0.3, 0.2], acc0=10.0)
    muscle = mt.MujocoMuscle(lengthrange=[0.2, 0.26], acc0=25.0)
    with pytest.raises(ValueError, match="velocity"):
        muscle.gain(length=np.full(3, 0.22), velocity=np.zeros(2))
    with pytest.raises(ValueError, match="not finite"):
        muscle.bias(np.array([0.22, np.nan]))


@pytest.mark.parametrize("dynprm", [None, [0.02, 0.06, 0.0], [0.01, 0.04, 0.3]])
def test_activation_dynamics_match_mujoco(dynprm):
    dynamics = mt.MujocoActivation(dynprm=dynprm)
    prm = np.array(dynprm or [0.01, 0.04, 0.0])
    assert dynamics.dynprm == list(prm)
    rng = np.random.default_rng(7)
    activation = rng.uniform(-0.1, 1.1, 400)
    control = rng.uniform(-0.2, 1.2, 400)
    expected = [mujoco.mju_muscleDynamics(u, a, prm) for u, a in zip(control, activation)]
    np.testing.assert_allclose(dynamics.derivative(activation=activation, excitation=control), expected,
                               rtol=1e-12, atol=1e-9)
    # A series against MuJoCo's explicit Euler steps of the same derivative at 0.1 ms: the
    # crate's step (exact for τ frozen over the step) agrees to O(Δt) overall.
    dt = 1e-4
    t = np.arange(0.0, 0.3, dt)
    excitation = 0.5 + 0.45 * np.sin(2 * np.pi * 4 * t)
    a = np.empty_like(t)
    a[0] = 0.1
    for k in range(1, len(t)):
        a[k] = a[k - 1] + dt * mujoco.mju_muscleDynamics(excitation[k - 1], a[k - 1], prm)
    ours = dynamics.activation(excitation, sample_interval=dt, initial_activation=0.1)
    assert np.max(np.abs(ours - a)) < 5e-3
    back = pickle.loads(pickle.dumps(dynamics))
    np.testing.assert_array_equal(back.activation(excitation, sample_interval=dt, initial_activation=0.1), ours)
    with pytest.raises(ValueError):
        mt.MujocoActivation(dynprm=[0.0, 0.04, 0.0])
