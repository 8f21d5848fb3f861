"""sphlink: weakly-compressible SPH (DualSPHysics formulation) coupled to multibody engines.

Data flows one way: case XML -> :mod:`sphlink.case` (validated, immutable) -> particle arrays ->
:mod:`sphlink.sph` (pure kernels over arrays) -> :mod:`sphlink.io` (VTU/PVD/CSV outputs).
"""

from sphlink.errors import CaseError

__version__ = "0.1.0"

__all__ = ["CaseError", "__version__"]
