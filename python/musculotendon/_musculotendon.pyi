"""Type stubs of the extension module (units in the docstrings; SI throughout)."""

from __future__ import annotations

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
