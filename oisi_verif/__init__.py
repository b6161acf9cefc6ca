"""oisi-verif: co-simulation and verification of the On-orbit Standard Interface.

Public entry points:

- :func:`oisi_verif.cosim.simulate.simulate` -- run one scenario file or ``System``.
- ``oisi-verif`` command line (:mod:`oisi_verif.cli`).
"""

__version__ = "0.1.0"

from ._kernel_cache import refresh as _refresh_kernel_cache

_refresh_kernel_cache()
