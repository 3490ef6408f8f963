"""Type stubs of the extension module (units in the docstrings; SI throughout)."""

from __future__ import annotations

import os

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

def otten_force_length(normalized_length: npt.ArrayLike, /) -> FloatArray:
    """Otten's active force-length curve (Eq. 3-4) at normalised fascicle lengths l / l0."""

def passive_force_length(normalized_length: npt.ArrayLike, /) -> FloatArray:
    """The thesis's quadratic passive force-length curve (Eq. 3-5, 3-6) at l / l0."""

def hill_force_velocity(normalized_velocity: npt.ArrayLike, /, *, element: str) -> FloatArray:
    """Hill's force-velocity curve (Eq. 3-7, 3-8) of element "one", "slow" or "fast",
    at v / l0 in 1/s (shortening negative)."""

def de_groote_active_force_length(normalized_length: npt.ArrayLike, /, *, width_scale: float = 1.0) -> FloatArray:
    """OpenSim DeGrooteFregly2016Muscle active force-length multiplier at l / l_opt."""

def de_groote_passive_force_length(
    normalized_length: npt.ArrayLike, /, *, strain_at_one_norm_force: float = 0.6
) -> FloatArray:
    """OpenSim DeGrooteFregly2016Muscle passive force multiplier at l / l_opt."""

def de_groote_force_velocity(velocity_over_vmax: npt.ArrayLike, /) -> FloatArray:
    """OpenSim DeGrooteFregly2016Muscle force-velocity multiplier at v / v_max (shortening negative)."""

def de_groote_tendon_force(
    normalized_tendon_length: npt.ArrayLike, /, *, strain_at_one_norm_force: float = 0.049
) -> FloatArray:
    """OpenSim DeGrooteFregly2016Muscle tendon force multiplier at l_T / l_slack."""

def millard_active_force_length(
    normalized_length: npt.ArrayLike,
    /,
    *,
    min_norm_active_fiber_length: float = 0.4441,
    transition_norm_fiber_length: float = 0.73,
    max_norm_active_fiber_length: float = 1.8123,
    shallow_ascending_slope: float = 0.8616,
    minimum_value: float = 0.1,
) -> FloatArray:
    """OpenSim ActiveForceLengthCurve (Millard 2012) at l / l_opt."""

def millard_fiber_force_length(
    normalized_length: npt.ArrayLike,
    /,
    *,
    strain_at_zero_force: float = 0.0,
    strain_at_one_norm_force: float = 0.7,
    stiffness_at_low_force: float = ...,
    stiffness_at_one_norm_force: float = ...,
    curviness: float = ...,
) -> FloatArray:
    """OpenSim FiberForceLengthCurve (Millard 2012) at l / l_opt; the last three (the shape)
    together or not at all (OpenSim computes them)."""

def millard_force_velocity(
    velocity_over_vmax: npt.ArrayLike,
    /,
    *,
    concentric_slope_at_vmax: float = 0.0,
    concentric_slope_near_vmax: float = 0.25,
    isometric_slope: float = 5.0,
    eccentric_slope_at_vmax: float = 0.0,
    eccentric_slope_near_vmax: float = 0.15,
    max_eccentric_velocity_force_multiplier: float = 1.4,
    concentric_curviness: float = 0.6,
    eccentric_curviness: float = 0.9,
) -> FloatArray:
    """OpenSim ForceVelocityCurve (Millard 2012) at v / v_max (shortening negative)."""

def millard_tendon_force_length(
    normalized_tendon_length: npt.ArrayLike,
    /,
    *,
    strain_at_one_norm_force: float = 0.049,
    stiffness_at_one_norm_force: float = ...,
    norm_force_at_toe_end: float = ...,
    curviness: float = ...,
) -> FloatArray:
    """OpenSim TendonForceLengthCurve (Millard 2012) at l_T / l_slack; the last three (the
    shape) together or not at all."""

def thelen_active_force_length(normalized_length: npt.ArrayLike, /, *, KshapeActive: float = 0.45) -> FloatArray:
    """OpenSim Thelen2003Muscle active force-length curve (a Gaussian) at l / l_opt."""

def thelen_passive_force_length(
    normalized_length: npt.ArrayLike, /, *, FmaxMuscleStrain: float = 0.6, KshapePassive: float = 5.0
) -> FloatArray:
    """OpenSim Thelen2003Muscle passive force-length curve at l / l_opt."""

def thelen_force_velocity(
    velocity_over_vmax: npt.ArrayLike,
    /,
    *,
    activation: npt.ArrayLike,
    Af: float = 0.25,
    Flen: float = 1.4,
    fv_linear_extrap_threshold: float = 0.95,
) -> FloatArray:
    """OpenSim Thelen2003Muscle force-velocity multiplier at v / v_max and activation (0-1)."""

def thelen_tendon_force(normalized_tendon_length: npt.ArrayLike, /, *, FmaxTendonStrain: float = 0.04) -> FloatArray:
    """OpenSim Thelen2003Muscle tendon force multiplier at l_T / l_slack."""

def r_squared(*, predicted: npt.ArrayLike, reference: npt.ArrayLike) -> float:
    """Squared Pearson correlation of predicted against reference (3.2.6)."""

def rmse(*, predicted: npt.ArrayLike, reference: npt.ArrayLike) -> float:
    """Root-mean-square error of predicted against reference, in their unit (3.2.6)."""

class OneElementThesisMuscle:
    """The thesis's one-element Hill muscle (Eq. 3-1): F_max in N, fascicle slack length l0 in m."""

    def __init__(self, *, max_isometric_force: float, fascicle_slack_length: float) -> None: ...
    @property
    def max_isometric_force(self) -> float:
        """F_max, N."""
    @property
    def fascicle_slack_length(self) -> float:
        """l0, m."""
    def force(
        self,
        *,
        fascicle_length: npt.ArrayLike,
        fascicle_velocity: npt.ArrayLike,
        pennation: npt.ArrayLike,
        activation: npt.ArrayLike,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Muscle force along the tendon (N) at each state: fascicle length (m), fascicle
        velocity (m/s, shortening negative), pennation (rad, [0, pi/2)), activation ([0, 1]).
        `out`, a contiguous float64 array of the states' length, receives the forces and is
        returned (repeated calls then need not allocate)."""

    def force_trial(
        self,
        *,
        fascicle_length: npt.ArrayLike,
        pennation: npt.ArrayLike,
        activation: npt.ArrayLike,
        sample_interval: float,
        periodic: bool = True,
    ) -> FloatArray:
        """Muscle force (N) over a trial sampled every sample_interval s, the fascicle velocity
        by central differences (wrapping round a crank cycle where periodic)."""

class TwoElementThesisMuscle:
    """The thesis's two-element (slow/fast) Hill muscle (Eq. 3-2, fast element scaled by c1 = 2):
    F_max in N, l0 in m."""

    def __init__(self, *, max_isometric_force: float, fascicle_slack_length: float) -> None: ...
    @property
    def max_isometric_force(self) -> float:
        """F_max, N."""
    @property
    def fascicle_slack_length(self) -> float:
        """l0, m."""
    def force(
        self,
        *,
        fascicle_length: npt.ArrayLike,
        fascicle_velocity: npt.ArrayLike,
        pennation: npt.ArrayLike,
        slow_activation: npt.ArrayLike,
        fast_activation: npt.ArrayLike,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Muscle force along the tendon (N): fascicle length (m), velocity (m/s, shortening
        negative), pennation (rad), slow and fast activations ([0, 1])."""
    def force_trial(
        self,
        *,
        fascicle_length: npt.ArrayLike,
        pennation: npt.ArrayLike,
        slow_activation: npt.ArrayLike,
        fast_activation: npt.ArrayLike,
        sample_interval: float,
        periodic: bool = True,
    ) -> FloatArray:
        """Muscle force (N) over a trial, as OneElementThesisMuscle.force_trial."""

class ZajacActivation:
    """Zajac's activation dynamics (Eq. 3-10): time constant tau (s), ratio beta = tau / tau_deact."""

    def __init__(self, *, time_constant: float, deactivation_ratio: float) -> None: ...
    @staticmethod
    def slow() -> ZajacActivation:
        """Table 3-3's slow element (45 ms)."""
    @staticmethod
    def fast() -> ZajacActivation:
        """Table 3-3's fast element (25 ms)."""
    @staticmethod
    def total() -> ZajacActivation:
        """Table 3-3's one-element dynamics (35 ms)."""
    @property
    def time_constant(self) -> float:
        """tau, s."""
    @property
    def deactivation_ratio(self) -> float:
        """beta."""
    def activation(
        self,
        excitation: npt.ArrayLike,
        /,
        *,
        sample_interval: float,
        initial_activation: float = 0.0,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Activation ([0, 1]) from excitation ([0, 1]) sampled every sample_interval s."""
    def derivative(self, *, activation: npt.ArrayLike, excitation: npt.ArrayLike) -> FloatArray:
        """da/dt (1/s) at each activation and excitation (Eq. 3-10)."""

class FirstOrderActivation:
    """OpenSim's MuscleFirstOrderActivationDynamicModel (time constants in s)."""

    def __init__(
        self, *, activation_time_constant: float = 0.01, deactivation_time_constant: float = 0.04,
        minimum_activation: float = 0.01
    ) -> None: ...
    @property
    def activation_time_constant(self) -> float: ...
    @property
    def deactivation_time_constant(self) -> float: ...
    @property
    def minimum_activation(self) -> float: ...
    def derivative(self, *, activation: npt.ArrayLike, excitation: npt.ArrayLike) -> FloatArray:
        """da/dt (1/s), as OpenSim's calcDerivative."""
    def activation(
        self,
        excitation: npt.ArrayLike,
        /,
        *,
        sample_interval: float,
        initial_activation: float = 0.0,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Activation from an excitation series every sample_interval s."""

class DeGrooteActivation:
    """OpenSim's DeGrooteFregly2016Muscle activation dynamics (time constants in s)."""

    def __init__(
        self, *, activation_time_constant: float = 0.015, deactivation_time_constant: float = 0.06,
        smoothing: float = 0.1
    ) -> None: ...
    @property
    def activation_time_constant(self) -> float: ...
    @property
    def deactivation_time_constant(self) -> float: ...
    @property
    def smoothing(self) -> float: ...
    def derivative(self, *, activation: npt.ArrayLike, excitation: npt.ArrayLike) -> FloatArray:
        """da/dt (1/s), as OpenSim's calcDerivative."""
    def activation(
        self,
        excitation: npt.ArrayLike,
        /,
        *,
        sample_interval: float,
        initial_activation: float = 0.0,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Activation from an excitation series every sample_interval s."""

class MujocoActivation:
    """MuJoCo's muscle activation dynamics (mju_muscleDynamics); dynprm = (tau_act, tau_deact,
    smoothing width) in s, MuJoCo's (0.01, 0.04, 0) by default."""

    def __init__(self, *, dynprm: list[float] | None = None) -> None: ...
    @property
    def dynprm(self) -> list[float]:
        """(tau_act, tau_deact, smoothing width)."""
    def derivative(self, *, activation: npt.ArrayLike, excitation: npt.ArrayLike) -> FloatArray:
        """da/dt (1/s) at each activation and control."""
    def activation(
        self,
        excitation: npt.ArrayLike,
        /,
        *,
        sample_interval: float,
        initial_activation: float = 0.0,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """Activation (0-1) from an excitation series every sample_interval s."""

class ThesisTendon:
    """The thesis's tendon (Eq. 2-1, 3-11): toe region, then linear stiffness (N/m) from the slack length (m)."""

    def __init__(self, *, slack_length: float, stiffness: float) -> None: ...
    @property
    def slack_length(self) -> float:
        """m."""
    @property
    def stiffness(self) -> float:
        """Linear-region stiffness, N/m."""
    def force(self, tendon_length: npt.ArrayLike, /, *, c_e: float = 1.0) -> FloatArray:
        """Tendon force (N) at tendon lengths (m)."""

class EmgToActivation:
    """Excitation to activation as CEINMS calibrates it: a delay (s), Lloyd and Besier's
    recursive filter (c1, c2 in (-1, 1)) and a linear, exponential or piecewise shape."""

    def __init__(
        self, *, delay: float, c1: float, c2: float, shape: str = "linear", shape_factor: float = 0.0
    ) -> None: ...
    def activation(self, excitation: npt.ArrayLike, /, *, sample_interval: float) -> FloatArray:
        """Activation (0-1) of an excitation series (0-1) every sample_interval s."""

TricepsSurae = dict[str, float]
"""One value per triceps surae muscle: keys "medial_gastrocnemius", "lateral_gastrocnemius", "soleus"."""

def tendon_length_3d(
    *,
    calcaneus_marker: npt.ArrayLike,
    outward: npt.ArrayLike,
    marker_height: float,
    skin_thickness: float,
    probe_origin: npt.ArrayLike,
    probe_on_x_axis: npt.ArrayLike,
    probe_in_plane: npt.ArrayLike,
    calibration: npt.ArrayLike,
    mtj_image: npt.ArrayLike,
) -> FloatArray:
    """AT length (m) per frame in 3D (2.2.3-2.2.4): markers n x 3 (m), the MTJ n x 2 in the
    image (m), the image-to-probe calibration 4 x 4."""

def isometric_stiffness(
    ramps: list[tuple[npt.ArrayLike, npt.ArrayLike]], /, *, min_force: float = 120.0,
    max_fraction_of_peak: float = 0.95
) -> dict[str, object]:
    """Mean linear-region stiffness (N/m) of isometric (length m, force N) ramps, and each fit."""

def two_segment_fit(*, length: npt.ArrayLike, force: npt.ArrayLike, force_threshold: float = 120.0) -> dict[str, object]:
    """The toe + linear fit of AT force against length (Figure 2-6)."""

def pcsa(*, volume: float, optimal_fiber_length: float) -> float:
    """PCSA (m^2) = volume (m^3) / optimal fibre length (m)."""

def pcsa_fractions(values: TricepsSurae, /) -> TricepsSurae:
    """Each triceps surae value over their sum."""

def emg_scale_factor(*, excitations: TricepsSurae, pcsa_fractions: TricepsSurae) -> float:
    """c_e of Eq. 2-2."""

def muscle_specific_stiffness(
    *, total_linear_stiffness: float, max_isometric_force_muscle: float, max_isometric_force_triceps_surae: float
) -> float:
    """A muscle's share of the AT linear stiffness (N/m, 3.2.5)."""

def effective_moment_arm(*, moment_arms: dict[str, object], pcsa_fractions: TricepsSurae) -> float | FloatArray:
    """The PCSA-weighted AT moment arm (m), of numbers or of arrays over a trial."""

def tendon_moment(*, force: npt.ArrayLike, moment_arm: npt.ArrayLike) -> FloatArray:
    """AT force (N) x effective moment arm (m), per sample (N m)."""

def peak_moment_ratio(*, tendon_moment: npt.ArrayLike, net_ankle_moment: npt.ArrayLike) -> float:
    """Peak AT moment over peak net ankle moment."""

def meets_moment_criterion(ratio: float, /, *, share: float = 0.91, tolerance: float = 0.10) -> bool:
    """Whether a peak-moment ratio is within share +/- tolerance (2.2.5)."""

def fisher_exact(a: int, b: int, c: int, d: int, /) -> float:
    """Two-sided Fisher's exact test of [[a, b], [c, d]]."""

def force_onset_angle(
    *, crank_angle: npt.ArrayLike, tendon_length: npt.ArrayLike, slack_length: float, search_from_deg: float = 270.0
) -> float:
    """The crank angle (rad) at which AT force first exceeds zero."""

def sensitivity(
    tendon: ThesisTendon,
    /,
    *,
    crank_angle: npt.ArrayLike,
    tendon_length: npt.ArrayLike,
    slack_changes: npt.ArrayLike,
    stiffness_changes: npt.ArrayLike,
    search_from_deg: float = 270.0,
) -> dict[str, object]:
    """Figure 2-14's peak-force change (slack x stiffness changes) and onset shift (rad)."""

def slack_length_from_cycling(
    *, crank_angle: npt.ArrayLike, tendon_length: npt.ArrayLike, crank_angle_deg: float = 310.0
) -> float:
    """Slack length (m): the mean tendon length at crank_angle_deg over every pass (2.2.3)."""

def synthetic_trial(
    *, subject: int, muscle: str, cadence_rpm: float, crank_torque: float, seed: int, noise: str = "thesis_like"
) -> dict[str, float | FloatArray]:
    """One synthetic chapter 3 trial of Table 3-1's subject (1-16), muscle "LG" or "MG":
    arrays (SI) and scalars (sample_interval, max_isometric_force, fascicle_slack_length,
    measured_tendon_stiffness, and the geometric models' initial state: initial_index,
    initial_fascicle_length, initial_pennation)."""

def geometry_sweep(
    *, compliances: npt.ArrayLike, shape_factors: npt.ArrayLike, trials: list[dict[str, object]], parallel: bool = True
) -> dict[str, object]:
    """The (C_apo, n) sweep of Figure 4-9: each score's mean over trials (compliances x shape
    factors) and, under per_trial, each trial's (compliances x shape factors x trials).
    Each trial is a dict of PennationModel.solve_trial's arguments with muscle,
    measured_fascicle_length (m) and measured_pennation (rad)."""

def summed_activation_scale(*, slow: npt.ArrayLike, fast: npt.ArrayLike, total: npt.ArrayLike) -> float:
    """Peak total activation over peak slow + fast of a reference (maximum-effort) trial (3.2.4)."""

def clamp_excitation(excitation: npt.ArrayLike, /) -> dict[str, object]:
    """The excitation clamped to [0, 1] (as OpenSim and MuJoCo clamp controls; simulate refuses
    it unclamped): excitation, below, above, first (or None), furthest."""

class DeGrooteUnit:
    """OpenSim's DeGrooteFregly2016Muscle as a musculotendon unit; OpenSim's property names, SI."""

    def __init__(
        self,
        *,
        max_isometric_force: float,
        optimal_fiber_length: float,
        tendon_slack_length: float,
        pennation_angle_at_optimal: float = 0.0,
        max_contraction_velocity: float = 10.0,
        tendon_strain_at_one_norm_force: float = 0.049,
        passive_fiber_strain_at_one_norm_force: float = 0.6,
        active_force_width_scale: float = 1.0,
        activation_time_constant: float = 0.015,
        deactivation_time_constant: float = 0.060,
        activation_dynamics_smoothing: float = 0.1,
        ignore_tendon_compliance: bool = False,
        ignore_activation_dynamics: bool = False,
    ) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial from MTU length (m) and excitation (0-1) every sample_interval s, from
        initial_activation at start ("default": as OpenSim starts the muscle, "equilibrium"
        or "at_rest"), by the implicit fixed-step integrator of order 1 or 2: activation,
        fiber_length (m), fiber_velocity (m/s), pennation (rad), length_along_tendon (m),
        tendon_length (m), tendon_velocity (m/s), tendon_force (N), fiber_force (N),
        fiber_power (W), tendon_power (W), residual, evaluations (int). The fibre is clamped
        at OpenSim's minimum fibre length, as OpenSim clamps it."""
    @property
    def parameters(self) -> dict[str, object]:
        """The constructor's keyword arguments, every parameter and flag included."""
    @property
    def ignore_tendon_compliance(self) -> bool:
        """Whether the tendon is rigid."""
    @property
    def ignore_activation_dynamics(self) -> bool:
        """Whether activation is the excitation."""
    @property
    def minimum_fiber_length(self) -> float:
        """OpenSim's least fibre length (m), where it and the unit clamp the fibre (0: never)."""

class Millard2012Unit:
    """OpenSim's Millard2012EquilibriumMuscle as a musculotendon unit; OpenSim's property
    names, SI; each curve's properties a dict with the keys of its millard_* function."""

    def __init__(
        self,
        *,
        max_isometric_force: float,
        optimal_fiber_length: float,
        tendon_slack_length: float,
        pennation_angle_at_optimal: float = 0.0,
        max_contraction_velocity: float = 10.0,
        fiber_damping: float = 0.1,
        minimum_activation: float = 0.01,
        activation_time_constant: float = 0.01,
        deactivation_time_constant: float = 0.04,
        maximum_pennation_angle: float = 1.4706289056333368,
        active_force_length: dict[str, float] | None = None,
        fiber_force_length: dict[str, float] | None = None,
        force_velocity: dict[str, float] | None = None,
        tendon_force_length: dict[str, float] | None = None,
        ignore_tendon_compliance: bool = False,
        ignore_activation_dynamics: bool = False,
    ) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial from MTU length (m) and excitation (0-1) every sample_interval s, from
        initial_activation at start ("default": as OpenSim starts the muscle, "equilibrium"
        or "at_rest"), by the implicit fixed-step integrator of order 1 or 2: activation,
        fiber_length (m), fiber_velocity (m/s), pennation (rad), length_along_tendon (m),
        tendon_length (m), tendon_velocity (m/s), tendon_force (N), fiber_force (N),
        fiber_power (W), tendon_power (W), residual, evaluations (int). The fibre is clamped
        at OpenSim's minimum fibre length, as OpenSim clamps it."""
    @property
    def parameters(self) -> dict[str, object]:
        """The constructor's keyword arguments, every parameter and flag included."""
    @property
    def ignore_tendon_compliance(self) -> bool:
        """Whether the tendon is rigid."""
    @property
    def ignore_activation_dynamics(self) -> bool:
        """Whether activation is the excitation."""
    @property
    def minimum_fiber_length(self) -> float:
        """OpenSim's least fibre length (m), where it and the unit clamp the fibre (0: never)."""

class Thelen2003Unit:
    """OpenSim's Thelen2003Muscle as a musculotendon unit; OpenSim's property names as
    OpenSim spells them, SI. OpenSim implements neither flag for this class."""

    def __init__(
        self,
        *,
        max_isometric_force: float,
        optimal_fiber_length: float,
        tendon_slack_length: float,
        pennation_angle_at_optimal: float = 0.0,
        max_contraction_velocity: float = 10.0,
        FmaxTendonStrain: float = 0.04,
        FmaxMuscleStrain: float = 0.6,
        KshapeActive: float = 0.45,
        KshapePassive: float = 5.0,
        Af: float = 0.25,
        Flen: float = 1.4,
        fv_linear_extrap_threshold: float = 0.95,
        activation_time_constant: float = 0.015,
        deactivation_time_constant: float = 0.05,
        minimum_activation: float = 0.01,
        maximum_pennation_angle: float = 1.4706289056333368,
        ignore_tendon_compliance: bool = False,
        ignore_activation_dynamics: bool = False,
    ) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial from MTU length (m) and excitation (0-1) every sample_interval s, from
        initial_activation at start ("default": as OpenSim starts the muscle, "equilibrium"
        or "at_rest"), by the implicit fixed-step integrator of order 1 or 2: activation,
        fiber_length (m), fiber_velocity (m/s), pennation (rad), length_along_tendon (m),
        tendon_length (m), tendon_velocity (m/s), tendon_force (N), fiber_force (N),
        fiber_power (W), tendon_power (W), residual, evaluations (int). The fibre is clamped
        at OpenSim's minimum fibre length, as OpenSim clamps it."""
    @property
    def parameters(self) -> dict[str, object]:
        """The constructor's keyword arguments, every parameter and flag included."""
    @property
    def ignore_tendon_compliance(self) -> bool:
        """Whether the tendon is rigid."""
    @property
    def ignore_activation_dynamics(self) -> bool:
        """Whether activation is the excitation."""
    @property
    def minimum_fiber_length(self) -> float:
        """OpenSim's least fibre length (m), where it and the unit clamp the fibre (0: never)."""

class RigidTendonUnit:
    """OpenSim's RigidTendonMuscle: no state, the tendon at its slack length, activation the
    excitation; its curves dicts ({"function": "SimmSpline", "x": [...], "y": [...]}, a
    PiecewiseLinearFunction, or {"function": "Constant", "value": v}), OpenSim's defaults
    where left out."""

    def __init__(
        self,
        *,
        max_isometric_force: float,
        optimal_fiber_length: float,
        tendon_slack_length: float,
        pennation_angle_at_optimal: float = 0.0,
        max_contraction_velocity: float = 10.0,
        active_force_length_curve: dict[str, object] | None = None,
        passive_force_length_curve: dict[str, object] | None = None,
        force_velocity_curve: dict[str, object] | None = None,
    ) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float = 0.0,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial, as the other OpenSim units' simulate (start and order not read: no state)."""
    @property
    def parameters(self) -> dict[str, object]:
        """The constructor's keyword arguments, the curves as dicts."""

class ThesisUnit:
    """The thesis's MG as a musculotendon unit: Eq. 3-1 in series with the Achilles tendon of
    Table 3-1's subject (Eq. 3-11), Zajac dynamics, a fixed-width pennation model."""

    def __init__(self, *, subject: int, fascicle_slack_length: float, pennation_angle_at_optimal: float) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial, as the OpenSim units' simulate ("default": at equilibrium)."""

class ThesisTwoElementUnit:
    """The thesis's two-element (slow/fast) MG as a musculotendon unit (Eq. 3-2)."""

    def __init__(self, *, subject: int, fascicle_slack_length: float, pennation_angle_at_optimal: float) -> None: ...
    def simulate(
        self,
        *,
        mtu_length: npt.ArrayLike,
        slow_excitation: npt.ArrayLike,
        fast_excitation: npt.ArrayLike,
        sample_interval: float,
        initial_activation: float,
        start: str = "default",
        order: int = 2,
    ) -> dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64]]:
        """A trial from slow and fast excitations; activation is samples x 2."""

class PennationModel:
    """A geometric pennation model of chapter 4 (Eq. 4-1 to 4-12)."""

    @staticmethod
    def constant_thickness() -> PennationModel:
        """1D: constant muscle thickness."""
    @staticmethod
    def constant_area(*, compliance: float) -> PennationModel:
        """2D: constant area, aponeurosis compliance C_apo."""
    @staticmethod
    def constant_volume(*, compliance: float, shape_factor: float) -> PennationModel:
        """3D: constant volume, C_apo and shape factor n."""
    def solve_trial(
        self,
        muscle: OneElementThesisMuscle,
        /,
        *,
        belly_length: npt.ArrayLike,
        activation: npt.ArrayLike,
        sample_interval: float,
        start: int,
        initial_fascicle_length: float,
        initial_pennation: float,
        periodic: bool = True,
        initial_load: str = "fascicle_force",
    ) -> dict[str, FloatArray]:
        """Fascicle length (m) and pennation (rad) over a trial of belly length (m) and activation,
        from the initial state at sample `start`; also fascicle_velocity, aponeurosis_length,
        muscle_thickness and force_along_line_of_action (N)."""

class MujocoMuscle:
    """MuJoCo's muscle (mju_muscleGain, mju_muscleBias): gainprm `prm` (nine values; MuJoCo's
    defaults when None), the actuator's length range (m) and acc0."""

    def __init__(self, *, lengthrange: list[float], acc0: float, prm: list[float] | None = None) -> None: ...
    def actuator_force(
        self,
        *,
        length: npt.ArrayLike,
        velocity: npt.ArrayLike,
        activation: npt.ArrayLike,
        out: FloatArray | None = None,
    ) -> FloatArray:
        """gain * activation + bias (N, negative pulling) at actuator lengths (m) and velocities (m/s)."""
    def gain(self, *, length: npt.ArrayLike, velocity: npt.ArrayLike) -> FloatArray:
        """mju_muscleGain."""
    def bias(self, length: npt.ArrayLike, /) -> FloatArray:
        """mju_muscleBias."""

def wavelet_response(frequency: npt.ArrayLike, /, *, centre_frequency: float, scale: float) -> FloatArray:
    """psi(f) of Eq. 3-9 at frequencies (Hz): 1 at the centre frequency, 0 at f <= 0."""

def wavelet_intensities(
    signal: npt.ArrayLike,
    /,
    *,
    sampling_rate: float,
    wavelets: list[tuple[float, float]] | None = None,
    time_resolution: float = 0.05,
) -> dict[str, FloatArray]:
    """EMG wavelet intensities (3.2.4) of a signal sampled at sampling_rate Hz, through von
    Tscharner's 11 wavelets (> 791 Hz) or the given (centre frequency Hz, scale) pairs, each
    smoothed over time_resolution s: centre_frequencies (Hz), intensity (wavelets x samples,
    unit^2), total (per sample)."""

def table_3_2_wavelets(muscle: str, /) -> dict[str, tuple[float, float]]:
    """Table 3-2's optimised wavelets of "LG" or "MG": low and high (f_c Hz, scale)."""

def principal_components(spectra: npt.ArrayLike, /) -> dict[str, FloatArray]:
    """Uncentred PCA of spectra (spectra x frequencies): components, singular_values, scores."""

def extreme_spectra(
    components: dict[str, FloatArray], /, *, frequencies: npt.ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """The extreme non-negative low- and high-frequency spectra of the first two components."""

def fit_wavelet(*, frequencies: npt.ArrayLike, spectrum: npt.ArrayLike) -> dict[str, float]:
    """Least-squares fit of amplitude * psi(f; f_c, s) (Eq. 3-9): centre_frequency, scale,
    amplitude, rms_residual, iterations."""

def optimized_wavelets(*, frequencies: npt.ArrayLike, spectra: npt.ArrayLike) -> dict[str, tuple[float, float]]:
    """A muscle's slow (low) and fast (high) wavelets derived from its intensity spectra (3.2.4)."""

def reference_peak(reference_intensity: npt.ArrayLike, /) -> float:
    """The peak of a reference (maximum-effort) trial's intensity."""

def normalized_intensity(intensity: npt.ArrayLike, /, *, reference_peak: float) -> FloatArray:
    """I / I_ref,max."""

def excitation(intensity: npt.ArrayLike, /, *, reference_peak: float) -> FloatArray:
    """sqrt(I / I_ref,max) per sample (values above 1 kept)."""

def trial_excitation(normalized_intensity: npt.ArrayLike, /) -> float:
    """sqrt(mean normalised intensity) (2.2.4, the input of c_e, Eq. 2-2)."""

def emg_envelope(
    raw: npt.ArrayLike,
    /,
    *,
    sampling_rate: float,
    band: tuple[float, float] = (20.0, 450.0),
    band_order: int = 4,
    envelope_cutoff: float = 6.0,
    envelope_order: int = 4,
) -> FloatArray:
    """The classical linear envelope: band-pass, rectify, low-pass (each forward and
    backward, as scipy's sosfiltfilt), floored at 0."""

Table = dict[str, object]
"""A table read: ``time`` (s), ``columns`` (label -> array, SI) and ``units`` (label -> unit)."""

def read_sto(path: str | os.PathLike[str], /, *, angles: list[str] | None = None,
             model: str | os.PathLike[str] | dict[str, object] | None = None) -> dict[str, object]:
    """A .sto/.mot file: name, header, in_degrees, time, columns, units; the angles (the
    labels given, or the model's rotational coordinates; the model a path or read_osim's
    dict) in rad. A file in degrees whose columns nothing classifies is refused."""

def resample(table: dict[str, object], /, *, rate: float) -> dict[str, object]:
    """A table dict (time, columns, units) resampled at rate (Hz) onto uniform times through
    OpenSim's SimmSpline of each column; the same dict with `resampling` (rows, samples, rate,
    smallest_interval, largest_interval)."""

def read_csv(path: str | os.PathLike[str], /, *, delimiter: str = ",", comment: str = "#",
             time_column: str = "time", rate: float | None = None, start: float = 0.0) -> dict[str, object]:
    """A CSV file with ``label [unit]`` headers, converted to SI: time, columns, units."""

def read_trc(path: str | os.PathLike[str], /) -> dict[str, object]:
    """A .trc marker file: labels, rate (Hz), start_time (s), positions (m, markers x frames x 3)."""

def read_c3d(path: str | os.PathLike[str], /) -> dict[str, object]:
    """A C3D file: markers (as read_trc's), analog (a table, or None) and parameters."""

def read_osim(path: str | os.PathLike[str], /) -> dict[str, object]:
    """An OpenSim model: name, coordinates and muscles (each with its unit, or why not)."""

def read_muscle_analysis(directory: str | os.PathLike[str], /, *, prefix: str) -> dict[str, object]:
    """A MuscleAnalysis's lengths and moment arms (m), each a table."""

def write_sto(
    path: str | os.PathLike[str], /, *, name: str, time: npt.ArrayLike, columns: dict[str, npt.ArrayLike],
    units: dict[str, str] | None = None
) -> None:
    """A .sto that OpenSim reads: time (s) and the columns, in order, with their units.

    read_sto reads it back bit for bit; what would not read back (a unit the reader
    converts such as "mm", an infinite value, a label with tabs or blanks around it, a
    name holding "=") raises ValueError naming it, and nothing is written."""

def write_csv(
    path: str | os.PathLike[str], /, *, time: npt.ArrayLike, columns: dict[str, npt.ArrayLike],
    units: dict[str, str] | None = None
) -> None:
    """A CSV with ``time [s]`` and ``label [unit]`` headers, as read_csv reads it back.

    Bit for bit; what would not read back (a unit the reader converts, an infinite
    value, a label or unit with blanks around it) raises ValueError naming it."""

def write_c3d(
    path: str | os.PathLike[str], /, *, markers: dict[str, object], analog: dict[str, object] | None = None
) -> None:
    """A C3D of markers (as read_c3d returns them, m) and optionally analog channels (a table).

    read_c3d reads back the labels, units, missing samples and start time (as the first
    frame), the values as the nearest float32; what a C3D cannot hold (more than 255
    markers or channels, a start time off the frame grid, a marker sample partly missing,
    a unit the reader converts) raises ValueError naming it."""

Bounded = tuple[str, float, float, float]
"""A parameter to fit: (name, start, lower, upper)."""

def least_squares(
    residuals: object,
    /,
    *,
    parameters: list[Bounded],
    priors: dict[str, tuple[float, float]] | None = None,
    tolerance: float = 1e-10,
    max_evaluations: int = 2000,
    difference_step: float = 1e-7,
    identifiability_limit: float = 1e8,
) -> dict[str, object]:
    """Bounded Levenberg-Marquardt of residuals(p) -> array: values, standard_errors,
    correlation, condition_number, identifiable, at_bound, termination, ..."""

def calibrate(
    predict: object,
    /,
    *,
    parameters: list[Bounded],
    trials: list[dict[str, object]],
    priors: dict[str, tuple[float, float]] | None = None,
    starts: int = 1,
    tolerance: float = 1e-10,
    max_evaluations: int = 2000,
    difference_step: float = 1e-7,
    identifiability_limit: float = 1e8,
) -> dict[str, object]:
    """Calibrates to every trial's measured series; predict(p, k) returns trial k's series."""

def cross_validate(
    predict: object,
    /,
    *,
    parameters: list[Bounded],
    trials: list[dict[str, object]],
    training: list[int],
    priors: dict[str, tuple[float, float]] | None = None,
    starts: int = 1,
    tolerance: float = 1e-10,
    max_evaluations: int = 2000,
    difference_step: float = 1e-7,
    identifiability_limit: float = 1e8,
) -> dict[str, object]:
    """Calibrates on the training trials and scores the others (held_out)."""
