"""Hill-type muscle-tendon models of the thesis (and OpenSim's and MuJoCo's), from numpy.

The Python face of the Rust crate ``musculotendon``. Conventions are the crate's:
SI units at the API (m, s, N, rad), shortening velocity negative, normalised
quantities named so (``normalized_length`` is l / l0). Arrays are float64 numpy
arrays; results are new arrays. Long loops release the GIL, so threads (and Dask's
threaded scheduler) run them in parallel. Bad input raises ``ValueError`` with the
crate's message, naming the offending series and sample; a solver that does not
converge raises ``RuntimeError``.

>>> import numpy as np, musculotendon as mt
>>> m = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=0.055)
>>> f = m.force(fascicle_length=np.array([0.055]), fascicle_velocity=np.array([0.0]),
...             pennation=np.array([0.3]), activation=np.array([1.0]))
"""

from ._musculotendon import (
    DeGrooteUnit,
    MujocoMuscle,
    OneElementThesisMuscle,
    PennationModel,
    ThesisTendon,
    TwoElementThesisMuscle,
    ZajacActivation,
    de_groote_active_force_length,
    de_groote_force_velocity,
    de_groote_passive_force_length,
    de_groote_tendon_force,
    hill_force_velocity,
    millard_active_force_length,
    millard_fiber_force_length,
    millard_force_velocity,
    millard_tendon_force_length,
    otten_force_length,
    passive_force_length,
    r_squared,
    rmse,
    slack_length_from_cycling,
    summed_activation_scale,
    synthetic_trial,
    wavelet_intensities,
)

__all__ = [
    "DeGrooteUnit",
    "MujocoMuscle",
    "OneElementThesisMuscle",
    "PennationModel",
    "ThesisTendon",
    "TwoElementThesisMuscle",
    "ZajacActivation",
    "de_groote_active_force_length",
    "de_groote_force_velocity",
    "de_groote_passive_force_length",
    "de_groote_tendon_force",
    "hill_force_velocity",
    "millard_active_force_length",
    "millard_fiber_force_length",
    "millard_force_velocity",
    "millard_tendon_force_length",
    "otten_force_length",
    "passive_force_length",
    "r_squared",
    "rmse",
    "slack_length_from_cycling",
    "summed_activation_scale",
    "synthetic_trial",
    "wavelet_intensities",
]


def _rebuild(cls, kwargs):
    """Unpickles a model through its validating constructor (the target of ``__reduce__``)."""
    return cls(**kwargs)
