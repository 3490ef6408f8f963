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

from . import _musculotendon
from ._musculotendon import *  # noqa: F401,F403 (the extension module is the package's surface)

#: Every class and function of the extension module (typed in ``_musculotendon.pyi``).
__all__ = sorted(name for name in dir(_musculotendon) if not name.startswith("_"))


def _rebuild(cls, kwargs):
    """Unpickles a model through its validating constructor (the target of ``__reduce__``)."""
    return cls(**kwargs)
