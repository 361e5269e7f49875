"""Pulse identification of the eq. 5 model (Brunton & Rowley's procedure, compressible flow).

- :mod:`flexwing.sysid.pulse`: :func:`identify_pulse`, the procedure step by step.
- :mod:`flexwing.sysid.coefficients`: pulse checks, C_W, the linear output fit.
- :mod:`flexwing.sysid.era`: the Eigensystem Realization Algorithm on a sparse Hankel matrix.
- :mod:`flexwing.sysid.refine`: output-error refinement of the poles.
- :mod:`flexwing.sysid.paired`: the odd part of a +W / -W pulse pair (:func:`odd_part`).

The identified model is a :class:`flexwing.model.PulseModel` (imports run one way:
sysid -> rom -> model).
"""

from __future__ import annotations

from .paired import PairError, odd_part
from .pulse import IdentifyOptions, identify_pulse

__all__ = ["IdentifyOptions", "PairError", "identify_pulse", "odd_part"]
