"""Every class of the package pickles (Dask tasks carry them): rebuilt through its
validating constructor with the same parameters, so pickling the copy gives the same bytes
and it computes the same results. A class added without an example here fails the test."""

import inspect
import pickle

import numpy as np
import pytest

import musculotendon as mt

EXAMPLES = {
    "OneElementThesisMuscle": lambda: mt.OneElementThesisMuscle(max_isometric_force=1179.0,
                                                                fascicle_slack_length=0.055),
    "TwoElementThesisMuscle": lambda: mt.TwoElementThesisMuscle(max_isometric_force=1179.0,
                                                                fascicle_slack_length=0.055),
    "ZajacActivation": lambda: mt.ZajacActivation(time_constant=0.04, deactivation_ratio=0.6),
    "MujocoActivation": lambda: mt.MujocoActivation(dynprm=[0.02, 0.05, 0.1]),
    "FirstOrderActivation": lambda: mt.FirstOrderActivation(activation_time_constant=0.015,
                                                            deactivation_time_constant=0.05),
    "DeGrooteActivation": lambda: mt.DeGrooteActivation(smoothing=5.0),
    "EmgToActivation": lambda: mt.EmgToActivation(delay=0.02, c1=-0.5, c2=-0.3, shape="piecewise",
                                                  shape_factor=0.08),
    "MujocoMuscle": lambda: mt.MujocoMuscle(lengthrange=[0.2, 0.26], acc0=25.0),
    "ThesisTendon": lambda: mt.ThesisTendon(slack_length=0.1951, stiffness=165e3),
    "PennationModel": lambda: mt.PennationModel.constant_volume(compliance=0.05, shape_factor=0.5),
    "DeGrooteUnit": lambda: mt.DeGrooteUnit(max_isometric_force=1000.0, optimal_fiber_length=0.1,
                                            tendon_slack_length=0.2, ignore_tendon_compliance=True),
    "Millard2012Unit": lambda: mt.Millard2012Unit(max_isometric_force=1000.0, optimal_fiber_length=0.1,
                                                  tendon_slack_length=0.2,
                                                  force_velocity={"eccentric_curviness": 0.8}),
    "Thelen2003Unit": lambda: mt.Thelen2003Unit(max_isometric_force=1000.0, optimal_fiber_length=0.1,
                                                tendon_slack_length=0.2, Af=0.3),
    "RigidTendonUnit": lambda: mt.RigidTendonUnit(max_isometric_force=900.0, optimal_fiber_length=0.09,
                                                  tendon_slack_length=0.22, pennation_angle_at_optimal=0.1),
    "ThesisUnit": lambda: mt.ThesisUnit(subject=3, fascicle_slack_length=0.05, pennation_angle_at_optimal=0.35),
    "ThesisTwoElementUnit": lambda: mt.ThesisTwoElementUnit(subject=3, fascicle_slack_length=0.05,
                                                            pennation_angle_at_optimal=0.35),
}


def test_every_class_has_an_example():
    classes = {n for n in mt.__all__ if inspect.isclass(getattr(mt, n))}
    assert classes == set(EXAMPLES)


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_a_pickled_copy_is_the_same_object(name):
    original = EXAMPLES[name]()
    copy = pickle.loads(pickle.dumps(original))
    assert type(copy) is type(original)
    assert pickle.dumps(copy) == pickle.dumps(original)
    assert repr(copy) == repr(original) and "object at 0x" not in repr(original)


def test_a_pickled_unit_simulates_alike():
    unit = EXAMPLES["Millard2012Unit"]()
    t = np.arange(200) * 1e-3
    kwargs = dict(mtu_length=0.3 + 0.01 * np.sin(6.0 * t), excitation=np.full(t.size, 0.4), sample_interval=1e-3,
                  initial_activation=0.4, start="at_rest")
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(unit)).simulate(**kwargs)["tendon_force"],
                                  unit.simulate(**kwargs)["tendon_force"])
