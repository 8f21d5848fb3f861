"""tests/gpu: the CUDA-simulator suite in ``sim/`` runs in a subprocess (see test_simulator.py).

``NUMBA_ENABLE_CUDASIM`` must be set before Numba is imported, so ``sim/`` is collected only in a process
started with it (``NUMBA_ENABLE_CUDASIM=1 pytest tests/gpu/sim``); the default suite stays on the CPU.
"""

import os

collect_ignore = [] if os.environ.get("NUMBA_ENABLE_CUDASIM") == "1" else ["sim"]
