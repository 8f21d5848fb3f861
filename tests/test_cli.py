"""End-to-end CLI on the bundled example: check, gencase, and the files read back with VTK."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sphlink.cli import cli

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"


def test_check_prints_summary():
    res = CliRunner().invoke(cli, ["check", str(EXAMPLE)])
    assert res.exit_code == 0, res.output
    assert "Particles: 5501" in res.output
    assert "cs0=" in res.output and "fixed" in res.output


def test_gencase_writes_readable_files(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    res = CliRunner().invoke(cli, ["gencase", str(EXAMPLE), "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    summary = json.loads((tmp_path / "CaseDambreak2D_summary.json").read_text())
    assert summary["particles"]["total"] == 5501
    assert summary["particles"]["fluid"] == 5000
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(tmp_path / "CaseDambreak2D_All.vtu"))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfPoints() == 5501
    pd = grid.GetPointData()
    mk = vtk_to_numpy(pd.GetArray("mk"))
    typ = vtk_to_numpy(pd.GetArray("type"))
    idp = vtk_to_numpy(pd.GetArray("idp"))
    assert set(np.unique(mk)) == {1, 10}
    assert (typ == 3).sum() == 5000
    assert (idp == np.arange(5501)).all()
    shape = tmp_path / "CaseDambreak2D__Tank_Actual.vtp"
    assert shape.is_file()
    pr = vtk.vtkXMLPolyDataReader()
    pr.SetFileName(str(shape))
    pr.Update()
    poly = pr.GetOutput()
    cell_mk = vtk_to_numpy(poly.GetCellData().GetArray("mk"))
    assert (cell_mk == 1).sum() == 12  # the water column: closed box, 6 faces x 2 triangles
    assert (cell_mk == 10).sum() == 10  # the open-top tank: 5 faces x 2 triangles
    assert not list(tmp_path.glob(".*tmp*")), "temporary files left behind"
