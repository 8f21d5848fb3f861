"""Damping zones (sphlink.sph.damping) against a direct transcription of DualSPHysics' JDsDamping rules."""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.sph.config import ParticleKind
from sphlink.sph.damping import apply_damping, box_zone, cylinder_zone, plane_zone

F32 = np.float32


def _scale(vel, dt, f, redumax, factor):
    red = dt * f * f * float(F32(redumax))
    s = np.maximum(0.0, 1.0 - red * np.array([float(F32(v)) for v in factor]))
    return (s * vel).astype(np.float32)


def ref_plane(p, vel, dt, lo, hi, over, redumax, factor, domain=None):
    """JDsDampingOp_Plane::ComputeDampingCpu, one particle."""
    vec = np.subtract(hi, lo)
    dist = F32(np.linalg.norm(vec))
    u = vec / np.linalg.norm(vec)
    vdis = float(np.dot(u, p) - np.dot(u, lo))
    if not (0 < vdis <= float(dist + F32(over))):
        return vel
    if domain is not None:
        zmin, zmax, pts = domain
        if not zmin <= p[2] <= zmax:
            return vel
        from matplotlib.path import Path

        if not Path(np.array(pts)).contains_point(p[:2]):  # a convex quadrilateral: inside the four sides
            return vel
    f = 1.0 if vdis >= dist else vdis / float(dist)
    return _scale(vel, dt, f, redumax, factor)


def ref_box(p, vel, dt, lo, hi, over, redumax, factor, sides):
    """JDsDampingOp_Box::ReadXml + ComputeDampingCpu, one particle."""
    min1, min2 = np.array(lo[0], float), np.array(lo[1], float)
    max1, max2 = np.array(hi[0], float), np.array(hi[1], float)
    o = float(F32(over))
    over1, over2 = max1 - o, max2 + o
    axis = {"left": 0, "right": 0, "front": 1, "back": 1, "bottom": 2, "top": 2}
    for s in ("top", "back", "right"):
        if s not in sides:
            max2[axis[s]] = over2[axis[s]] = min2[axis[s]]
    for s in ("bottom", "front", "left"):
        if s not in sides:
            max1[axis[s]] = over1[axis[s]] = min1[axis[s]]
    size1, size2 = min1 - max1, max2 - min2
    if not (np.all(over1 <= p) and np.all(p <= over2)) or (np.all(min1 <= p) and np.all(p <= min2)):
        return vel
    f = 1.0
    if np.all(max1 <= p) and np.all(p <= max2):
        f = 0.0
        for a in range(3):
            if size2[a] > 0:
                f = max(f, (p[a] - min2[a]) / size2[a])
            if size1[a] > 0:
                f = max(f, (min1[a] - p[a]) / size1[a])
    return _scale(vel, dt, f, redumax, factor)


def ref_cylinder(p, vel, dt, p1, p2, rmin, rmax, over, redumax, factor):
    dist = F32(rmax - rmin)
    u = np.subtract(p2, p1)
    r = np.linalg.norm(np.cross(p - np.asarray(p1), u)) / np.linalg.norm(u)
    vdis = r - rmin
    if not (0 < vdis <= float(dist + F32(over))):
        return vel
    f = 1.0 if vdis >= dist else vdis / float(dist)
    return _scale(vel, dt, f, redumax, factor)


def _run(rows, pos, vel, dt, ptype=None):
    n = len(pos)
    ptype = np.full(n, ParticleKind.FLUID, np.uint8) if ptype is None else ptype
    v = vel.copy()
    apply_damping(0, n, dt, np.array(rows, np.float64).reshape(len(rows), -1), pos, v, ptype)
    return v


@pytest.fixture
def cloud():
    rng = np.random.default_rng(4)
    pos = rng.uniform(-1.0, 11.0, (4000, 3))
    vel = rng.normal(0.0, 1.0, (4000, 3)).astype(np.float32)
    return pos, vel


def test_plane_zone_with_and_without_domain(cloud):
    pos, vel = cloud
    dt = 0.013
    args = dict(lo=(4.0, 0.0, 0.0), hi=(4.5, 0.5, 0.0), over=1.0, redumax=10.0, factor=(1.0, 0.5, 0.2))
    got = _run([plane_zone(args["lo"], args["hi"], overlimit=1.0, redumax=10.0, factorxyz=(1.0, 0.5, 0.2))],
               pos, vel, dt)
    want = np.array([ref_plane(p, v, dt, **args) for p, v in zip(pos, vel, strict=True)])
    assert np.array_equal(got, want)
    assert 0.05 * len(pos) < np.count_nonzero(np.any(got != vel, axis=1)) < 0.5 * len(pos)
    dom = (-1.2, 5.0, ((5, 2), (5, 8), (10, 8), (10, 2)))  # corners in any order (sorted by angle)
    got = _run([plane_zone((4, 0, 0), (6, 0, 0), overlimit=1.0, redumax=30.0, domain=dom)], pos, vel, dt)
    want = np.array([ref_plane(p, v, dt, (4, 0, 0), (6, 0, 0), 1.0, 30.0, (1, 1, 1), dom)
                     for p, v in zip(pos, vel, strict=True)])
    assert np.array_equal(got, want)
    assert np.count_nonzero(np.any(got != vel, axis=1)) > 50


@pytest.mark.parametrize("sides", [("top", "bottom", "left", "right", "front", "back"), ("right", "top"),
                                   ("left", "front", "back")])
def test_box_zone_directions(cloud, sides):
    pos, vel = cloud
    dt = 0.02
    lo, hi = ((2, 2, 2), (6, 7, 5)), ((1, 0, 1), (8, 8, 9))
    got = _run([box_zone(lo, hi, directions=sides, overlimit=0.5, redumax=12.0, factorxyz=(1, 1, 0.5))], pos, vel, dt)
    want = np.array([ref_box(p, v, dt, lo, hi, 0.5, 12.0, (1, 1, 0.5), set(sides))
                     for p, v in zip(pos, vel, strict=True)])
    assert np.array_equal(got, want)
    assert np.count_nonzero(np.any(got != vel, axis=1)) > 50


@pytest.mark.parametrize("axis", [((3, 4, 0), (3, 4, 2)), ((0, 0, 0), (1, 2, 3))])
def test_cylinder_zone(cloud, axis):
    pos, vel = cloud
    dt = 0.01
    got = _run([cylinder_zone(*axis, 2.0, 4.5, overlimit=1.0, redumax=50.0)], pos, vel, dt)
    want = np.array([ref_cylinder(p, v, dt, *axis, 2.0, 4.5, 1.0, 50.0, (1, 1, 1))
                     for p, v in zip(pos, vel, strict=True)])
    assert np.allclose(got, want, rtol=0, atol=1e-6)  # (|w x u|/|u| in another order of operations)
    assert np.count_nonzero(np.any(got != vel, axis=1)) > 100


def test_zones_compose_and_spare_other_particles(cloud):
    pos, vel = cloud
    dt = 0.5  # a large reduction: clipped to 0
    rows = [plane_zone((0, 0, 0), (1, 0, 0), redumax=10.0), cylinder_zone((3, 4, 0), (3, 4, 2), 1.0, 2.0)]
    ptype = np.full(len(pos), ParticleKind.FLUID, np.uint8)
    ptype[::3] = ParticleKind.FLOATING
    ptype[1::7] = ParticleKind.FIXED
    got = _run(rows, pos, vel, dt, ptype)
    fluid = ptype == ParticleKind.FLUID
    assert np.array_equal(got[~fluid], vel[~fluid])
    one = _run(rows[:1], pos, vel, dt, ptype)
    both = _run(rows[1:], pos, one, dt, ptype)
    assert np.array_equal(got, both)
    # beyond half the plane zone the reduction dt*redumax*f^2 exceeds 1: those velocities are clipped to 0
    beyond = fluid & (pos[:, 0] > 0.5) & (pos[:, 0] <= 1.0) & (np.hypot(pos[:, 0] - 3, pos[:, 1] - 4) > 3)
    assert np.count_nonzero(beyond) > 10 and np.all(got[beyond] == 0.0)


def test_zone_rows_refuse_degenerate_input():
    with pytest.raises(ValueError, match="differ"):
        plane_zone((1, 0, 0), (1, 0, 0))
    with pytest.raises(ValueError, match="differ"):
        cylinder_zone((1, 0, 0), (1, 0, 0), 1.0, 2.0)
