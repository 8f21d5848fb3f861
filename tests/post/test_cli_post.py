"""The post-processing commands end to end on a small floating-box run (CliRunner): files written, user errors
as one located line with exit code 2."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sphlink.cli import cli
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "floating2d" / "CaseFloatingBox2D_Def.xml"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("cli_post") / "run"
    with Simulation(CASE, out, dp=0.05, tmax=0.03, tout=0.01, threads=1) as sim:
        sim.run(progress=False)
    return out


def test_forces_floatinfo_and_plot_commands(run_dir):
    runner = CliRunner()
    res = runner.invoke(cli, ["forces", str(run_dir), "--mkbound", "1", "--no-progress", "-o",
                              str(run_dir / "F.csv")])
    assert res.exit_code == 0, res.output
    rows = (run_dir / "F.csv").read_text().splitlines()
    assert rows[0].startswith("Part;Time [s];ForceFluid.x [N]") and len(rows) == 1 + 4
    fz = np.array([float(r.split(";")[4]) for r in rows[2:]])
    assert np.all(fz > 0)  # the water holds the box up
    res = runner.invoke(cli, ["floatinfo", str(run_dir)])
    assert res.exit_code == 0, res.output
    assert (run_dir / "FloatingMotion_mk1.csv").exists()
    res = runner.invoke(cli, ["plot", str(run_dir), "--no-energy", "--no-progress"])
    assert res.exit_code == 0, res.output
    pngs = sorted(p.name for p in (run_dir / "plots").glob("*.png"))
    assert "Run_dt.png" in pngs and "Floating_mk1.png" in pngs


@pytest.mark.parametrize("args, message", [
    (["forces", "{run}", "--mkbound", "9"], "no boundary or floating particle"),
    (["forces", "{run}", "--mk", "1,x"], "not a comma-separated list"),
    (["floatinfo", "{run}/particles"], "floatings.csv"),
])
def test_post_command_errors_are_one_line(run_dir, args, message):
    res = CliRunner().invoke(cli, [a.format(run=run_dir) for a in args] + (["--no-progress"] if args[0] == "forces"
                                                                            else []))
    assert res.exit_code == 2, res.output
    assert message in res.output and "Traceback" not in res.output


def test_isosurface_partvtk_and_flow_commands(run_dir):
    runner = CliRunner()
    res = runner.invoke(cli, ["isosurface", str(run_dir), "--no-progress"])
    assert res.exit_code == 0, res.output
    assert "closed: 4/4" in res.output
    surface = run_dir / "surface"
    assert len(list(surface.glob("Surface_*.vtp"))) == 4 and (surface / "Surface.pvd").exists()
    res = runner.invoke(cli, ["partvtk", str(run_dir), "--type", "floating", "--csv", "--no-progress"])
    assert res.exit_code == 0, res.output
    rows = (run_dir / "partvtk" / "Part_0000.csv").read_text().splitlines()
    assert rows[0].startswith("Pos.x") and len(rows) > 1
    res = runner.invoke(cli, ["flow", str(run_dir), "--box", "all:-1,-1,-1:3,1,2", "--no-progress"])
    assert res.exit_code == 0, res.output
    assert (run_dir / "FlowBoxes.csv").exists()
    res = runner.invoke(cli, ["flow", str(run_dir), "--box", "bad", "--no-progress"])
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
