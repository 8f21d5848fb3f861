"""Benchmark of the GPU fluid step (:class:`sphlink.sph.gpu.GpuSolver`): particle-steps/s on an NVIDIA GPU.

Subsystem measured: ``GpuSolver.step`` (device cell sort, interactions, time-step reduction, integrator,
exclusions), with all particle arrays resident on the GPU. Cases, at about 1 M and 5 M particles:

- ``dambreak3d``: the 3-D dam break of ``bench_sph.py`` (DualSPHysics DamBreak: cubic spline, h = sqrt(3) dp,
  Verlet, DensityDT 2);
- ``spheric2``: the SPHERIC benchmark 2 geometry (Kleefsman et al. 2005: 3.22 x 1 x 1 m tank, 1.228 x 1 x 0.55 m
  water column, 0.161 x 0.403 x 0.161 m obstacle), h = 2 dp (``hdp=2``), Wendland, Symplectic, DensityDT 2.

Each case runs ``--warmup`` steps (CUDA compilation, reported apart), then ``--steps`` timed steps. Reported:
particles, particle-steps/s, seconds per step of each phase (the solver synchronises the device at the end of
each phase) and device bytes per particle. Needs a CUDA GPU::

    python benchmarks/bench_gpu.py                        # both cases, 1m and 5m
    python benchmarks/bench_gpu.py --cases spheric2 --sizes 1m --block-size 256

References:
    Kleefsman, K. M. T., Fekken, G., Veldman, A. E. P., Iwanowski, B. & Buchner, B. (2005). A Volume-of-Fluid
    based simulation method for wave impact problems. J. Comput. Phys. 206, 363-393.
    doi:10.1016/j.jcp.2004.12.007
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_sph import COEFSOUND, GAMMA, RHO0, G, block_case, dp_for  # noqa: E402

from sphlink.sph import ParticleKind, SphConfig, make_state  # noqa: E402

#: Target particle counts of the named sizes.
SIZES = {"1m": 1_000_000, "5m": 5_000_000}
#: SPHERIC-2: tank (L, W, H), water column (L, H) at x = L - 1.228, obstacle (x0, y0, lx, ly, lz) [m].
SPHERIC2 = {"tank": (3.22, 1.0, 1.0), "water": (1.228, 0.55), "obstacle": (0.6635, 0.2985, 0.161, 0.403, 0.161)}
WALL_LAYERS = 2


def spheric2_case(dp: float) -> tuple[SphConfig, object]:
    """Config and particles of SPHERIC-2 (h = 2 dp), DBC walls and obstacle, water at rest."""
    (lx, ly, lz), (wl, wh) = SPHERIC2["tank"], SPHERIC2["water"]
    ox, oy, olx, oly, olz = SPHERIC2["obstacle"]
    n = [int(round(v / dp)) for v in (lx, ly, lz)]
    axes = [(np.arange(-WALL_LAYERS, k + WALL_LAYERS) + 0.5) * dp for k in n]
    gx, gy, gz = np.meshgrid(*axes, indexing="ij")
    p = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
    p = p[p[:, 2] < lz]
    inside = (p[:, 0] > 0) & (p[:, 0] < lx) & (p[:, 1] > 0) & (p[:, 1] < ly) & (p[:, 2] > 0)
    obstacle = ((p[:, 0] > ox) & (p[:, 0] < ox + olx) & (p[:, 1] > oy) & (p[:, 1] < oy + oly) & (p[:, 2] < olz))
    fluid = inside & ~obstacle & (p[:, 0] > lx - wl) & (p[:, 2] < wh)
    wall = (~inside) | (obstacle & inside)
    pos = np.concatenate([p[wall], p[fluid]])
    nb, nf = int(wall.sum()), int(fluid.sum())
    ptype = np.concatenate([np.full(nb, ParticleKind.FIXED), np.full(nf, ParticleKind.FLUID)])
    cs0 = COEFSOUND * math.sqrt(G * wh)
    b = cs0 * cs0 * RHO0 / GAMMA
    mass = RHO0 * dp ** 3
    depth = np.clip(wh - pos[:, 2], 0.0, None)
    rho = np.where(ptype == ParticleKind.FLUID, RHO0 * (1.0 + RHO0 * G * depth / b) ** (1.0 / GAMMA), RHO0)
    cfg = SphConfig(dim=3, dp=dp, h=2.0 * dp, b=b, gamma=GAMMA, rhop0=RHO0, cs0=cs0, massfluid=mass, massbound=mass,
                    gravity=(0.0, 0.0, -G), cflnumber=0.2, kernel=2, visco=0.01, density_dt=2, step_algorithm=1)
    return cfg, make_state(pos, np.zeros_like(pos), rho, ptype, mass)


def spheric2_dp(target: int) -> float:
    """dp giving about ``target`` particles for SPHERIC-2 (scaled as dp^-3 from a count at dp = 2 cm)."""
    ref = 0.02
    n_ref = spheric2_case(ref)[1].n
    return ref * (n_ref / target) ** (1.0 / 3.0)


def run_case(name: str, target: int, steps: int, warmup: int, block_size: int) -> dict:
    from sphlink.sph.gpu import GpuSolver

    if name == "dambreak3d":
        cfg, state = block_case(3, dp_for(3, target), "full")
    else:
        cfg, state = spheric2_case(spheric2_dp(target))
    n = state.n
    t0 = time.perf_counter()
    solver = GpuSolver(cfg, state, block_size=block_size)
    for _ in range(warmup):
        solver.step()
    solver.cuda.synchronize()
    t_warm = time.perf_counter() - t0
    solver.timers = dict.fromkeys(solver.timers, 0.0)
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step()
    solver.cuda.synchronize()
    wall = time.perf_counter() - t0
    return {"case": name, "n": n, "dp": cfg.dp, "warmup_s": t_warm, "wall": wall, "steps": steps,
            "phases": {k: v / steps for k, v in solver.timers.items()}, "bytes_per_particle": solver.device_bytes() / n}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=["dambreak3d", "spheric2"], choices=["dambreak3d", "spheric2"])
    ap.add_argument("--sizes", nargs="+", default=list(SIZES), choices=list(SIZES))
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--block-size", type=int, default=128)
    args = ap.parse_args(argv)
    from numba import cuda

    from sphlink.sph.gpu import require_cuda

    require_cuda()
    dev = cuda.get_current_device()
    print(f"device: {dev.name.decode() if isinstance(dev.name, bytes) else dev.name}, "
          f"compute capability {dev.compute_capability}; host {platform.node()}; block size {args.block_size}")
    for case in args.cases:
        for size in args.sizes:
            r = run_case(case, SIZES[size], args.steps, args.warmup, args.block_size)
            ps = r["n"] * r["steps"] / r["wall"]
            phases = ", ".join(f"{k} {1e3 * v:.2f} ms" for k, v in r["phases"].items())
            print(f"{r['case']:>10} {size:>3}: {r['n']:>9,d} particles (dp={r['dp']:.4g} m), "
                  f"{ps:.3g} particle-steps/s, "
                  f"{1e3 * r['wall'] / r['steps']:.2f} ms/step [{phases}], "
                  f"{r['bytes_per_particle']:.0f} device B/particle, warm-up {r['warmup_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
