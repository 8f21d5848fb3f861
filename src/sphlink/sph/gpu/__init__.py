"""GPU backend of the fluid step (numba-cuda): :class:`GpuSolver` and device detection.

Importing this package imports ``numba.cuda`` (install with ``pip install sphlink[gpu]``). Set
``NUMBA_ENABLE_CUDASIM=1`` before Python starts to run it through Numba's CUDA simulator (slow; tests only).
"""

from sphlink.sph.gpu._device import cuda_available, require_cuda
from sphlink.sph.gpu.solver import GpuSolver

__all__ = ["GpuSolver", "cuda_available", "require_cuda"]
