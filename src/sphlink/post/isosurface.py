"""Free-surface meshes of a run, like DualSPHysics' IsoSurface.

Method (per output):

1. The particles selected (``onlytype`` preselects the fluid, as IsoSurface; ``onlymk``, ``onlypos`` as
   :mod:`sphlink.post.partvtk`).
2. A grid of nodes ``distnode_dp``·dp apart (default 0.5; ``distnode`` [m] overrides; IsoSurface's
   ``-distnode_dp``/``-distnode``) over the particles' bounding box grown by 2h plus one node, so the outermost
   nodes are out of every particle's kernel support — or over ``iso_limits`` (``-iso_limits``).
3. At each node the SPH mass field ``M(x) = Σ_j m_j V_j W(x − x_j)``, ``V_j = m_j/ρ_j``, with the solver's
   Wendland kernel (:func:`sphlink.sph.kernels.wendland_w`, support 2h). ``M`` is the kernel-interpolated particle
   mass: massfluid inside the fluid, 0 outside, and the kernel sum ``Σ V_j W`` times massfluid when the masses are
   equal. IsoSurface's default variable is the mass and, "when limit value is not given, the threshold 0.5 of
   kernel sum is considered" (help text): the default level is therefore ``coef``·massfluid with ``coef`` 0.5,
   which for a half-space of fluid lies where the kernel support is half full, i.e. at the edge of the particles'
   volume (the top particle layer + dp/2 for still water). ``level`` [kg] gives it directly;
   ``var="kernelsum"`` uses ``Σ V_j W`` (level ``coef``).
4. Marching cubes (:func:`skimage.measure.marching_cubes`, Lewiner) on the field padded with one layer of zeros:
   the field is below the level on the whole grid border, so the surface is closed (watertight) — round the
   fluid where it lies against a wall (the fluid's field ends about dp/2 beyond the last particles, at the wall's
   interface) and across ``iso_limits`` when they cut the fluid. Vertices are mapped back to metres.
   In 2-D (run dim 2, every particle at one y) the free surface is a line: marching squares
   (:func:`skimage.measure.find_contours`) on the (x, z) field, written as line segments at the particles' y
   (closed curves, for the same reason). A 2-D run has no thickness, so a line is the exact analogue of the 3-D
   surface; extruding it would invent a width.
5. At the vertices, ``vars`` (default ``vel``, IsoSurface's preselection; also ``rhop``, ``press``) by Shepard
   interpolation with kernel-correction limit 0.05 and dummy value 0 (IsoSurface's ``-kclimit``/``-kcdummy``).

Files: ``<outdir>/Surface_XXXX.vtp`` (VTK PolyData, triangles or lines, point data) and ``Surface.pvd``; the
default ``outdir`` is ``<rundir>/surface`` (DualSPHysics' examples write ``-saveiso .../Surface``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from sphlink.io.atomic import write_text_atomic
from sphlink.io.vtk import write_pvd
from sphlink.measure import read_particles
from sphlink.post.partvtk import (
    _table,
    check_filters,
    parse_box,
    particle_mass,
    read_run_info,
    run_outputs,
    select_mask,
)
from sphlink.sph.interpolation import interpolate
from sphlink.sph.kernels import kernel_constants, wendland_w

__all__ = ["Surface", "isosurface", "surface_from_particles", "mass_field", "write_surface", "is_watertight",
           "euler_characteristic", "components", "surface_table"]


@dataclass(frozen=True)
class Surface:
    """An isosurface: ``verts`` (n, 3) [m]; ``cells`` (m, 3) triangles in 3-D or (m, 2) segments in 2-D (vertex
    indices); ``point_data`` per vertex (e.g. ``vel`` (n, 3)); the iso ``level`` and the output ``time`` [s]."""

    verts: np.ndarray
    cells: np.ndarray
    dim: int
    level: float
    time: float = 0.0
    point_data: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def is_line(self) -> bool:
        return self.cells.shape[1] == 2


@njit(cache=True)
def _scatter(pos, weight, origin, step, field, kc, ignore_y):
    nx, ny, nz = field.shape
    rad = 2.0 * float(kc.h)
    rad2 = float(kc.kernel_size2)
    for p in range(pos.shape[0]):
        x, y, z = pos[p, 0], pos[p, 1], pos[p, 2]
        i0 = max(0, int(math.ceil((x - rad - origin[0]) / step)))
        i1 = min(nx - 1, int(math.floor((x + rad - origin[0]) / step)))
        k0 = max(0, int(math.ceil((z - rad - origin[2]) / step)))
        k1 = min(nz - 1, int(math.floor((z + rad - origin[2]) / step)))
        if ignore_y:
            j0, j1 = 0, 0
        else:
            j0 = max(0, int(math.ceil((y - rad - origin[1]) / step)))
            j1 = min(ny - 1, int(math.floor((y + rad - origin[1]) / step)))
        for i in range(i0, i1 + 1):
            dx = origin[0] + i * step - x
            for j in range(j0, j1 + 1):
                dy = 0.0 if ignore_y else origin[1] + j * step - y
                for k in range(k0, k1 + 1):
                    dz = origin[2] + k * step - z
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 <= rad2:
                        field[i, j, k] += weight[p] * wendland_w(np.float32(r2), kc)


def mass_field(pos: np.ndarray, weight: np.ndarray, origin: np.ndarray, step: float, shape: Sequence[int],
               h: float, dim: int) -> np.ndarray:
    """``Σ_j weight_j W(x_node − x_j)`` at the nodes ``origin + step·(i, j, k)`` of a grid of ``shape`` (nx, ny, nz)
    (ny = 1 in 2-D, where y is ignored), with the Wendland kernel of dimension ``dim`` and smoothing length h."""
    out = np.zeros(tuple(int(s) for s in shape), dtype=np.float64)
    if len(pos):
        _scatter(np.ascontiguousarray(pos, dtype=np.float64), np.ascontiguousarray(weight, dtype=np.float64),
                 np.asarray(origin, dtype=np.float64), float(step), out, kernel_constants(dim, h), dim == 2)
    return out


def _grid(pos: np.ndarray, step: float, margin: float, limits: np.ndarray | None, dim: int):
    if limits is not None:
        lo, hi = limits[0].astype(float), limits[1].astype(float)
    else:
        lo, hi = pos.min(axis=0) - margin, pos.max(axis=0) + margin
    shape = np.maximum(np.ceil((hi - lo) / step - 1e-9).astype(np.int64) + 1, 2)
    if dim == 2:
        lo[1] = float(pos[0, 1]) if len(pos) else lo[1]
        shape[1] = 1
    return lo, shape


def surface_from_particles(pos: np.ndarray, rho: np.ndarray, mass: np.ndarray | float, *, h: float, dim: int,
                           dp: float, massfluid: float | None = None, distnode_dp: float = 0.5,
                           distnode: float | None = None, var: str = "mass", coef: float = 0.5,
                           level: float | None = None, iso_limits: Any = None, vel: np.ndarray | None = None,
                           vars: Sequence[str] = ("vel",), rhop0: float = 1000.0, b: float | None = None,
                           gamma: float = 7.0, time: float = 0.0) -> Surface:
    """The isosurface of the particles ``pos`` (n, 3) [m] with densities ``rho`` [kg/m3] and masses ``mass`` [kg]
    (kg/m in 2-D) — see the module docstring for the method and the options. ``vel`` (n, 3) is needed for the
    ``vel`` vertex data, ``b`` (Tait) for ``press``."""
    if var not in ("mass", "kernelsum"):
        raise ValueError(f"var={var!r}: expected 'mass' or 'kernelsum'")
    pos = np.asarray(pos, dtype=np.float64)
    rho = np.asarray(rho, dtype=np.float64)
    mass = np.broadcast_to(np.asarray(mass, dtype=np.float64), rho.shape)
    mf = float(massfluid) if massfluid is not None else (float(np.median(mass)) if len(mass) else 1.0)
    vol = mass / rho
    weight = mass * vol if var == "mass" else vol
    lev = float(level) if level is not None else coef * (mf if var == "mass" else 1.0)
    step = float(distnode) if distnode is not None else distnode_dp * dp
    if not step > 0:
        raise ValueError("the node distance must be positive")
    limits = parse_box(iso_limits)
    empty = Surface(np.zeros((0, 3)), np.zeros((0, 2 if dim == 2 else 3), np.int64), dim, lev, time)
    if len(pos) == 0:
        return empty
    origin, shape = _grid(pos, step, 2.0 * h + step, limits, dim)
    fld = mass_field(pos, weight, origin, step, shape, h, dim)
    if dim == 2:
        verts, cells = _contours(np.pad(fld[:, 0, :], 1), lev, origin, step)
    else:
        verts, cells = _triangles(np.pad(fld, 1), lev, origin, step)
    if len(verts) == 0:
        return empty
    pdata: dict[str, np.ndarray] = {}
    want = [v for v in vars if v in ("vel", "rhop", "rho", "press")]
    if want:
        v = np.zeros((len(pos), 3)) if vel is None else np.asarray(vel, float)
        res = interpolate(verts, pos, v, rho, mass, h, dim, rhop0=rhop0, b=b, gamma=gamma, kclimit=0.05)
        for name in want:
            key = "rho" if name in ("rhop", "rho") else name
            if key == "vel" and vel is None:
                continue
            pdata[key] = np.nan_to_num(res[key], nan=0.0)  # IsoSurface: dummy value 0 where not corrected
    return Surface(verts, cells, dim, lev, time, pdata)


def _triangles(fld: np.ndarray, level: float, origin: np.ndarray, step: float):
    from skimage.measure import marching_cubes

    if not (fld.max() > level):
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    verts, faces, _, _ = marching_cubes(fld, level=level, spacing=(step, step, step), allow_degenerate=False)
    verts = verts + (np.asarray(origin, float) - step)  # the zero padding adds one node before the origin
    return _drop_unused(verts, faces.astype(np.int64))


def _drop_unused(verts: np.ndarray, cells: np.ndarray):
    used = np.unique(cells)
    if len(used) == len(verts):
        return verts, cells
    remap = np.full(len(verts), -1, np.int64)
    remap[used] = np.arange(len(used))
    return verts[used], remap[cells]


def _contours(fld2: np.ndarray, level: float, origin: np.ndarray, step: float):
    from skimage.measure import find_contours

    if not (fld2.max() > level):
        return np.zeros((0, 3)), np.zeros((0, 2), np.int64)
    verts, cells, n = [], [], 0
    for c in find_contours(fld2, level):
        closed = len(c) > 2 and np.allclose(c[0], c[-1])
        pts = c[:-1] if closed else c
        m = len(pts)
        if m < 2:
            continue
        xyz = np.column_stack([origin[0] + (pts[:, 0] - 1) * step, np.full(m, origin[1]),
                               origin[2] + (pts[:, 1] - 1) * step])
        idx = np.arange(m) + n
        seg = np.column_stack([idx, np.roll(idx, -1)]) if closed else np.column_stack([idx[:-1], idx[1:]])
        verts.append(xyz)
        cells.append(seg)
        n += m
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 2), np.int64)
    return np.concatenate(verts), np.concatenate(cells).astype(np.int64)


def _edges(surf: Surface) -> np.ndarray:
    c = surf.cells
    if surf.is_line:
        return c.reshape(-1, 1)  # a segment's "edges" are its end vertices
    return np.sort(np.concatenate([c[:, [0, 1]], c[:, [1, 2]], c[:, [2, 0]]]), axis=1)


def is_watertight(surf: Surface) -> bool:
    """Closed mesh: every triangle edge is shared by exactly two triangles (3-D), every vertex by exactly two
    segments (2-D lines); an empty surface is not."""
    if len(surf.cells) == 0:
        return False
    _, counts = np.unique(_edges(surf), axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def euler_characteristic(surf: Surface) -> int:
    """V − E + F of a triangle mesh (2 per closed sphere-like component, 2 − 2g for genus g)."""
    if surf.is_line:
        raise ValueError("a line has no Euler characteristic of a surface")
    nedges = len(np.unique(_edges(surf), axis=0))
    return int(len(np.unique(surf.cells)) - nedges + len(surf.cells))


def components(surf: Surface) -> int:
    """Connected pieces of the mesh (scipy connected components over the cells)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    if len(surf.cells) == 0:
        return 0
    c = surf.cells
    a, b = np.concatenate([c[:, k] for k in range(c.shape[1])]), np.concatenate(
        [c[:, (k + 1) % c.shape[1]] for k in range(c.shape[1])])
    n = len(surf.verts)
    g = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    used = np.unique(c)
    ncomp, labels = connected_components(g, directed=False)
    return int(len(np.unique(labels[used])))


def _size(surf: Surface) -> float:
    v, c = surf.verts, surf.cells
    if len(c) == 0:
        return 0.0
    if surf.is_line:
        return float(np.linalg.norm(v[c[:, 1]] - v[c[:, 0]], axis=1).sum())
    return float(0.5 * np.linalg.norm(np.cross(v[c[:, 1]] - v[c[:, 0]], v[c[:, 2]] - v[c[:, 0]]), axis=1).sum())


def _b64(arr: np.ndarray) -> str:
    import base64

    raw = np.ascontiguousarray(arr).tobytes()
    return base64.b64encode(np.array([len(raw)], dtype=np.uint32).tobytes() + raw).decode("ascii")


def write_surface(path: str | Path, surf: Surface) -> None:
    """A :class:`Surface` as VTK PolyData XML (``.vtp``, binary inline): triangles as ``Polys``, segments as
    ``Lines``, ``point_data`` as point arrays; written atomically."""
    verts = np.asarray(surf.verts, dtype=np.float64).reshape(-1, 3)
    cells = np.asarray(surf.cells, dtype=np.int64)
    npc = cells.shape[1] if cells.ndim == 2 else 3
    offsets = np.arange(1, len(cells) + 1, dtype=np.int64) * npc
    pd = ""
    for name, vals in surf.point_data.items():
        vals = np.asarray(vals, dtype=np.float64)
        ncomp = 1 if vals.ndim == 1 else vals.shape[1]
        pd += f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{ncomp}" format="binary">' \
              f"{_b64(vals)}</DataArray>"
    tag, count = ("Lines", "NumberOfLines") if npc == 2 else ("Polys", "NumberOfPolys")
    text = (
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt32">\n<PolyData>\n'
        f'<Piece NumberOfPoints="{len(verts)}" {count}="{len(cells)}">\n'
        f"<PointData>{pd}</PointData>\n"
        f'<Points><DataArray type="Float64" NumberOfComponents="3" format="binary">{_b64(verts)}'
        "</DataArray></Points>\n"
        f'<{tag}><DataArray type="Int64" Name="connectivity" format="binary">{_b64(cells.ravel())}</DataArray>'
        f'<DataArray type="Int64" Name="offsets" format="binary">{_b64(offsets)}</DataArray></{tag}>\n'
        "</Piece>\n</PolyData>\n</VTKFile>\n"
    )
    write_text_atomic(path, text)


def surface_table(surfaces: Sequence[Surface], frame: bool | None = None):
    """One row per surface: time, vertices, cells, area [m²] (length [m] in 2-D), zmin/zmax [m], watertight —
    a pandas DataFrame (``frame`` None: when pandas is installed) or a dict of arrays."""
    def col(f, dtype=float):
        return np.asarray([f(s) for s in surfaces], dtype=dtype)

    return _table({
        "time": col(lambda s: s.time), "vertices": col(lambda s: len(s.verts), np.int64),
        "cells": col(lambda s: len(s.cells), np.int64), "size": col(_size),
        "zmin": col(lambda s: s.verts[:, 2].min() if len(s.verts) else np.nan),
        "zmax": col(lambda s: s.verts[:, 2].max() if len(s.verts) else np.nan),
        "watertight": col(is_watertight, bool)}, frame)


def isosurface(rundir: str | Path, outdir: str | Path | None = None, *, name: str = "Surface",
               first: int | None = None, last: int | None = None, onlymk: Any = None, onlytype: Any = None,
               onlypos: Any = None, distnode_dp: float = 0.5, distnode: float | None = None, var: str = "mass",
               coef: float = 0.5, level: float | None = None, iso_limits: Any = None,
               vars: Sequence[str] = ("vel",), save: bool = True, progress: bool = True) -> list[Surface]:
    """The free surface of every output of the run folder ``rundir`` (see the module docstring), written to
    ``<outdir>/<name>_XXXX.vtp`` + ``<name>.pvd`` (``save``; default ``outdir`` ``<rundir>/surface``).

    Returns the :class:`Surface` objects (NumPy arrays), in output order; :func:`surface_table` summarises them.
    """
    from tqdm import tqdm

    rundir = Path(rundir)
    info = read_run_info(rundir)
    dim, dp, h = int(info["dim"]), float(info["dp"]), float(info["h"])
    outdir = Path(outdir) if outdir is not None else rundir / "surface"
    check_filters(onlymk=onlymk, onlytype=onlytype, onlypos=onlypos)
    parse_box(iso_limits)
    surfaces, entries = [], []
    for num, t, f in tqdm(run_outputs(rundir, first, last), desc="isosurface", unit="file", disable=not progress):
        data = read_particles(f)
        mask = select_mask(data, onlymk=onlymk, onlytype=onlytype, onlypos=onlypos, default_types=("fluid",),
                           dim=dim)
        mass = particle_mass(data, info)[mask]
        surf = surface_from_particles(
            data["pos"][mask], data["rho"][mask], mass, h=h, dim=dim, dp=dp, massfluid=float(info["massfluid"]),
            distnode_dp=distnode_dp, distnode=distnode, var=var, coef=coef, level=level, iso_limits=iso_limits,
            vel=np.asarray(data["vel"], float)[mask], vars=vars, rhop0=float(info.get("rhop0", 1000.0)),
            b=info.get("b"), gamma=float(info.get("gamma", 7.0)), time=t)
        surfaces.append(surf)
        if save:
            fname = f"{name}_{num:04d}.vtp"
            write_surface(outdir / fname, surf)
            entries.append((t, fname))
    if save:
        write_pvd(outdir / f"{name}.pvd", entries)
    return surfaces

