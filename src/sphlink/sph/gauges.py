"""What DualSPHysics' gauges measure (``JGaugeItem.cpp``), as functions of particle arrays.

* :func:`gauge_velocity` — Σ_j V_j W(x − x_j) v_j over fluid particles, V_j = massfluid/ρ_j, **without** the Shepard
  division (DualSPHysics leaves it out: the value is damped where the kernel is not full, e.g. at the surface);
  0 outside the domain.
* :func:`gauge_swl` — the Swl gauge (:func:`sphlink.sph.interpolation.surface_along_line`); the first point when
  the line is dry, the last when it is wet all along.
* :func:`gauge_maxz` — the highest fluid particle within ``distlimit`` (horizontally) of the vertical through
  ``point0``, among the cells DualSPHysics scans: from ``ceil(distlimit/cell)`` cells below ``point0`` to as
  many above ``point0 + height``; the domain's lowest z when there is none.
* :func:`gauge_force` — the pressure force of the fluid on boundary particles:
  F = m_b Σ_i Σ_j −m_f (p_i + p_j)/(ρ_i ρ_j) ∇_i W_ij (no viscous part), i the target particles, j fluid
  within 2h.

Neighbours come from a k-d tree (a handful of points per output, not a hot loop); kernels and the equation
of state are the solver's own.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.spatial import cKDTree

from sphlink.sph.constants import ALMOST_ZERO
from sphlink.sph.eos import compute_pressure
from sphlink.sph.interpolation import surface_along_line
from sphlink.sph.kernels import kernel_constants, wendland_fac, wendland_w

__all__ = ["gauge_velocity", "gauge_swl", "gauge_maxz", "gauge_force", "fluid_pairs", "pressure_accelerations"]


@njit(cache=True)
def _velocity_sum(d2, vel, rho, massfluid, kc, almost_zero):
    out = np.zeros(3)
    for k in range(d2.shape[0]):
        r2 = np.float32(d2[k])
        if r2 >= almost_zero:
            w = np.float64(wendland_w(r2, kc)) * (massfluid / np.float64(rho[k]))
            for a in range(3):
                out[a] += w * vel[k, a]
    return out


def gauge_velocity(point, pos: np.ndarray, vel: np.ndarray, rho: np.ndarray, massfluid: float, h: float,
                   dim: int, domain: tuple | None = None) -> np.ndarray:
    """Velocity gauge value (3,) [m/s] at ``point`` from the fluid particles' arrays."""
    p = np.asarray(point, float)
    if domain is not None and not (np.all(p >= domain[0]) and np.all(p <= domain[1])):
        return np.zeros(3)
    d = pos - p
    d2 = np.einsum("ij,ij->i", d, d)
    near = d2 <= 4.0 * h * h
    return _velocity_sum(d2[near], np.ascontiguousarray(vel[near], np.float64), rho[near], float(massfluid),
                         kernel_constants(dim, h), np.float32(ALMOST_ZERO))


def gauge_swl(point0, point2, pointdp: float, masslimit: float, pos: np.ndarray, rho: np.ndarray,
              massfluid: float, h: float, dim: int) -> np.ndarray:
    """Swl gauge value (3,) [m]: where the fluid ends along point0 → point2."""
    s = surface_along_line(point0, point2, pointdp, pos, rho, massfluid, h, dim, masslimit=masslimit)
    return np.asarray(point0, float) if s is None else s


def gauge_maxz(point0, height: float, distlimit: float, pos: np.ndarray, cell: float, zorigin: float,
               zfloor: float) -> float:
    """MaxZ gauge value [m] from the fluid particles' positions; ``cell`` [m] and ``zorigin`` [m] are the cell
    size and the z of the cell lattice DualSPHysics scans (the domain minimum), ``zfloor`` the value when no
    particle is found."""
    p0 = np.asarray(point0, float)
    ncel = math.ceil(distlimit / cell)
    cz0 = math.floor((p0[2] - zorigin) / cell) - ncel
    cz1 = math.floor((p0[2] + height - zorigin) / cell) + ncel + 1
    cz = np.floor((pos[:, 2] - zorigin) / cell)
    dx = (p0[0] - pos[:, 0]).astype(np.float32)
    dy = (p0[1] - pos[:, 1]).astype(np.float32)
    sel = (cz >= max(cz0, 0)) & (cz < cz1) & (dx * dx + dy * dy <= np.float32(distlimit) ** 2)
    zmax = float(np.float32(pos[sel, 2].max())) if np.any(sel) else -math.inf
    return max(zmax, float(np.float32(zfloor)))


@njit(cache=True)
def _pressure_force(ti, fj, dx, dy, dz, rho_t, p_t, rho_f, p_f, massfluid, kc, almost_zero, ace):
    for k in range(ti.shape[0]):
        r2 = np.float32(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k])
        if r2 < almost_zero:
            continue
        fac = wendland_fac(r2, kc)
        i, j = ti[k], fj[k]
        prs = (p_t[i] + p_f[j]) / (rho_t[i] * rho_f[j])
        c = -prs * np.float32(massfluid)
        ace[i, 0] += c * (fac * np.float32(dx[k]))
        ace[i, 1] += c * (fac * np.float32(dy[k]))
        ace[i, 2] += c * (fac * np.float32(dz[k]))


def fluid_pairs(target_pos: np.ndarray, fluid_pos: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(target index, fluid index, target − fluid vector) of every pair within 2h (float32 distance, as the
    solver) [m]."""
    if len(target_pos) == 0 or len(fluid_pos) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3))
    tree = cKDTree(fluid_pos)
    lists = tree.query_ball_point(target_pos, 2.0 * h * (1 + 1e-9))
    counts = np.array([len(x) for x in lists], dtype=np.int64)
    ti = np.repeat(np.arange(len(target_pos)), counts)
    fj = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists]) if counts.sum() else np.zeros(0, np.int64)
    d = target_pos[ti] - fluid_pos[fj]
    r2 = np.einsum("ij,ij->i", d, d)
    keep = np.float32(r2) <= np.float32(4.0 * h * h)
    return ti[keep], fj[keep], d[keep]


def pressure_accelerations(ti: np.ndarray, fj: np.ndarray, d: np.ndarray, ntarget: int, target_rho: np.ndarray,
                           fluid_rho: np.ndarray, massfluid: float, h: float, dim: int, rhop0: float, b: float,
                           gamma: float) -> np.ndarray:
    """Pressure acceleration (ntarget, 3) float32 [m/s²] of the target particles from the fluid pairs of
    :func:`fluid_pairs` (the force gauge's term, without the target's mass)."""

    def press(rho):
        out = np.empty(len(rho), np.float32)
        compute_pressure(np.ascontiguousarray(rho, np.float32), rhop0, b, gamma, out)
        return out

    rt, rf = np.ascontiguousarray(target_rho, np.float32), np.ascontiguousarray(fluid_rho, np.float32)
    ace = np.zeros((ntarget, 3), np.float32)
    _pressure_force(ti, fj, d[:, 0].copy(), d[:, 1].copy(), d[:, 2].copy(), rt, press(rt), rf, press(rf),
                    float(massfluid), kernel_constants(dim, h), np.float32(ALMOST_ZERO), ace)
    return ace


def gauge_force(target_pos: np.ndarray, target_rho: np.ndarray, fluid_pos: np.ndarray, fluid_rho: np.ndarray,
                massfluid: float, massbound: float, h: float, dim: int, rhop0: float, b: float,
                gamma: float) -> np.ndarray:
    """Force gauge value (3,) [N] on the target particles (their positions and densities)."""
    if len(target_pos) == 0 or len(fluid_pos) == 0:
        return np.zeros(3)
    ti, fj, d = fluid_pairs(target_pos, fluid_pos, h)
    ace = pressure_accelerations(ti, fj, d, len(target_pos), target_rho, fluid_rho, massfluid, h, dim, rhop0, b,
                                 gamma)
    total = ace.astype(np.float64).sum(axis=0)
    return (total * np.float32(massbound)).astype(np.float32).astype(np.float64)
