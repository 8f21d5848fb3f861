"""Damping zones: fluid velocities reduced where waves must die out (DualSPHysics ``JDsDamping``).

In a zone every fluid particle's velocity component ``v_a`` is scaled once per step (after the update and the
floating bodies, before the prescribed motion: sph.md §1.16) by

    max(0, 1 − dt · redumax · f² · factor_a),

with ``f`` the particle's depth into the zone: 0 at its start (the plane through ``limitmin``, the inner box,
the inner radius), growing linearly to 1 at the maximum limit and staying 1 for ``overlimit`` metres beyond it;
outside that band nothing happens. Floating and boundary particles are never damped.

Zones are passed to the kernels as rows of one float64 table (:func:`plane_zone`, :func:`box_zone`,
:func:`cylinder_zone` build them), so both backends run the same per-particle helper :func:`damping_factor`.
As in DualSPHysics the per-zone distances, ``overlimit``, ``redumax`` and the factors are single precision.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sphlink.sph.config import _DAMPING_ZONE_WIDTH, ParticleKind

__all__ = ["ZONE_WIDTH", "plane_zone", "box_zone", "cylinder_zone", "damping_factor", "apply_damping",
           "BOX_SIDES"]

#: Columns of a zone row.
ZONE_WIDTH = _DAMPING_ZONE_WIDTH
_PLANE, _PLANE_DOMAIN, _BOX, _CYLINDER = 1, 2, 3, 4
#: Box sides in ``box_zone(directions=...)``.
BOX_SIDES = ("top", "bottom", "left", "right", "front", "back")
_FLUID = np.uint8(ParticleKind.FLUID)


def _f32(v: float) -> float:
    return float(np.float32(v))


def _row(kind: int, redumax: float, factorxyz, overlimit: float) -> np.ndarray:
    row = np.zeros(ZONE_WIDTH)
    row[0] = kind
    row[1] = _f32(redumax)
    row[2:5] = [_f32(f) for f in factorxyz]
    row[5] = _f32(overlimit)
    return row


def _plane_through(p0, p1, p2) -> np.ndarray:
    """Plane (a, b, c, d) through three points, normal (p1 − p0) × (p2 − p0) (not normalised)."""
    n = np.cross(np.subtract(p1, p0), np.subtract(p2, p0))
    return np.array([n[0], n[1], n[2], -float(np.dot(n, p0))])


def plane_zone(limitmin, limitmax, *, overlimit: float = 0.0, redumax: float = 10.0, factorxyz=(1.0, 1.0, 1.0),
               domain=None) -> np.ndarray:
    """Row of a ``<dampingzone>``: the reduction grows from the plane through ``limitmin`` (normal
    ``limitmax − limitmin``) to ``limitmax`` [m]; ``domain`` = (zmin, zmax, four (x, y) corners) restricts it to
    a vertical prism (the corners taken in DualSPHysics' order: by the angle seen from the first one)."""
    lo, hi = np.asarray(limitmin, float), np.asarray(limitmax, float)
    vec = hi - lo
    dist = float(np.linalg.norm(vec))
    if not dist > 0:
        raise ValueError("limitmax must differ from limitmin")
    row = _row(_PLANE if domain is None else _PLANE_DOMAIN, redumax, factorxyz, overlimit)
    u = vec / dist
    row[6] = _f32(dist)
    row[7:11] = [u[0], u[1], u[2], -float(np.dot(u, lo))]
    if domain is not None:
        zmin, zmax, pts = domain
        vp = [np.asarray(p, float) for p in pts]
        ang = [0.0] + [math.degrees(math.atan2(vp[0][1] - p[1], vp[0][0] - p[0])) % 360.0 for p in vp[1:]]
        order = [0] + sorted(range(1, 4), key=lambda c: ang[c])  # (ties keep their order, as DualSPHysics' sort)
        q = [np.array([vp[c][0], vp[c][1], 0.0]) for c in order]
        row[11], row[12] = zmin, zmax
        for k in range(4):
            a, b = q[k], q[(k + 1) % 4]
            row[13 + 4 * k:17 + 4 * k] = _plane_through(a, b, b + np.array([0.0, 0.0, 1.0]))
    return row


def box_zone(limitmin, limitmax, *, directions=BOX_SIDES, overlimit: float = 0.0, redumax: float = 10.0,
             factorxyz=(1.0, 1.0, 1.0)) -> np.ndarray:
    """Row of a ``<dampingbox>``: no reduction inside the box ``limitmin`` = (pointini, pointend), the maximum from
    the box ``limitmax`` on (and ``overlimit`` beyond it), on the sides in ``directions`` (BOX_SIDES)."""
    min1, min2 = (np.asarray(p, float) for p in limitmin)
    max1, max2 = (np.array(p, float) for p in limitmax)
    over = _f32(overlimit)
    over1, over2 = max1 - over, max2 + over
    d = set(directions)
    for side, (arr, ref, axis) in {"top": ((max2, over2), min2, 2), "back": ((max2, over2), min2, 1),
                                   "right": ((max2, over2), min2, 0), "bottom": ((max1, over1), min1, 2),
                                   "front": ((max1, over1), min1, 1), "left": ((max1, over1), min1, 0)}.items():
        if side not in d:
            for a in arr:
                a[axis] = ref[axis]
    size1, size2 = min1 - max1, max2 - min2
    for side, (size, axis) in {"top": (size2, 2), "back": (size2, 1), "right": (size2, 0), "bottom": (size1, 2),
                               "front": (size1, 1), "left": (size1, 0)}.items():
        if side not in d or size[axis] < 0:
            size[axis] = 0.0
    row = _row(_BOX, redumax, factorxyz, overlimit)
    for k, v in enumerate((over1, over2, min1, min2, max1, max2, size1, size2)):
        row[7 + 3 * k:10 + 3 * k] = v
    return row


def cylinder_zone(point1, point2, limitmin: float, limitmax: float, *, overlimit: float = 0.0,
                  redumax: float = 10.0, factorxyz=(1.0, 1.0, 1.0)) -> np.ndarray:
    """Row of a ``<dampingcylinder>``: the reduction grows from radius ``limitmin`` to ``limitmax`` [m] about the
    line through ``point1`` and ``point2``."""
    p1, p2 = np.asarray(point1, float), np.asarray(point2, float)
    if np.array_equal(p1, p2):
        raise ValueError("point1 and point2 must differ")
    row = _row(_CYLINDER, redumax, factorxyz, overlimit)
    row[6] = _f32(limitmax - limitmin)
    row[7:10], row[10:13] = p1, p2
    row[13] = limitmin
    row[14] = float(p1[0] == p2[0] and p1[1] == p2[1])
    return row


@njit(inline="always")
def damping_factor(zone, x, y, z):
    """Depth f in [0, 1] of the point (x, y, z) [m] into a damping zone row, or −1 outside its band."""
    kind = zone[0]
    over = zone[5]
    if kind == _BOX:
        if not (zone[7] <= x <= zone[10] and zone[8] <= y <= zone[11] and zone[9] <= z <= zone[12]):
            return -1.0  # outside the overlimit box
        if zone[13] <= x <= zone[16] and zone[14] <= y <= zone[17] and zone[15] <= z <= zone[18]:
            return -1.0  # inside the free box
        if not (zone[19] <= x <= zone[22] and zone[20] <= y <= zone[23] and zone[21] <= z <= zone[24]):
            return 1.0  # beyond the maximum box
        f = 0.0  # the largest depth beyond the free box over the active sides (size 0: side off)
        if zone[30] != 0.0:
            f = max(f, (z - zone[18]) / zone[30])
        if zone[29] != 0.0:
            f = max(f, (y - zone[17]) / zone[29])
        if zone[28] != 0.0:
            f = max(f, (x - zone[16]) / zone[28])
        if zone[27] != 0.0:
            f = max(f, (zone[15] - z) / zone[27])
        if zone[26] != 0.0:
            f = max(f, (zone[14] - y) / zone[26])
        if zone[25] != 0.0:
            f = max(f, (zone[13] - x) / zone[25])
        return f
    dist = zone[6]
    if kind == _CYLINDER:
        ax, ay, az = zone[7], zone[8], zone[9]
        if zone[14] != 0.0:  # vertical axis
            r = math.sqrt((x - ax) * (x - ax) + (y - ay) * (y - ay))
        else:
            ux, uy, uz = zone[10] - ax, zone[11] - ay, zone[12] - az
            wx, wy, wz = x - ax, y - ay, z - az
            cx, cy, cz = wy * uz - wz * uy, wz * ux - wx * uz, wx * uy - wy * ux
            r = math.sqrt(cx * cx + cy * cy + cz * cz) / math.sqrt(ux * ux + uy * uy + uz * uz)
        vdis = r - zone[13]
    else:
        vdis = zone[7] * x + zone[8] * y + zone[9] * z + zone[10]
    if not (0.0 < vdis <= np.float32(dist) + np.float32(over)):
        return -1.0
    if kind == _PLANE_DOMAIN:
        if not (zone[11] <= z <= zone[12]):
            return -1.0
        for k in range(4):
            o = 13 + 4 * k
            if zone[o] * x + zone[o + 1] * y + zone[o + 2] * z + zone[o + 3] > 0.0:
                return -1.0
    return 1.0 if vdis >= dist else vdis / dist


@njit(inline="always")
def damp_particle(i, dt, zones, pos, vel):
    """Apply every zone to particle i's velocity (in place)."""
    for k in range(zones.shape[0]):
        zone = zones[k]
        f = damping_factor(zone, pos[i, 0], pos[i, 1], pos[i, 2])
        if f >= 0.0:
            red = dt * (f * f) * zone[1]
            for a in range(3):
                s = 1.0 - red * zone[2 + a]
                vel[i, a] = np.float32((s if s > 0.0 else 0.0) * vel[i, a])


@njit(parallel=True, cache=True)
def apply_damping(nb, n, dt, zones, pos, vel, ptype):
    """Damp the fluid particles of ``[nb, n)`` by every zone row of ``zones`` over the step dt [s]."""
    for i in prange(nb, n):
        if ptype[i] == _FLUID:
            damp_particle(i, dt, zones, pos, vel)
