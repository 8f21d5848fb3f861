"""sphlink.post.flow: an exact rate from synthetic particle files, and the dam-break front through a box."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sphlink.io.vtk import write_particles_vtu, write_pvd
from sphlink.post.flow import FlowBox, flow, parse_flow_box
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[2]
DAMBREAK2D = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"


def _synthetic_run(folder: Path, dp=0.01, u=0.5, dt=0.1, nout=8, lanes=5):
    """A 2-D stream of fluid particles on a dp lattice moving at u along x (5 dp per output interval), plus a row
    of fixed boundary particles in the box (to check that the fluid is preselected)."""
    nx = 200
    ix, iz = np.meshgrid(np.arange(nx), np.arange(lanes), indexing="ij")
    x0 = -1.0 + (ix.ravel() + 0.5) * dp  # half a dp off the box faces at x = 0.5 and 1.0
    z = (iz.ravel() + 0.5) * dp
    idp = np.arange(len(x0), dtype=np.int64)
    wall_x = np.arange(0.5, 1.0, dp) + 0.25 * dp
    (folder / "particles").mkdir(parents=True)
    entries = []
    for k in range(nout):
        t = k * dt
        pos = np.column_stack([np.concatenate([x0 + u * t, wall_x]), np.zeros(len(x0) + len(wall_x)),
                               np.concatenate([z, np.full(len(wall_x), -dp)])])
        n = len(pos)
        fields = {"vel": np.tile(np.array([u, 0, 0], np.float32), (n, 1)), "rho": np.full(n, 1000, np.float32),
                  "press": np.zeros(n, np.float32),
                  "mk": np.concatenate([np.ones(len(x0)), np.full(len(wall_x), 11)]).astype(np.int32),
                  "type": np.concatenate([np.full(len(x0), 3), np.zeros(len(wall_x))]).astype(np.int32),
                  "idp": np.concatenate([idp, len(x0) + np.arange(len(wall_x))]).astype(np.int64)}
        write_particles_vtu(folder / "particles" / f"Part_{k:04d}.vtu", pos, fields)
        entries.append((t, f"particles/Part_{k:04d}.vtu"))
    write_pvd(folder / "Synthetic.pvd", entries)
    (folder / "run_info.json").write_text(json.dumps({"dim": 2, "dp": dp, "h": 1.2 * np.sqrt(2) * dp,
                                                      "massfluid": 1000 * dp * dp, "massbound": 1000 * dp * dp,
                                                      "rhop0": 1000.0}))
    return folder


def test_parse_flow_box():
    b = parse_flow_box("gate:0.5,-1,-0.1:1.0,1,0.2")
    assert b == FlowBox("gate", (0.5, -1.0, -0.1), (1.0, 1.0, 0.2))
    assert parse_flow_box("0,0,0:1,1,1", 1).name == "Box2"
    with pytest.raises(ValueError):
        parse_flow_box("gate:0,0,0:1,1")
    with pytest.raises(ValueError):
        parse_flow_box("1gate:0,0,0:1,1,1")


def test_uniform_stream_exact_rate(tmp_path):
    dp, u, dt, lanes = 0.01, 0.5, 0.1, 5
    run = _synthetic_run(tmp_path / "run", dp, u, dt, lanes=lanes)
    csv = tmp_path / "flow.csv"
    t = flow(run, ["gate:0.5,-1,-1:1.0,1,1"], csv=csv, progress=False, frame=False)
    # the front (x = -1 + 200 dp + u t = 1.0 + u t) is beyond the box from the start: the box is full
    # 50 columns x 5 lanes, each interval 5 columns enter and 5 leave
    per_step = round(u * dt / dp) * lanes
    assert (t["gate_count"] == 50 * lanes).all()
    assert (t["gate_in"][1:] == per_step).all() and (t["gate_out"][1:] == per_step).all()
    # volume rate through the inlet face: u x (lanes dp) [m2/s per metre of width]
    np.testing.assert_allclose(t["gate_flow_in"][1:], u * lanes * dp, rtol=1e-9)
    np.testing.assert_allclose(t["gate_flow"][1:], 0.0, atol=1e-12)
    assert np.isnan(t["gate_flow_in"][0])
    assert t["gate_in_acc"][-1] == per_step * 7
    np.testing.assert_allclose(t["gate_vol"], 50 * lanes * dp * dp)
    text = csv.read_text().splitlines()
    assert text[0].startswith("part;time;gate_count;gate_in;gate_out")
    assert len(text) == 9
    # l/s and a box around the stream's tail: particles only leave it
    t2 = flow(run, ["tail:-1.1,-1,-1:-0.5,1,1"], units="l/s", progress=False, frame=False)
    assert (t2["tail_in"][1:] == 0).all()
    np.testing.assert_allclose(t2["tail_flow_out"][1:], 1000 * u * lanes * dp, rtol=1e-9)


def test_dambreak_front_enters_box(tmp_path):
    pd = pytest.importorskip("pandas")
    run = tmp_path / "db2d"
    Simulation(DAMBREAK2D, run, dp=0.04, tmax=0.3, tout=0.05, threads=1).run()
    df = flow(run, ["downstream:1.1,-1,-0.1:10.0,1,3.0"], progress=False)
    assert isinstance(df, pd.DataFrame)
    count = df["downstream_count"].to_numpy()
    assert count[0] == 0 and count[-1] > 10  # the front has passed x = 1.1
    assert np.all(np.diff(count) >= 0)  # fluid only enters the downstream part in this early phase
    assert (df["downstream_out"] == 0).all()
    assert df["downstream_flow_in"].iloc[-1] > 0
    np.testing.assert_allclose(df["downstream_vol"], count * 0.04**2)
