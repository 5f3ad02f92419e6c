"""The Fourier learner's per-revolution factor with the loop's transients (the analysis' name).

The factor is computed by :mod:`hdtorque.controllers.revolution_factor`,
where the design of ``dob-rlc-pc`` also uses it (``pc_exact_factor``); its
notes give the map it solves in closed form.
"""

from ..controllers.revolution_factor import learning_factor

__all__ = ["learning_factor"]
