"""Floating bodies coupled to the fluid through the engine interface."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from sphlink.multibody.interface import BodyLoads, BodyStates
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "floating2d" / "CaseFloatingBox2D_Def.xml"


def variant(tmp_path: Path, dof: str = "", extra_params: str = "") -> Path:
    text = CASE.read_text()
    text = text.replace('<floating mkbound="1" rhopbody="500" />',
                        f'<floating mkbound="1" rhopbody="500">{dof}</floating>')
    text = text.replace('<parameter key="TimeMax" value="3" />', f'<parameter key="TimeMax" value="3" />{extra_params}')
    p = tmp_path / "CaseFloat_Def.xml"
    p.write_text(text)
    return p


def floating_positions(sim: Simulation) -> np.ndarray:
    s = sim.solver.state
    sel = s.ptype == 2
    order = np.argsort(s.idp[sel])
    return s.pos[sel][order]


def test_heave_only_keeps_x_and_shape(tmp_path):
    case = variant(tmp_path, '<translationDOF x="0" y="0" z="1" /><rotationDOF x="0" y="0" z="0" />')
    sim = Simulation(case, None)
    p0 = floating_positions(sim)
    c0 = sim.bodies.center[0].copy()
    while sim.solver.time < 0.15:
        sim.solver.step()
    c1 = sim.bodies.center[0]
    assert c1[0] == c0[0] and c1[1] == c0[1]  # exactly: locked axes never change
    assert c1[2] < c0[2] - 1e-3  # it moved down under gravity
    p1 = floating_positions(sim)
    np.testing.assert_allclose(p1[:, 0], p0[:, 0], rtol=0, atol=1e-12)
    dz = p1[:, 2] - p0[:, 2]
    np.testing.assert_allclose(dz, dz[0], rtol=0, atol=1e-12)  # rigid: all particles moved alike


class PrescribedEngine:
    """A trivial engine: the body moves up and down as z = z0 + A sin(2π t), whatever the loads."""

    name = "fake"
    version = "0"

    def __init__(self) -> None:
        self.calls = 0

    def configure(self, system) -> None:
        self.c0 = np.array([b.center for b in system.floating])
        self._state = BodyStates(self.c0.copy(), np.tile([1.0, 0, 0, 0], (len(self.c0), 1)),
                                 np.zeros_like(self.c0), np.zeros_like(self.c0))

    def _at(self, t: float) -> BodyStates:
        c = self.c0.copy()
        c[:, 2] += 0.02 * np.sin(2 * np.pi * t)
        v = np.zeros_like(c)
        v[:, 2] = 0.02 * 2 * np.pi * np.cos(2 * np.pi * t)
        return BodyStates(c, self._state.quat.copy(), v, np.zeros_like(c))

    def state(self) -> BodyStates:
        return self._state.copy()

    def advance(self, t: float, dt: float, loads: BodyLoads, commit: bool) -> BodyStates:
        self.calls += 1
        new = self._at(t + dt)
        if commit:
            self._state = new
        return new

    def report(self):
        return {}

    def summary(self) -> str:
        return "fake engine"


def test_fake_engine_through_the_interface(tmp_path):
    """Swapping the engine changes nothing in the fluid code: its states are applied to the particles."""
    eng = PrescribedEngine()
    sim = Simulation(CASE, None, engine=eng)
    p0 = floating_positions(sim)
    while sim.solver.time < 0.1:
        sim.solver.step()
    t = sim.solver.time
    p1 = floating_positions(sim)
    np.testing.assert_allclose(p1[:, 2] - p0[:, 2], 0.02 * np.sin(2 * np.pi * t), atol=1e-9)
    np.testing.assert_allclose(p1[:, 0], p0[:, 0], atol=1e-12)
    s = sim.solver.state
    v = s.vel[s.ptype == 2]
    np.testing.assert_allclose(v[:, 2], 0.02 * 2 * np.pi * np.cos(2 * np.pi * t), rtol=1e-5)
    assert eng.calls == 2 * sim.solver.nstep  # Symplectic: one trial and one committed advance per step


def test_outputs_floatings_csv(tmp_path):
    out = tmp_path / "out"
    sim = Simulation(CASE, out, tmax=0.1, tout=0.05)
    sim.run(progress=False)
    lines = (out / "floatings.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[0] == "time" and "mk1_centerz" in header and "mk1_fluidforcez" in header and "mk1_pitch" in header
    assert len(lines) == 1 + 3
    assert list(out.glob("*_bodies.pvd"))


def test_callback_example_runs():
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "callback_pto.py"), "--tmax", "0.05"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "PTO absorbed" in proc.stdout
