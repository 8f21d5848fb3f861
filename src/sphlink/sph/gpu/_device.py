"""Finding the CUDA device (private): :func:`require_cuda` imports numba-cuda and checks for a GPU."""

from __future__ import annotations

from types import ModuleType

from sphlink.errors import DeviceError

#: How to install the GPU backend.
INSTALL_HINT = "install the GPU backend with `pip install sphlink[gpu]` (numba-cuda)"


def require_cuda() -> ModuleType:
    """``numba.cuda``, once a CUDA device is known to be usable (or the CUDA simulator is on).

    Raises:
        DeviceError: numba-cuda is not installed, or no CUDA driver or GPU was found.
    """
    try:
        from numba import cuda
    except ImportError as exc:  # numba without its CUDA target
        raise DeviceError(f"--device gpu needs numba-cuda, which is not installed ({exc}); {INSTALL_HINT}") from exc
    try:
        ok = bool(cuda.is_available())
    except Exception as exc:  # noqa: BLE001 - any driver failure means "no usable device"
        raise DeviceError(f"--device gpu: the CUDA driver failed to initialise ({exc}); use --device cpu") from exc
    if not ok:
        reason = ""
        try:
            cuda.cudadrv.driver.driver.get_device_count()
        except Exception as exc:  # noqa: BLE001 - only used to explain the failure
            reason = " (" + " ".join(str(exc).split()) + ")"
        raise DeviceError(f"--device gpu: no CUDA-capable NVIDIA GPU or driver was found{reason}; use --device cpu, "
                          f"or run on a machine with an NVIDIA GPU and driver and {INSTALL_HINT}")
    return cuda


def cuda_available() -> bool:
    """True if :func:`require_cuda` would succeed."""
    try:
        require_cuda()
    except DeviceError:
        return False
    return True
