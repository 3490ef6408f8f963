"""Chapter 2's Achilles tendon pipeline from Python (2.2.2-2.2.5, Eq. 2-1, 2-2): the tendon's
length in 3D, its stiffness and two-segment fit, the EMG-scaled force, the checks against
inverse dynamics (with Fisher's test against scipy's) and the sensitivity analysis, each
against values computed by hand from the equation it implements."""

import numpy as np
import pytest

import musculotendon as mt

TS = ("medial_gastrocnemius", "lateral_gastrocnemius", "soleus")


def triceps(mg, lg, sol):
    return dict(zip(TS, (mg, lg, sol)))


def test_tendon_length_in_3d_by_hand():
    n = 3
    # The probe's triad: origin o, x towards o + (0, 1, 0) (the lab's y), in-plane point
    # o + (-1, 0, 0), so z = x × (in_plane − o) = (0, 1, 0) × (−1, 0, 0) = (0, 0, 1) and
    # y = z × x = (−1, 0, 0). The calibration shifts the image 1 cm along the probe's z.
    origin = np.tile([0.1, 0.0, 0.3], (n, 1))
    calibration = np.eye(4)
    calibration[2, 3] = 0.01
    image = np.array([[0.02, 0.0], [0.0, 0.03], [0.01, 0.01]])
    marker = np.tile([0.1, -0.2, 0.012], (n, 1))
    lengths = mt.tendon_length_3d(calcaneus_marker=marker, outward=[0.0, 0.0, 2.0], marker_height=0.008,
                                  skin_thickness=0.002, probe_origin=origin, probe_on_x_axis=origin + [0, 1, 0],
                                  probe_in_plane=origin + [-1, 0, 0], calibration=calibration, mtj_image=image)
    # MTJ in the lab: o + u x + v y + 0.01 z; the insertion 10 mm below the marker.
    junction = origin + image[:, :1] * [0, 1, 0] + image[:, 1:] * [-1, 0, 0] + 0.01 * np.array([0, 0, 1])
    insertion = marker - [0, 0, 0.010]
    np.testing.assert_allclose(lengths, np.linalg.norm(junction - insertion, axis=1), rtol=1e-14)
    with pytest.raises(ValueError, match="not a rotation"):
        bad = calibration.copy()
        bad[0, 0] = 2.0
        mt.tendon_length_3d(calcaneus_marker=marker, outward=[0, 0, 1], marker_height=0.0, skin_thickness=0.0,
                            probe_origin=origin, probe_on_x_axis=origin + [0, 1, 0],
                            probe_in_plane=origin + [-1, 0, 0], calibration=bad, mtj_image=image)
    with pytest.raises(ValueError, match="frame 1"):
        collinear = origin + [[-1, 0, 0], [0, 2, 0], [-1, 0, 0]]
        mt.tendon_length_3d(calcaneus_marker=marker, outward=[0, 0, 1], marker_height=0.0, skin_thickness=0.0,
                            probe_origin=origin, probe_on_x_axis=origin + [0, 1, 0], probe_in_plane=collinear,
                            calibration=calibration, mtj_image=image)


def test_stiffness_of_ramps_and_the_two_segment_fit_recover_the_tendon():
    # Eq. 2-1: the thesis tendon (toe of Table 2-1, then 165 N/mm from 195.1 mm).
    tendon = mt.ThesisTendon(slack_length=0.1951, stiffness=165e3)
    lengths = np.linspace(0.1951, 0.21, 400)
    force = tendon.force(lengths)
    fit = mt.two_segment_fit(length=lengths, force=force)
    assert fit["linear_stiffness"] == pytest.approx(165e3, rel=1e-9)
    assert fit["linear"]["r_squared"] == pytest.approx(1.0)
    assert fit["toe_start_length"] < fit["linear_start_length"]
    # Ramps: the linear region read from 120 N to 95 % of each ramp's peak.
    ramps = []
    for peak in (1500.0, 2500.0):
        f = np.concatenate([np.linspace(0.0, peak, 300), np.full(50, peak)])
        ramps.append((0.19 + f / 180e3, f))
    stiffness = mt.isometric_stiffness(ramps)
    assert stiffness["stiffness"] == pytest.approx(180e3, rel=1e-9)
    assert len(stiffness["per_ramp"]) == 2 and stiffness["per_ramp"][0]["points"] > 100
    with pytest.raises(ValueError):
        mt.isometric_stiffness([])


def test_eq_2_2_and_the_force_it_scales():
    fractions = mt.pcsa_fractions(triceps(25.0, 12.0, 63.0))
    assert fractions == pytest.approx(triceps(0.25, 0.12, 0.63))
    assert mt.pcsa(volume=3e-4, optimal_fiber_length=0.05) == pytest.approx(6e-3)
    e = triceps(0.6, 0.5, 0.3)
    c_e = mt.emg_scale_factor(excitations=e, pcsa_fractions=fractions)
    assert c_e == pytest.approx((0.6 * 0.25 + 0.5 * 0.12 + 0.3 * 0.63) / 0.6, rel=1e-14)
    tendon = mt.ThesisTendon(slack_length=0.1951, stiffness=165e3)
    lengths = np.array([0.19, 0.2, 0.205])
    np.testing.assert_allclose(tendon.force(lengths, c_e=c_e), c_e * tendon.force(lengths), rtol=1e-15)
    assert mt.muscle_specific_stiffness(total_linear_stiffness=165e3, max_isometric_force_muscle=1000.0,
                                        max_isometric_force_triceps_surae=5000.0) == pytest.approx(33e3)
    with pytest.raises(ValueError, match="soleus"):
        mt.emg_scale_factor(excitations={"medial_gastrocnemius": 0.5, "lateral_gastrocnemius": 0.5},
                            pcsa_fractions=fractions)
    with pytest.raises(ValueError, match="sum"):
        mt.emg_scale_factor(excitations=e, pcsa_fractions=triceps(0.5, 0.5, 0.5))


def test_moments_against_inverse_dynamics():
    fractions = triceps(0.25, 0.12, 0.63)
    arms = triceps(0.05, 0.048, 0.045)
    r = mt.effective_moment_arm(moment_arms=arms, pcsa_fractions=fractions)
    assert r == pytest.approx(0.25 * 0.05 + 0.12 * 0.048 + 0.63 * 0.045, rel=1e-14)
    series = mt.effective_moment_arm(moment_arms={k: np.full(4, v) for k, v in arms.items()},
                                     pcsa_fractions=fractions)
    np.testing.assert_allclose(series, np.full(4, r), rtol=1e-14)
    force = np.array([0.0, 1000.0, 3000.0, 500.0])
    moment = mt.tendon_moment(force=force, moment_arm=series)
    np.testing.assert_allclose(moment, force * r, rtol=1e-14)
    ratio = mt.peak_moment_ratio(tendon_moment=moment, net_ankle_moment=[0.0, 60.0, 150.0, 20.0])
    assert ratio == pytest.approx(3000.0 * r / 150.0)
    assert mt.meets_moment_criterion(0.81) and mt.meets_moment_criterion(1.01)
    assert not mt.meets_moment_criterion(0.80) and not mt.meets_moment_criterion(0.5, share=0.91, tolerance=0.1)


def test_fisher_exact_is_scipys():
    # Fisher's tea-tasting table: p = 34/70.
    assert mt.fisher_exact(3, 1, 1, 3) == pytest.approx(34 / 70, rel=1e-12)
    stats = pytest.importorskip("scipy.stats", reason="scipy does not install on this machine")
    for table in [(9, 1, 4, 6), (8, 2, 1, 9), (0, 10, 3, 7), (5, 5, 5, 5)]:
        a, b, c, d = table
        assert mt.fisher_exact(*table) == pytest.approx(stats.fisher_exact([[a, b], [c, d]])[1], rel=1e-9)
    with pytest.raises(ValueError):
        mt.fisher_exact(0, 0, 0, 0)


def test_onset_and_sensitivity_by_hand():
    # One crank cycle: the tendon stretches past its slack length from 315° to 240°.
    crank = np.radians(np.arange(0.0, 360.0, 1.0))
    length = 0.1951 + 0.006 * np.cos(crank - np.radians(97.5)) + 0.0015
    tendon = mt.ThesisTendon(slack_length=0.1951, stiffness=165e3)
    onset = mt.force_onset_angle(crank_angle=crank, tendon_length=length, slack_length=0.1951)
    # cos(θ − 97.5°) = −0.25 on the rise: θ = 97.5° − acos(−0.25) + 360°.
    assert np.degrees(onset) == pytest.approx(97.5 - np.degrees(np.arccos(-0.25)) + 360.0, abs=0.01)
    slack, stiffness = np.array([-0.01, 0.0, 0.01]), np.array([-0.1, 0.0, 0.1])
    result = mt.sensitivity(tendon, crank_angle=crank, tendon_length=length, slack_changes=slack,
                            stiffness_changes=stiffness)
    baseline = tendon.force(length).max()
    assert result["baseline_peak_force"] == pytest.approx(baseline, rel=1e-12)
    for i, s in enumerate(slack):
        for j, k in enumerate(stiffness):
            changed = mt.ThesisTendon(slack_length=0.1951 * (1 + s), stiffness=165e3 * (1 + k))
            expected = changed.force(length).max() / baseline - 1.0
            assert result["peak_force_change"][i, j] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert result["onset_shift"][1] == 0.0 and result["onset_shift"][2] > 0.0  # a longer slack: a later onset
