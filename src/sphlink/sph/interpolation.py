"""Kernel interpolation of particle fields at arbitrary points (MeasureTool and the Swl gauge).

* :func:`interpolate` — velocity, density and pressure at points by Shepard-corrected kernel
  interpolation with the Wendland kernel: ``q(x) = Σ q_b V_b W / Σ V_b W`` over fluid particles,
  ``V_b = m_b/ρ_b``; where the kernel sum ``Σ V_b W`` is below ``kclimit`` (0.5, as MeasureTool) the
  value is NaN (a point outside the fluid).
* :func:`surface_along_line` — DualSPHysics' Swl gauge: walk along a line of points, compute the
  fluid mass kernel sum ``Σ m_b V_b W`` at each, and return the first point where it drops below
  ``masslimit`` (``coefmass·massfluid``, coefmass 0.4 in 2D and 0.5 in 3D) after having been above,
  linearly interpolated.

Used by post-processing (:mod:`sphlink.measure`, which re-exports both) and by the run-time wave gauges and
absorption (:mod:`sphlink.waves`), which is why it sits here, below both.  The kernel is the solver's own
(:func:`sphlink.sph.kernels.wendland_w`); neighbours come from a k-d tree (not a hot loop).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.spatial import cKDTree

from sphlink.sph.eos import compute_pressure
from sphlink.sph.kernels import kernel_constants, wendland_w

__all__ = ["interpolate", "surface_along_line", "line_points"]


@njit(cache=True)
def _pair_weights(r2: np.ndarray, kc) -> np.ndarray:
    out = np.empty(r2.shape[0], dtype=np.float64)
    for k in range(r2.shape[0]):
        out[k] = wendland_w(np.float32(r2[k]), kc)
    return out


def _pairs(points: np.ndarray, pos: np.ndarray, h: float, dim: int):
    """(point index, particle index, W) for all pairs closer than 2h."""
    pts = np.asarray(points, float)
    if dim == 2:
        tree = cKDTree(pos[:, [0, 2]])
        lists = tree.query_ball_point(pts[:, [0, 2]], 2.0 * h)
    else:
        tree = cKDTree(pos)
        lists = tree.query_ball_point(pts, 2.0 * h)
    counts = np.array([len(x) for x in lists], dtype=np.int64)
    pi = np.repeat(np.arange(len(pts)), counts)
    pj = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists]) if counts.sum() else np.zeros(0, np.int64)
    d = pts[pi] - pos[pj]
    if dim == 2:
        d[:, 1] = 0.0
    r2 = np.einsum("ij,ij->i", d, d)
    w = _pair_weights(r2, kernel_constants(dim, h))
    return pi, pj, w


def interpolate(points: np.ndarray, pos: np.ndarray, vel: np.ndarray, rho: np.ndarray, mass: np.ndarray | float,
                h: float, dim: int, *, rhop0: float = 1000.0, b: float | None = None, gamma: float = 7.0,
                kclimit: float = 0.5) -> dict[str, np.ndarray]:
    """Shepard-corrected values at ``points`` from fluid particles (arrays of the fluid only).

    Returns ``vel`` (P,3) [m/s], ``rho`` (P,) [kg/m3], ``press`` (P,) [Pa] (Tait, when ``b`` is given,
    else NaN) and ``kernelsum`` (P,) = Σ V_b W.
    """
    mass = np.broadcast_to(np.asarray(mass, float), rho.shape)
    pi, pj, w = _pairs(points, pos, h, dim)
    npt = len(points)
    vw = mass[pj] / rho[pj] * w
    ksum = np.bincount(pi, vw, minlength=npt)
    out_rho = np.bincount(pi, vw * rho[pj], minlength=npt)
    out_vel = np.stack([np.bincount(pi, vw * vel[pj, c], minlength=npt) for c in range(3)], axis=1)
    ok = ksum >= kclimit
    with np.errstate(invalid="ignore", divide="ignore"):
        out_rho = np.where(ok, out_rho / ksum, np.nan)
        out_vel = np.where(ok[:, None], out_vel / ksum[:, None], np.nan)
    press = np.full(npt, np.nan)
    if b is not None:
        p32 = np.empty(npt, dtype=np.float32)
        compute_pressure(out_rho.astype(np.float32), rhop0, b, gamma, p32)  # the solver's EOS
        press = p32.astype(np.float64)
    return {"vel": out_vel, "rho": out_rho, "press": press, "kernelsum": ksum}


def line_points(p0: np.ndarray, p1: np.ndarray, spacing: float) -> np.ndarray:
    """The points of a gauge line p0 → p1 as DualSPHysics places them (``JGaugeSwl::SetPoints``): n intervals,
    n = floor(L/spacing), one more when the remainder is at least a tenth of the spacing, at least one; (n+1, 3)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    length = float(np.linalg.norm(p1 - p0))
    if not length > 0 or not spacing > 0:
        return p0[None, :].copy()
    n = int(length // spacing)
    if length - spacing * n >= 0.1 * spacing:
        n += 1
    n = max(n, 1)
    step = (p1 - p0) / length * (length / n)
    return p0 + np.arange(n + 1)[:, None] * step


def surface_along_line(p0: np.ndarray, p1: np.ndarray, spacing: float, pos: np.ndarray, rho: np.ndarray,
                       mass: np.ndarray | float, h: float, dim: int, coefmass: float | None = None,
                       massfluid: float | None = None, masslimit: float | None = None) -> np.ndarray | None:
    """Position where the fluid ends along the segment p0→p1 (Swl gauge), or None if never in fluid.

    The points are :func:`line_points`; at each the fluid mass sum Σ m_j V_j W is compared with the limit
    (``masslimit`` [kg], else ``coefmass``·massfluid): the surface lies between the last point above it and the
    next one below it, linearly interpolated (``JGaugeSwl::CalculeCpuT``; a point exactly at the limit is
    neither). The last point when no point after the first wet one is below the limit.
    """
    pts = line_points(p0, p1, spacing)
    n = len(pts)
    mass = np.broadcast_to(np.asarray(mass, float), rho.shape)
    mf = float(massfluid if massfluid is not None else np.median(mass))
    limit = float(masslimit) if masslimit is not None else \
        (coefmass if coefmass is not None else (0.4 if dim == 2 else 0.5)) * mf
    pi, pj, w = _pairs(pts, pos, h, dim)
    value = np.bincount(pi, mass[pj] * (mass[pj] / rho[pj]) * w, minlength=n)
    prev = 0.0
    for k in range(n):
        v = float(value[k])
        if v > limit:
            prev = v
        elif v < limit and prev:
            f = (limit - prev) / (v - prev)
            return pts[k - 1] + f * (pts[k] - pts[k - 1])
    return pts[-1] if prev else None
