"""The run end to end: CLI, outputs (VTU/PVD/Run.csv), Ctrl-C safety, blow-up diagnostics, dam break.

Dam-break references (tests/data): DualSPHysics v5.4 front positions for CaseDambreakVal2D at dp = 0.01
(issue #3) and the Koshizuka & Oka (1996) experiment.
"""

from __future__ import annotations

import csv
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sphlink.cli import cli
from sphlink.measure import front_position, load_run, read_particles
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"
DATA = Path(__file__).parent / "data"


def read_csv(path: Path) -> dict[str, np.ndarray]:
    rows = [r for r in path.read_text().splitlines() if r and not r.startswith("#")]
    reader = csv.DictReader(rows)
    data = list(reader)
    return {k: np.array([float(r[k]) for r in data]) for k in reader.fieldnames}


def test_cli_run_outputs(tmp_path):
    out = tmp_path / "run"
    res = CliRunner().invoke(cli, ["run", str(EXAMPLE), "-o", str(out), "--tmax", "0.03", "--tout", "0.01",
                                   "--no-progress"])
    assert res.exit_code == 0, res.output
    assert "finished at t=" in res.output
    run = load_run(out)
    assert len(run.files) == 4 and run.times[0] == 0.0
    assert np.all(np.diff(run.times) > 0) and run.times[-1] >= 0.03 - 1e-9
    d = read_particles(run.files[-1])
    assert set(d) >= {"pos", "vel", "rho", "press", "mk", "type", "idp"}
    assert (d["idp"] == np.arange(5501)).all()  # sorted by id
    assert np.isfinite(d["vel"]).all() and (d["rho"] > 900).all()
    table = read_csv(out / "Run.csv")
    assert len(table["time"]) == 4
    assert (np.diff(table["steps"]) > 0).all()
    for k in ("t_neighbours", "t_interaction", "t_integration", "t_output", "dt_min", "dt_mean"):
        assert k in table
    assert not list(out.rglob(".*tmp*"))


def test_forced_divergence_stops_with_diagnostic(tmp_path):
    """DtFixed 100x too large: the run stops naming step, time and quantity; outputs stay intact."""
    out = tmp_path / "run"
    case_text = EXAMPLE.read_text().replace('<parameter key="CoefDtMin" value="0.05" />',
                                            '<parameter key="DtFixed" value="0.004" />')
    case = tmp_path / "CaseDiverge_Def.xml"
    case.write_text(case_text)
    res = CliRunner().invoke(cli, ["run", str(case), "-o", str(out), "--tmax", "1.0", "--tout", "0.004",
                                   "--no-progress"])
    assert res.exit_code == 3, res.output
    msg = res.output
    assert "step" in msg and "t=" in msg
    assert "Traceback" not in msg
    # every output listed in the .pvd is complete and readable
    root = ET.parse(out / "CaseDiverge.pvd").getroot()
    files = [out / ds.get("file") for ds in root.iter("DataSet")]
    assert files
    for f in files:
        d = read_particles(f)
        assert len(d["idp"]) > 0
    assert not list(out.rglob(".*tmp*"))


def _front_series(sim: Simulation, times) -> list[float]:
    fronts = []
    for t in times:
        _advance(sim, t)
        s = sim.solver.state
        fronts.append(front_position(s.pos[s.ptype == 3]))
    return fronts


def _advance(sim: Simulation, t: float) -> None:
    while sim.solver.time < t - 1e-12:
        sim.solver.step()


def test_dambreak_2d_coarse_front():
    """The bundled 2D dam break (dp = 0.02) against DualSPHysics at dp = 0.01: within 5% (coarser run)."""
    ref = read_csv(DATA / "dambreak2d_front_dualsphysics_v54.csv")
    sim = Simulation(EXAMPLE, None)
    fronts = _front_series(sim, ref["time"])
    err = np.abs(np.array(fronts) - ref["x_front"]) / ref["x_front"]
    assert err.max() < 0.05, list(zip(ref["time"], fronts, ref["x_front"], strict=True))


@pytest.mark.slow
@pytest.mark.needs_data
def test_dambreak_2d_validation(shared_examples):
    """CaseDambreakVal2D at its dp = 0.01: front within 3% of DualSPHysics v5.4 at t = 0.1 ... 0.6 s,
    and not leading Koshizuka & Oka (1996) by more than DualSPHysics does."""
    ref = read_csv(DATA / "dambreak2d_front_dualsphysics_v54.csv")
    sim = Simulation(shared_examples / "main/01_DamBreak/CaseDambreakVal2D_Def.xml", None)
    fronts = np.array(_front_series(sim, ref["time"]))
    err = np.abs(fronts - ref["x_front"]) / ref["x_front"]
    assert err.max() < 0.03, list(zip(ref["time"], fronts, ref["x_front"], strict=True))
    exp = read_csv(DATA / "dambreak_front_koshizuka_oka_1996.csv")
    # time lead over the experiment at equal front position, for ours and for DualSPHysics
    sel = (exp["x_front"] > ref["x_front"][0]) & (exp["x_front"] < ref["x_front"][-1])
    t_ours = np.interp(exp["x_front"][sel], fronts, ref["time"])
    t_dsph = np.interp(exp["x_front"][sel], ref["x_front"], ref["time"])
    lead_ours = np.mean(exp["time"][sel] - t_ours)
    lead_dsph = np.mean(exp["time"][sel] - t_dsph)
    assert lead_ours <= lead_dsph + 0.01, (lead_ours, lead_dsph)


def test_ctrl_c_finishes_cleanly(tmp_path):
    """SIGINT during a run: the current step finishes, a checkpoint is written, exit code 0."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "sphlink", "run", str(EXAMPLE), "-o", str(out), "--tmax", "100",
                             "--tout", "0.005", "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.time() + 600
    while not (out / "particles" / "Part_0002.vtu").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline, "the run produced no output in time"
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert "interrupted at t=" in stdout
    assert "Traceback" not in stderr
    run = load_run(out)
    for f in run.files:
        assert len(read_particles(f)["idp"]) == 5501
    table = read_csv(out / "Run.csv")
    assert len(table["time"]) == len(run.files)


def test_measure_cli(tmp_path):
    out = tmp_path / "run"
    res = CliRunner().invoke(cli, ["run", str(EXAMPLE), "-o", str(out), "--tmax", "0.02", "--tout", "0.01",
                                   "--no-progress"])
    assert res.exit_code == 0, res.output
    pts = tmp_path / "points.txt"
    pts.write_text("# x y z\n0.5 0 0.1\n0.5 0 1.0\n3.0 0 0.5\n")
    res = CliRunner().invoke(cli, ["measure", str(out), "--points", str(pts)])
    assert res.exit_code == 0, res.output
    rows = res.output.strip().splitlines()
    assert rows[0].startswith("time,velx_0") and len(rows) == 1 + 3
    first = [float(v) for v in rows[1].split(",")]
    # at t = 0 the water (top particle row at z = 2.0) is hydrostatic: p(z = 0.1) ~ rho g (2.0 - 0.1)
    assert first[5] == pytest.approx(1000 * 9.81 * 1.9, rel=0.03)
    assert np.isnan(first[15])  # (3.0, 0.5) is outside the water
    res = CliRunner().invoke(cli, ["measure", str(out), "--line", "0.5,0,-0.05:0.5,0,2.5"])
    assert res.exit_code == 0, res.output
    z0 = float(res.output.strip().splitlines()[1].split(",")[3])
    assert z0 == pytest.approx(2.01, abs=0.01)  # the column's surface: top row 2.0 + dp/2
    res = CliRunner().invoke(cli, ["measure", str(out), "--front"])
    assert res.exit_code == 0
    assert float(res.output.strip().splitlines()[1].split(",")[1]) == pytest.approx(1.0)  # the column x = 0..1
    res = CliRunner().invoke(cli, ["measure", str(out), "--line", "1,2"])
    assert res.exit_code == 2


DAMBREAK3D = ROOT / "examples" / "dambreak3d" / "CaseDambreak3D_Def.xml"


def _run_3d(dp: float | None, tend: float) -> Simulation:
    sim = Simulation(DAMBREAK3D, None, dp=dp, threads=2)
    _advance(sim, tend)
    return sim


#: Front (largest fluid x) of the bundled 3D dam break at dp = 0.02 m after the first step past t = 0.2 s
#: (t = 0.20019 s, step 994): 0.64992 m, measured with sphlink (Numba 0.68.1, x86-64). Not a reference
#: solution (the 2-D references in tests/data are for another column, 1 m x 2 m with another kernel and
#: viscosity): a pin of this scheme. Its spread: 1 and 2 threads give the same value to 1e-5 m, and a random
#: displacement of every fluid particle by up to 1e-6 m (far above float32 round-off differences between
#: platforms) changes it by < 1e-5 m. A change of the scheme moves it by more than the tolerance: halving the
#: case's artificial viscosity (Visco 0.1 -> 0.05) gives 0.66475 m (+2.3 %).
FRONT_3D_DP002 = 0.64992
#: 1 % = 6.5 mm, a third of dp: a hundred times the measured spread, under half the effect of Visco / 2.
FRONT_3D_RTOL = 0.01


def _check_3d(sim: Simulation, front_expected: float | None = None) -> None:
    s = sim.solver.state
    fluid = s.ptype == 3
    assert np.isfinite(s.pos).all() and np.isfinite(s.vel).all() and np.isfinite(s.rho).all()
    front = front_position(s.pos[fluid])
    # Ritter's ideal-fluid shallow-water front, x = 0.4 + 2 sqrt(g H0) t (H0 = 0.3 m), is an upper bound:
    # real (and SPH) fronts are slower, and the reservoir edge is at x = 0.4 m.
    assert 0.4 < front < 0.4 + 2 * np.sqrt(9.81 * 0.3) * sim.solver.time, front
    if front_expected is not None:
        assert front == pytest.approx(front_expected, rel=FRONT_3D_RTOL)
    else:  # not pinned (the full resolution has not been measured): the former plausible lower bound
        assert front > 0.6, front
    assert sim.solver.nout < 0.01 * fluid.sum()


def test_dambreak_3d_coarse():
    """The 3D dam break of the bundled example at dp = 0.02 m runs 0.2 s; its front is the pinned one."""
    _check_3d(_run_3d(0.02, 0.2), FRONT_3D_DP002)


@pytest.mark.slow
def test_dambreak_3d_full_resolution():
    """CaseDambreak geometry at its dp = 0.0085 (169,408 particles) runs 0.2 s on 2 threads."""
    sim = _run_3d(None, 0.2)
    assert sim.particles.n == 169408
    _check_3d(sim)


def test_moving_boundary_follows_case_motion(tmp_path):
    """A <motion> block drives its boundary through the solver: the square moves exactly as mvrect says."""
    from conftest import write_case

    body = ('<setmkbound mk="0" /><drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" />'
            '<size x="2" y="2" z="1" /></drawbox>'
            '<setmkbound mk="10" /><drawbox><boxfill>solid</boxfill><point x="0.5" y="-1" z="0.2" />'
            '<size x="0.2" y="2" z="0.2" /></drawbox>'
            '<setmkfluid mk="0" /><fillbox x="1.5" y="0" z="0.1"><modefill>void</modefill>'
            '<point x="0" y="-1" z="0" /><size x="2" y="2" z="0.6" /></fillbox>')
    motion = ('<motion><objreal ref="10"><begin mov="1" start="0.01" />'
              '<mvrect id="1" duration="-1"><vel x="0.5" y="0" z="0.1" /></mvrect></objreal></motion>')
    case = write_case(tmp_path, body, dp=0.02, pmin=(-0.1, 0, -0.1), pmax=(2.1, 0, 1.5), extra_casedef=motion)
    sim = Simulation(case, None)
    s = sim.solver.state
    mk_moving = sim.case.mkconfig.mk_of_bound(10)
    start = {int(i): p.copy() for i, p in zip(s.idp[s.mk == mk_moving], s.pos[s.mk == mk_moving], strict=True)}
    _advance(sim, 0.05)
    s = sim.solver.state
    sel = s.mk == mk_moving
    t = sim.solver.time
    moved = np.array([p - start[int(i)] for i, p in zip(s.idp[sel], s.pos[sel], strict=True)])
    np.testing.assert_allclose(moved[:, 0], 0.5 * (t - 0.01), atol=1e-9)
    np.testing.assert_allclose(moved[:, 2], 0.1 * (t - 0.01), atol=1e-9)
    np.testing.assert_allclose(s.vel[sel][:, 0], 0.5, rtol=1e-5)
    assert (s.ptype[sel] == 1).all()
