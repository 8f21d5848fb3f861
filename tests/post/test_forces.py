"""sphlink.post.forces (DualSPHysics' ComputeForces) on small runs: the hydrostatic force on a tank wall, and the
fluid force on a floating body against the one the run wrote (floatings.csv)."""

from pathlib import Path

import numpy as np
import pytest

from sphlink.post.floatinfo import floating_info
from sphlink.post.forces import FORCE_FIELDS, compute_forces, write_forces_csv
from sphlink.run import Simulation
from sphlink.sph.gauges import gauge_force

ROOT = Path(__file__).resolve().parents[2]
TANK = ROOT / "tests" / "data" / "mdbc" / "CaseStillTank2D_Def.xml"
FLOATING = ROOT / "examples" / "floating2d" / "CaseFloatingBox2D_Def.xml"


@pytest.fixture(scope="module")
def tank_run(tmp_path_factory):
    """The mDBC still tank (0.30 m of water, 0.62 m wide, mk 10 walls) to 0.6 s, outputs every 0.05 s (~8 s)."""
    out = tmp_path_factory.mktemp("tank")
    with Simulation(TANK, out, tmax=0.6, tout=0.05, threads=1, checkpoint_every=None) as sim:
        sim.run(progress=False)
    return out


@pytest.fixture(scope="module")
def floating_run(tmp_path_factory):
    """The floating box example (mkbound 1) to 0.1 s, outputs every 0.02 s (~6 s)."""
    out = tmp_path_factory.mktemp("floating")
    with Simulation(FLOATING, out, tmax=0.1, tout=0.02, threads=1, checkpoint_every=None) as sim:
        sim.run(progress=False)
    return out


def test_hydrostatic_force_on_a_side_wall(tank_run):
    """The horizontal force on the left wall (the mk-10 particles with x <= 0.01 m), averaged over 0.3-0.6 s,
    is rho0 g H^2 / 2 = 441.45 N/m within 2 % (measured -441.9 N/m, +0.1 %); the right wall's is its opposite,
    and the vertical force on the whole tank is the water's weight (450 x 0.4 kg/m: 1765.8 N/m, measured -0.2 %)."""
    left = compute_forces(tank_run, mk=10, onlypos=(-1, -1, -1, 0.01, 1, 1), progress=False)
    right = compute_forces(tank_run, mk=10, onlypos=(0.61, -1, -1, 1, 1, 1), progress=False)
    sel = left["time"] >= 0.3
    expect = 1000 * 9.81 * 0.30**2 / 2
    assert -left["force_x"][sel].mean() == pytest.approx(expect, rel=0.02)
    assert right["force_x"][sel].mean() == pytest.approx(expect, rel=0.02)
    assert np.all(left["count"] == left["count"][0]) and left["count"][0] > 0
    whole = compute_forces(tank_run, mk=10, method="pressure", progress=False)
    assert -whole["force_z"][sel].mean() == pytest.approx(450 * 0.4 * 9.81, rel=0.02)


def test_pressure_term_is_the_force_gauge(tank_run):
    """method="pressure" is sphlink.sph.gauges.gauge_force (the JGaugeForce formula) on the same particles, and the
    viscous part of "pairwise" is small in still water."""
    import json

    from sphlink.measure import load_run, read_particles

    info = json.loads((tank_run / "run_info.json").read_text())
    r = compute_forces(tank_run, mk=10, method="pressure", first=6, last=6, progress=False)
    d = read_particles(load_run(tank_run).files[6])
    wall, fl = (d["mk"] == 10) & (d["type"] != 3), d["type"] == 3
    g = gauge_force(d["pos"][wall], d["rho"][wall], d["pos"][fl], d["rho"][fl], info["massfluid"], info["massbound"],
                    info["h"], info["dim"], info["rhop0"], info["b"], info["gamma"])
    assert np.allclose([r["force_x"][0], r["force_y"][0], r["force_z"][0]], g, rtol=1e-5, atol=1e-3)
    p = compute_forces(tank_run, mk=10, first=6, last=6, progress=False)
    assert abs(p["force_z"][0] - r["force_z"][0]) < 0.01 * abs(r["force_z"][0])


def test_moment_about_a_point(tank_run):
    """The moment is Σ (x − c) × F_i: about a point on the line of action of the left wall's force it is about
    zero, about the wall's foot it is the hydrostatic −F H/3 (on y; 2-D per metre) within 15 % (measured +9.7 %:
    the force acts on three particle layers and the corner)."""
    foot = compute_forces(tank_run, mk=10, onlypos=(-1, -1, -1, 0.01, 1, 1), point=(0.0, 0.0, 0.0), first=8,
                          progress=False)
    # the force pushes the wall to -x at z ~ H/3: moment about y = z * fx (r x F, y component = z fx - x fz)
    my_expect = (foot["force_x"] * 0.30 / 3).mean()
    assert foot["moment_y"].mean() == pytest.approx(my_expect, rel=0.15)


def test_floating_force_is_the_runs_fluid_force(floating_run):
    """On the floating box the solver-method force (the solver rebuilt, its interaction evaluated on each written
    state) equals floatings.csv's fluidforce within 2 % of the body's weight (453.2 N/m) per output, the torque
    about the body centre within 0.1 N m/m (measured: |dFz| <= 5.9 N, |dFx| <= 0.04 N, |dMy| <= 0.07 N m). The
    residual is the run's force being evaluated at the corrector stage on the predicted state (and with the
    body's acceleration of the step in the extrapolated floating densities), this one on the state after the
    step (with the acceleration F/M + g)."""
    r = compute_forces(floating_run, mkbound=1, point="body", progress=False)
    fi = floating_info(floating_run)[1]
    assert len(r) == len(fi) == 6
    weight = -r["weight_z"][0]
    assert weight == pytest.approx(0.42 * 0.22 * 500 * 9.81, rel=1e-6)
    k = slice(1, None)  # output 0: the run has no force yet
    assert np.allclose(r["time"], fi["time"])
    assert np.all(np.abs(r["force_z"][k] - fi["fluidforce_z"][k]) < 0.02 * weight)
    assert np.all(np.abs(r["force_x"][k] - fi["fluidforce_x"][k]) < 0.02 * weight)
    assert np.all(np.abs(r["moment_y"][k] - fi["fluidtorque_y"][k]) < 0.1)
    assert np.allclose(r["total_z"], r["force_z"] + r["weight_z"])


def test_dataframe_and_csv(floating_run, tmp_path):
    pd = pytest.importorskip("pandas")
    df = compute_forces(floating_run, mkbound=1, first=1, last=2, progress=False, as_frame=True)
    assert isinstance(df, pd.DataFrame) and list(df.columns) == FORCE_FIELDS and list(df["part"]) == [1, 2]
    p = write_forces_csv(df, tmp_path / "forces.csv")
    lines = p.read_text().splitlines()
    head = lines[0].split(";")
    assert head[:5] == ["Part", "Time [s]", "ForceFluid.x [N]", "ForceFluid.y [N]", "ForceFluid.z [N]"]
    assert "Weight.z [N]" in head and "ForceTotal.z [N]" in head and len(lines) == 3
    assert float(lines[1].split(";")[4]) == pytest.approx(df["force_z"][0], rel=1e-8)


def test_bad_selection(floating_run):
    with pytest.raises(ValueError, match="mk"):
        compute_forces(floating_run, progress=False)
    with pytest.raises(ValueError, match="no boundary or floating particle"):
        compute_forces(floating_run, mk=999, progress=False)
