"""Numba plumbing shared by the SPH kernels (private).

- :data:`FASTMATH`: the LLVM fast-math flags of every hot loop. It is ``fastmath=True`` minus ``nnan`` and
  ``ninf``: reassociation (needed to vectorise the float sums), reciprocal and contraction are allowed, but a NaN
  or an infinity still propagates, so the solver can detect a blow-up after the loop.
- :func:`fmax32`: ``max`` of two float32 as the LLVM ``maxnum`` intrinsic with the ``nnan`` flag. A plain
  ``max`` (compare + select) inside a loop stops LLVM from vectorising it; ``maxnum`` with ``nnan`` is
  recognised as a reduction. Its result is undefined for a NaN operand, so NaN detection must not rely on it
  (the solver checks the accelerations and density derivatives instead).
- :func:`specialise`: compile (or load from the on-disk cache) one specialisation of a dispatcher whose option
  arguments are ``numba.literally`` and return its entry point. Literal dispatch through the dispatcher costs
  ~3 ms per call; the entry point costs ~0.1 us.
- :func:`dual_kernel`: compile a light O(n) kernel twice, parallel and serial, and pick by problem size, as
  DualSPHysics' ``OMP_LIMIT_*`` thresholds: below them a parallel region costs more than it saves, and on a
  busy machine each region can wait milliseconds for a descheduled thread.
- :func:`python_twin`: the plain-Python version of an ``@njit`` helper, for Numba's CUDA simulator.

One definition, two targets. Each per-pair or per-particle helper is written once, as an ``@njit`` function.
The CPU kernels call it compiled for the CPU; the CUDA kernels (:mod:`sphlink.sph.gpu.kernels`) call the same
dispatcher, which numba-cuda compiles for the device. The CUDA simulator runs kernels as Python and passes
simulated device arrays, which a CPU-compiled function cannot take, so there the kernels call
:func:`python_twin` of the helper: the same code object, with the helpers it calls replaced by their twins.
"""

from __future__ import annotations

import types as _pytypes
from collections.abc import Callable, Sequence
from typing import Any

import numba
from llvmlite import ir
from numba import njit, types
from numba.core.dispatcher import Dispatcher
from numba.extending import intrinsic

#: Fast-math flags of the hot loops (``fastmath=True`` without ``nnan``/``ninf``).
FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}


@intrinsic
def fmax32(typingctx, a, b):  # noqa: ARG001 - numba intrinsic signature
    """``max(a, b)`` of two float32 via ``llvm.maxnum`` (vectorisable reduction; undefined for NaN operands)."""
    if a != types.float32 or b != types.float32:
        return None
    sig = types.float32(types.float32, types.float32)

    def codegen(context, builder, signature, args):
        flt = ir.FloatType()
        fn = builder.module.declare_intrinsic("llvm.maxnum", [flt], ir.FunctionType(flt, [flt, flt]))
        return builder.call(fn, args, fastmath=("nnan", "nsz"))

    return sig, codegen


def _py_fmax32(a, b):
    """Python twin of :func:`fmax32`."""
    return a if a >= b else b


#: Python twins of the intrinsics (which have no Python body), by intrinsic.
_INTRINSIC_TWINS: dict[int, Callable[..., Any]] = {id(fmax32): _py_fmax32}
_TWINS: dict[int, tuple[Callable[..., Any], Callable[..., Any]]] = {}
_TWIN_GLOBALS: dict[int, dict[str, Any]] = {}


def _twin_value(value: Any) -> Any:
    if isinstance(value, Dispatcher):
        return python_twin(value)
    return _INTRINSIC_TWINS.get(id(value), value)


def python_twin(fn: Any) -> Callable[..., Any]:
    """Plain-Python version of ``fn`` (an ``@njit`` dispatcher or a Python function, e.g. a closure) whose
    calls to other ``@njit`` helpers and intrinsics go to their Python twins, recursively.

    Used by the GPU kernels under Numba's CUDA simulator; the code object is the helper's own, so the
    formula is not repeated.
    """
    py = getattr(fn, "py_func", fn)
    cached = _TWINS.get(id(py))
    if cached is not None and cached[0] is py:
        return cached[1]
    module_globals = py.__globals__
    g = _TWIN_GLOBALS.setdefault(id(module_globals), dict(module_globals))
    twin = _pytypes.FunctionType(py.__code__, g, py.__name__, py.__defaults__, py.__closure__)
    _TWINS[id(py)] = (py, twin)  # keeps py alive, so its id is not reused
    for name in py.__code__.co_names:
        if name in module_globals:
            value = module_globals[name]
            if name not in g or isinstance(value, Dispatcher) or id(value) in _INTRINSIC_TWINS:
                g[name] = _twin_value(value)
    return twin


def specialise(dispatcher: Any, args: Sequence[Any], literal_positions: Sequence[int]) -> Callable[..., Any]:
    """Entry point of ``dispatcher`` specialised for ``args``, with ``args[i]`` literal for i in the positions.

    Args:
        dispatcher: a ``numba.njit`` dispatcher whose arguments at ``literal_positions`` are ``literally``.
        args: example arguments with the exact types of the later calls (arrays: dtype, ndim, layout).
        literal_positions: indices of the integer option arguments to compile as constants.

    Returns:
        The compiled function; call it with arguments of exactly the same types (no type dispatch).
    """
    sig = []
    lit = set(literal_positions)
    for i, a in enumerate(args):
        sig.append(types.literal(int(a)) if i in lit else numba.typeof(a))
    return dispatcher.compile(tuple(sig))


#: Sizes from which the O(n) kernels run in parallel, measured on 2 cores (benchmarks/bench_sph.py): memory-bound
#: copies (permutation, cell ids, bounding box) gain little from threads; the EOS/reductions and the integrator
#: updates gain 1.3-4x from a few thousand particles. (DualSPHysics: OMP_LIMIT_COMPUTELIGHT = 100000,
#: OMP_LIMIT_COMPUTESTEP = 25000.)
PARALLEL_MIN_COPY = 50_000
PARALLEL_MIN_LIGHT = 10_000
PARALLEL_MIN_STEP = 4_000


class DualKernel:
    """A kernel compiled parallel (``prange``) and serial; ``kernel.for_size(n)(*args)`` picks one.

    Calling the object directly uses the parallel version.
    """

    def __init__(self, py_func: Callable[..., Any], min_parallel: int, **jit_options: Any) -> None:
        self.py_func = py_func
        self.min_parallel = int(min_parallel)
        self.parallel = njit(parallel=True, cache=True, **jit_options)(py_func)
        # A renamed copy, so that the two compilations have separate on-disk cache entries.
        clone = _pytypes.FunctionType(py_func.__code__, py_func.__globals__, py_func.__name__ + "_serial",
                                      py_func.__defaults__, py_func.__closure__)
        clone.__qualname__ = py_func.__qualname__ + "_serial"
        clone.__module__ = py_func.__module__
        clone.__doc__ = py_func.__doc__
        self.serial = njit(cache=True, **jit_options)(clone)
        self.__doc__ = py_func.__doc__
        self.__name__ = py_func.__name__

    def for_size(self, n: int) -> Any:
        """The dispatcher to use for ``n`` items."""
        return self.parallel if n >= self.min_parallel else self.serial

    def __call__(self, *args: Any) -> Any:
        return self.parallel(*args)


def dual_kernel(min_parallel: int, **jit_options: Any) -> Callable[[Callable[..., Any]], DualKernel]:
    """Decorator making a :class:`DualKernel` (parallel from ``min_parallel`` items)."""

    def wrap(py_func: Callable[..., Any]) -> DualKernel:
        return DualKernel(py_func, min_parallel, **jit_options)

    return wrap
