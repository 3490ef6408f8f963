"""OpenSim's De Groote curves from Python, against the `opensim` package itself (the
comparison tests/cross_validation.rs makes from committed tables, repeated live)."""

import numpy as np
import pytest

import musculotendon as mt

osim = pytest.importorskip("opensim", reason="the opensim package does not install on this machine")


@pytest.fixture(scope="module")
def muscles():
    default = osim.DeGrooteFregly2016Muscle()
    wide = osim.DeGrooteFregly2016Muscle()
    wide.set_active_force_width_scale(1.5)
    wide.set_passive_fiber_strain_at_one_norm_force(0.4)
    wide.set_tendon_strain_at_one_norm_force(0.1)
    for m in (default, wide):
        m.finalizeFromProperties()
    return default, wide


def test_force_length_curves_match_opensim(muscles):
    default, wide = muscles
    x = np.linspace(0.0, 2.2, 221)
    np.testing.assert_allclose(mt.de_groote_active_force_length(x),
                               [default.calcActiveForceLengthMultiplier(v) for v in x], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(mt.de_groote_active_force_length(x, width_scale=1.5),
                               [wide.calcActiveForceLengthMultiplier(v) for v in x], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(mt.de_groote_passive_force_length(x),
                               [default.calcPassiveForceMultiplier(v) for v in x], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(mt.de_groote_passive_force_length(x, strain_at_one_norm_force=0.4),
                               [wide.calcPassiveForceMultiplier(v) for v in x], rtol=1e-12, atol=1e-15)


def test_force_velocity_and_tendon_match_opensim(muscles):
    default, wide = muscles
    v = np.linspace(-1.2, 1.2, 241)
    np.testing.assert_allclose(mt.de_groote_force_velocity(v),
                               [osim.DeGrooteFregly2016Muscle.calcForceVelocityMultiplier(x) for x in v],
                               rtol=1e-12, atol=1e-15)
    lt = np.linspace(0.95, 1.1, 151)
    np.testing.assert_allclose(mt.de_groote_tendon_force(lt), [default.calcTendonForceMultiplier(x) for x in lt],
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(mt.de_groote_tendon_force(lt, strain_at_one_norm_force=0.1),
                               [wide.calcTendonForceMultiplier(x) for x in lt], rtol=1e-12, atol=1e-15)


def test_bad_parameters_are_value_errors():
    with pytest.raises(ValueError):
        mt.de_groote_active_force_length(np.ones(2), width_scale=-1.0)
    with pytest.raises(ValueError):
        mt.de_groote_tendon_force(np.ones(2), strain_at_one_norm_force=0.0)


def test_millard_curves_match_opensim():
    # The crate's Bézier inversions agree with OpenSim's to 1e-12 relative plus 100 ε |dy/dx|
    # (tests/cross_validation.rs); 1e-11 absolute covers both here.
    x = np.linspace(0.3, 2.0, 171)
    active = osim.ActiveForceLengthCurve()
    np.testing.assert_allclose(mt.millard_active_force_length(x), [active.calcValue(v) for v in x], atol=1e-11)
    custom = osim.ActiveForceLengthCurve(0.5, 0.8, 1.6, 0.5, 0.0)
    np.testing.assert_allclose(
        mt.millard_active_force_length(x, min_norm_active_fiber_length=0.5, transition_norm_fiber_length=0.8,
                                       max_norm_active_fiber_length=1.6, shallow_ascending_slope=0.5,
                                       minimum_value=0.0),
        [custom.calcValue(v) for v in x], atol=1e-11)
    passive = osim.FiberForceLengthCurve()
    np.testing.assert_allclose(mt.millard_fiber_force_length(x), [passive.calcValue(v) for v in x], atol=1e-11)
    v = np.linspace(-1.0, 1.0, 201)
    velocity = osim.ForceVelocityCurve()
    np.testing.assert_allclose(mt.millard_force_velocity(v), [velocity.calcValue(u) for u in v], atol=1e-11)
    lt = np.linspace(0.98, 1.06, 161)
    tendon = osim.TendonForceLengthCurve()
    np.testing.assert_allclose(mt.millard_tendon_force_length(lt), [tendon.calcValue(u) for u in lt], atol=1e-11)


def test_millard_curves_with_their_other_parameters_match_opensim():
    # Every property of the four curves, set away from its default, through OpenSim's
    # constructors of the same curves.
    x = np.linspace(0.9, 1.8, 91)
    passive = osim.FiberForceLengthCurve(0.05, 0.6, 0.3, 3.0, 0.6)
    np.testing.assert_allclose(
        mt.millard_fiber_force_length(x, strain_at_zero_force=0.05, strain_at_one_norm_force=0.6,
                                      stiffness_at_low_force=0.3, stiffness_at_one_norm_force=3.0, curviness=0.6),
        [passive.calcValue(v) for v in x], atol=1e-11)
    u = np.linspace(-1.0, 1.0, 101)
    velocity = osim.ForceVelocityCurve(0.05, 0.2, 4.0, 0.1, 0.2, 1.5, 0.5, 0.8)
    np.testing.assert_allclose(
        mt.millard_force_velocity(u, concentric_slope_at_vmax=0.05, concentric_slope_near_vmax=0.2,
                                  isometric_slope=4.0, eccentric_slope_at_vmax=0.1, eccentric_slope_near_vmax=0.2,
                                  max_eccentric_velocity_force_multiplier=1.5, concentric_curviness=0.5,
                                  eccentric_curviness=0.8),
        [velocity.calcValue(v) for v in u], atol=1e-11)
    lt = np.linspace(0.99, 1.07, 81)
    tendon = osim.TendonForceLengthCurve(0.06, 30.0, 0.6, 0.4)
    np.testing.assert_allclose(
        mt.millard_tendon_force_length(lt, strain_at_one_norm_force=0.06, stiffness_at_one_norm_force=30.0,
                                       norm_force_at_toe_end=0.6, curviness=0.4),
        [tendon.calcValue(v) for v in lt], atol=1e-11)


def test_a_misspelt_or_incomplete_curve_parameter_is_a_value_error():
    with pytest.raises(ValueError, match="has no parameter `strain`"):
        mt.millard_tendon_force_length([1.0], strain=0.1)
    # OpenSim computes the shape's three properties together; the crate takes all or none.
    with pytest.raises(ValueError, match="`stiffness_at_one_norm_force` is missing"):
        mt.millard_tendon_force_length([1.0], curviness=0.1)
    with pytest.raises(ValueError, match="`force_velocity`|ForceVelocityCurve"):
        mt.Millard2012Unit(max_isometric_force=1000.0, optimal_fiber_length=0.1, tendon_slack_length=0.2,
                           force_velocity={"max_contraction_velocity": 5.0})
