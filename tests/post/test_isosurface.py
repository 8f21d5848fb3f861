"""sphlink.post.isosurface: the free surface of still water (height, flatness) and closed dam-break meshes.

Run folders come from short, coarse Simulation runs (module-scoped, threads=1); a synthetic lattice checks the
method without the solver.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sphlink.measure import load_run, read_particles
from sphlink.post.isosurface import (
    components,
    euler_characteristic,
    is_watertight,
    isosurface,
    surface_from_particles,
    surface_table,
)
from sphlink.post.partvtk import read_run_info
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[2]
STILL2D = ROOT / "tests" / "data" / "mdbc" / "CaseStillTank2D_Def.xml"
STILL3D = ROOT / "tests" / "data" / "mdbc" / "CaseStillTank3D_Def.xml"
DAMBREAK2D = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"
DAMBREAK3D = ROOT / "examples" / "dambreak3d" / "CaseDambreak3D_Def.xml"


def _run(case, out, **kw):
    Simulation(case, out, threads=1, **kw).run()
    return out


@pytest.fixture(scope="module")
def still2d(tmp_path_factory):
    return _run(STILL2D, tmp_path_factory.mktemp("still2d"), tmax=0.05, tout=0.05)


@pytest.fixture(scope="module")
def still3d(tmp_path_factory):
    return _run(STILL3D, tmp_path_factory.mktemp("still3d"), tmax=0.02, tout=0.02)


@pytest.fixture(scope="module")
def dambreak3d(tmp_path_factory):
    return _run(DAMBREAK3D, tmp_path_factory.mktemp("db3d"), dp=0.04, tmax=0.3, tout=0.1)


@pytest.fixture(scope="module")
def dambreak2d(tmp_path_factory):
    return _run(DAMBREAK2D, tmp_path_factory.mktemp("db2d"), dp=0.04, tmax=0.3, tout=0.1)


def _top_heights(rundir, surf, k):
    """z of the upper-surface vertices above the inner particle columns: horizontal distance >= dp from the
    outermost fluid particles (the surface rounds off over the last dp where it meets the walls)."""
    info = read_run_info(rundir)
    data = read_particles(load_run(rundir).files[k])
    p = data["pos"][data["type"] == 3]
    v = surf.verts
    dp = info["dp"]
    sel = v[:, 2] > 0.5 * p[:, 2].max()
    axes = [0] if info["dim"] == 2 else [0, 1]
    for a in axes:
        sel &= (v[:, a] >= p[:, a].min() + dp) & (v[:, a] <= p[:, a].max() - dp)
    return v[sel, 2]


@pytest.mark.parametrize("case,depth", [("still2d", 0.30), ("still3d", 0.20)])
def test_still_water_surface_flat_at_the_water_height(case, depth, request):
    """The right height: the case files fill the water H above the boundary interface (z = dp/2), so the top
    particle layer is at z = H and the water's volume ends dp/2 above it: surface z = H + dp/2 (read from the case
    comments; the hydrostatic compression in the short runs lowers it by < 0.5 mm)."""
    rundir = request.getfixturevalue(case)
    dp = read_run_info(rundir)["dp"]
    surfaces = isosurface(rundir, progress=False)
    assert len(surfaces) == 2  # t = 0 and the last output
    target = depth + dp / 2
    for k, s in enumerate(surfaces):
        z = _top_heights(rundir, s, k)
        assert len(z) >= 4
        assert np.ptp(z) < dp / 4, f"surface not flat: spread {np.ptp(z):.2e} m"
        assert np.abs(z - target).max() < dp / 4, f"surface {z.mean():.5f} m, expected {target:.5f} m"
        assert is_watertight(s)
    # files: one .vtp per output + the .pvd
    out = rundir / "surface"
    assert sorted(p.name for p in out.glob("*.vtp")) == ["Surface_0000.vtp", "Surface_0001.vtp"]
    assert (out / "Surface.pvd").is_file()


def test_dambreak3d_surface_watertight(dambreak3d):
    """Watertightness: every triangle edge is shared by exactly two triangles, and the Euler characteristic is
    2 per connected piece (closed surfaces of genus 0). The field is padded with zeros (no fluid) beyond the grid,
    so marching cubes closes the surface where the fluid lies against the tank walls."""
    surfaces = isosurface(dambreak3d, progress=False)
    assert len(surfaces) == 4
    for s in surfaces:
        assert s.cells.shape[1] == 3 and len(s.cells) > 1000
        assert is_watertight(s)
        assert euler_characteristic(s) == 2 * components(s)
        assert "vel" in s.point_data and s.point_data["vel"].shape == s.verts.shape
    # the column collapses: the top of the surface comes down
    table = surface_table(surfaces, frame=False)
    assert table["zmax"][-1] < table["zmax"][0] - 0.03
    assert table["watertight"].all()


def test_dambreak3d_iso_limits_still_closed(dambreak3d):
    """Limits that cut the fluid (half the tank's width): the surface is still closed, capped at the limits."""
    s = isosurface(dambreak3d, first=1, last=1, iso_limits="-0.1:-0.1:-0.1:1.7:0.3:0.5", save=False,
                   progress=False)[0]
    assert is_watertight(s)
    assert s.verts[:, 1].max() <= 0.3 + 0.04  # at most one node beyond the limit


def test_dambreak2d_contours_closed(dambreak2d):
    surfaces = isosurface(dambreak2d, progress=False)
    y0 = read_particles(load_run(dambreak2d).files[0])["pos"][0, 1]
    for s in surfaces:
        assert s.is_line and len(s.cells) > 50
        assert is_watertight(s)  # every vertex ends exactly two segments: closed curves
        assert np.allclose(s.verts[:, 1], y0)


def test_vtp_file_reads_back(still2d, dambreak3d):
    vtk = pytest.importorskip("vtk")
    for rundir, cells_attr in ((dambreak3d, "GetNumberOfPolys"), (still2d, "GetNumberOfLines")):
        surf = isosurface(rundir, first=0, last=0, progress=False)[0]
        reader = vtk.vtkXMLPolyDataReader()
        reader.SetFileName(str(rundir / "surface" / "Surface_0000.vtp"))
        reader.Update()
        poly = reader.GetOutput()
        assert poly.GetNumberOfPoints() == len(surf.verts)
        assert getattr(poly, cells_attr)() == len(surf.cells)
        assert poly.GetPointData().GetArray("vel").GetNumberOfComponents() == 3


def test_synthetic_block_level_options():
    """A lattice block (2-D, dp = 0.01, top row at 0.30): the surface at the block's volume edge 0.305, and the
    level options move it (a higher level lies inside the water)."""
    dp = 0.01
    h = 1.2 * np.sqrt(2) * dp
    xs, zs = np.arange(0, 0.5 + 1e-9, dp), np.arange(0, 0.3 + 1e-9, dp)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    pos = np.column_stack([X.ravel(), np.zeros(X.size), Z.ravel()])
    rho = np.full(len(pos), 1000.0)
    m = 1000 * dp * dp
    kw = dict(h=h, dim=2, dp=dp, massfluid=m, vars=())
    s = surface_from_particles(pos, rho, m, **kw)
    top = s.verts[(s.verts[:, 2] > 0.2) & (s.verts[:, 0] > 0.05) & (s.verts[:, 0] < 0.45), 2]
    assert np.abs(top - 0.305).max() < dp / 10
    s2 = surface_from_particles(pos, rho, m, var="kernelsum", **kw)
    assert np.allclose(s2.verts, s.verts)  # equal masses: mass = massfluid x kernel sum
    s3 = surface_from_particles(pos, rho, m, level=0.9 * m, **kw)
    assert s3.verts[:, 2].max() < s.verts[:, 2].max() - dp / 4
    assert surface_from_particles(pos[:0], rho[:0], m, **kw).cells.shape == (0, 2)
