"""VTK drawings of the multibody set-up (spec §5.4): ``CfgChrono_Scheme.vtk`` and the spring files.

Legacy VTK PolyData, ASCII, with the cell field ``Mk`` (DualSPHysics mk = mkbound + MkBoundFirst),
written atomically (:mod:`sphlink.io.atomic`).  Glyph sizes use ``ds = dp·schemescale`` [m]:

* floating body: a 3D cross at its centre, half-size 2ds;
* hinge and pulley: a cylinder of radius 1.5ds from ``rotpoint - 2ds·u`` to ``rotpoint + 2ds·u``
  (``u`` = unit rotvector, used as given);
* spheric: a sphere of radius 2ds at ``rotpoint``;
* pointline: a sphere at ``rotpoint`` (or cylinders of radius 1.5ds along rotvector and rotvector2,
  ±4ds), plus a line along slidingvector of half-length 16ds;
* linear spring and Coulomb damper: the helix (or line) of :func:`spring_polyline` from point_fb1
  to point_fb2, plus cubes of side 2ds at both ends (the second one with body2's mk).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from sphlink.case.chrono import ChronoDef, SpringVtkDef
from sphlink.io.atomic import write_text_atomic

__all__ = ["write_chrono_scheme", "spring_polyline", "write_springs_vtk", "SEGMENTS_PER_TURN"]

SEGMENTS_PER_TURN = 28  # DualSPHysics draws every spring turn with 28 segments (nside is only a switch)
_CYL_SIDES = 16
_SPHERE_LAT, _SPHERE_LON = 8, 16


def _unit(v: Sequence[float]) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(a))
    if n == 0.0:
        raise ValueError("zero vector has no direction")
    return a / n


def _basis(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to the unit vector ``u`` and to each other."""
    ref = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(u, ref)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(u, e1)


def spring_polyline(p1: Sequence[float], p2: Sequence[float], rest_length: float, svtk: SpringVtkDef | None,
                    ds: float) -> np.ndarray:
    """Points ``(n, 3)`` [m] of the drawing of a spring from ``p1`` to ``p2``.

    ``svtk.nside`` <= 0: nothing (0 points); 1: the straight line; > 1: a helix of radius
    ``ds·radius`` with straight end caps of length ``ds·radius/2``, drawn for the rest length
    [m] with one turn every ``ds·length`` and 28 segments per turn, then stretched along the axis
    by ``|p2 - p1| / rest_length``.  When the rest length leaves no room for a coil (or the ends
    coincide) the straight line is returned.
    """
    svtk = svtk if svtk is not None else SpringVtkDef()
    a = np.asarray(p1, dtype=float)
    b = np.asarray(p2, dtype=float)
    if svtk.nside <= 0:
        return np.zeros((0, 3))
    line = np.vstack([a, b])
    length = float(np.linalg.norm(b - a))
    radius = ds * svtk.radius
    cap = radius / 2.0
    coil = rest_length - 2.0 * cap
    pitch = ds * svtk.length
    if svtk.nside == 1 or length == 0.0 or rest_length <= 0.0 or coil <= 0.0 or pitch <= 0.0:
        return line
    nseg = max(1, round(coil / pitch * SEGMENTS_PER_TURN))
    u = (b - a) / length
    e1, e2 = _basis(u)
    stretch = length / rest_length
    k = np.arange(nseg + 1)
    axial = (cap + coil * k / nseg) * stretch
    ang = 2.0 * math.pi * k / SEGMENTS_PER_TURN
    helix = a + np.outer(axial, u) + radius * (np.outer(np.cos(ang), e1) + np.outer(np.sin(ang), e2))
    return np.vstack([a, a + cap * stretch * u, helix, b - cap * stretch * u, b])


class _PolyData:
    """Points plus line and polygon cells, each cell with an mk."""

    def __init__(self) -> None:
        self.points: list[np.ndarray] = []
        self.npoints = 0
        self.lines: list[tuple[list[int], int]] = []
        self.polys: list[tuple[list[int], int]] = []

    def add_points(self, pts: np.ndarray) -> list[int]:
        pts = np.asarray(pts, dtype=float).reshape(-1, 3)
        ids = list(range(self.npoints, self.npoints + len(pts)))
        self.points.append(pts)
        self.npoints += len(pts)
        return ids

    def polyline(self, pts: np.ndarray, mk: int) -> None:
        if len(pts) >= 2:
            self.lines.append((self.add_points(pts), mk))

    def cross(self, c: np.ndarray, half: float, mk: int) -> None:
        for axis in np.eye(3):
            self.polyline(np.vstack([c - half * axis, c + half * axis]), mk)

    def cylinder(self, p0: np.ndarray, p1: np.ndarray, radius: float, mk: int) -> None:
        e1, e2 = _basis(_unit(p1 - p0))
        ang = 2.0 * math.pi * np.arange(_CYL_SIDES) / _CYL_SIDES
        ring = radius * (np.outer(np.cos(ang), e1) + np.outer(np.sin(ang), e2))
        i0 = self.add_points(p0 + ring)
        i1 = self.add_points(p1 + ring)
        n = _CYL_SIDES
        for j in range(n):
            self.polys.append(([i0[j], i0[(j + 1) % n], i1[(j + 1) % n], i1[j]], mk))
        self.polys.append((i0[::-1], mk))
        self.polys.append((i1, mk))

    def sphere(self, c: np.ndarray, radius: float, mk: int) -> None:
        top = self.add_points(c + [0.0, 0.0, radius])[0]
        rings = []
        for i in range(1, _SPHERE_LAT):
            th = math.pi * i / _SPHERE_LAT
            ph = 2.0 * math.pi * np.arange(_SPHERE_LON) / _SPHERE_LON
            pts = c + radius * np.column_stack([math.sin(th) * np.cos(ph), math.sin(th) * np.sin(ph),
                                                np.full(_SPHERE_LON, math.cos(th))])
            rings.append(self.add_points(pts))
        bottom = self.add_points(c - [0.0, 0.0, radius])[0]
        n = _SPHERE_LON
        for j in range(n):
            self.polys.append(([top, rings[0][j], rings[0][(j + 1) % n]], mk))
            self.polys.append(([bottom, rings[-1][(j + 1) % n], rings[-1][j]], mk))
        for r0, r1 in zip(rings, rings[1:], strict=False):
            for j in range(n):
                self.polys.append(([r0[j], r1[j], r1[(j + 1) % n], r0[(j + 1) % n]], mk))

    def box(self, c: np.ndarray, size: float, mk: int) -> None:
        h = size / 2.0
        corners = np.array([[x, y, z] for z in (-h, h) for y in (-h, h) for x in (-h, h)])
        i = self.add_points(c + corners)
        for face in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
            self.polys.append(([i[k] for k in face], mk))

    def text(self, title: str, with_mk: bool = True) -> str:
        pts = np.vstack(self.points) if self.points else np.zeros((0, 3))
        out = ["# vtk DataFile Version 3.0", title, "ASCII", "DATASET POLYDATA", f"POINTS {len(pts)} double"]
        out.extend(f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in pts)
        for name, cells in (("LINES", self.lines), ("POLYGONS", self.polys)):
            if cells:
                size = sum(len(ids) + 1 for ids, _ in cells)
                out.append(f"{name} {len(cells)} {size}")
                out.extend(" ".join(str(v) for v in [len(ids), *ids]) for ids, _ in cells)
        mks = [mk for _, mk in self.lines] + [mk for _, mk in self.polys]  # VTK order: lines, then polygons
        if mks and with_mk:
            out += [f"CELL_DATA {len(mks)}", "SCALARS Mk int 1", "LOOKUP_TABLE default"]
            out.extend(str(int(m)) for m in mks)
        return "\n".join(out) + "\n"


def write_chrono_scheme(path: str | Path, chrono: ChronoDef, centers: Mapping[str, Sequence[float]],
                        mk_of_body: Mapping[str, int], dp: float) -> None:
    """Write ``CfgChrono_Scheme.vtk``: glyphs of the floating bodies and of every link (module doc).

    ``centers`` gives the centre [m] of every floating body by name, ``mk_of_body`` the mk of
    every body (:func:`sphlink.case.chrono.chrono_body_mks`), ``dp`` the particle spacing [m].
    """
    ds = dp * chrono.schemescale
    poly = _PolyData()
    for body in chrono.floating_bodies():
        if body.name not in centers:
            raise ValueError(f"no centre given for floating body '{body.name}'")
        poly.cross(np.asarray(centers[body.name], dtype=float), 2.0 * ds, mk_of_body[body.name])
    for link in chrono.links:
        mk1 = mk_of_body[link.body1]
        if link.kind in ("hinge", "pulley"):
            assert link.rotpoint is not None and link.rotvector is not None
            c, u = np.asarray(link.rotpoint, dtype=float), _unit(link.rotvector)
            poly.cylinder(c - 2.0 * ds * u, c + 2.0 * ds * u, 1.5 * ds, mk1)
        elif link.kind == "spheric":
            assert link.rotpoint is not None
            poly.sphere(np.asarray(link.rotpoint, dtype=float), 2.0 * ds, mk1)
        elif link.kind == "pointline":
            assert link.rotpoint is not None and link.slidingvector is not None
            c = np.asarray(link.rotpoint, dtype=float)
            if link.rotvector is None:
                poly.sphere(c, 2.0 * ds, mk1)
            for vec in (link.rotvector, link.rotvector2):
                if vec is not None:
                    u = _unit(vec)
                    poly.cylinder(c - 4.0 * ds * u, c + 4.0 * ds * u, 1.5 * ds, mk1)
            s = _unit(link.slidingvector)
            poly.polyline(np.vstack([c - 16.0 * ds * s, c + 16.0 * ds * s]), mk1)
        elif link.is_spring:
            assert link.point_fb1 is not None and link.point_fb2 is not None and link.rest_length is not None
            if link.body2 is None:
                raise ValueError(f"Link without two bodies reference. ('{link.name}')")
            svtk = link.savevtk if link.savevtk is not None else SpringVtkDef()
            if svtk.nside <= 0:
                svtk = SpringVtkDef(1, svtk.radius, svtk.length)  # the scheme always shows the spring
            poly.polyline(spring_polyline(link.point_fb1, link.point_fb2, link.rest_length, svtk, ds), mk1)
            poly.box(np.asarray(link.point_fb1, dtype=float), 2.0 * ds, mk1)
            poly.box(np.asarray(link.point_fb2, dtype=float), 2.0 * ds, mk_of_body[link.body2])
        else:  # pragma: no cover - LinkDef kinds are validated by the reader
            raise ValueError(f"Type of link is not supported. ('{link.kind}')")
    write_text_atomic(path, poly.text("CfgChrono_Scheme (sphlink)"))


def write_springs_vtk(path: str | Path, lines: Sequence[np.ndarray], mks: Sequence[int] | None = None) -> None:
    """Write the spring drawings (``SpringVtk/Chrono_Springs_%04d.vtk``): one polyline per spring.

    ``lines`` are point arrays from :func:`spring_polyline` (empty ones are skipped); ``mks`` adds
    the cell field ``Mk`` (one value per entry of ``lines``).
    """
    if mks is not None and len(mks) != len(lines):
        raise ValueError("mks needs one value per line")
    poly = _PolyData()
    for i, pts in enumerate(lines):
        poly.polyline(np.asarray(pts, dtype=float).reshape(-1, 3), int(mks[i]) if mks is not None else 0)
    write_text_atomic(path, poly.text("Chrono_Springs (sphlink)", with_mk=mks is not None))
