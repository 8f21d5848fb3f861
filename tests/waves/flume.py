"""SPH flume runs shared by the slow wave-validation tests (and runnable alone: ``python tests/waves/flume.py``).

Cases are text variants of the bundled ``examples/waves2d/CaseWavesPiston2D_Def.xml`` (2-D piston flume,
depth 0.25 m, dp 0.015 m, H = 0.04 m, T = 1.4 s, 1:10 beach from x = 4 m), written to a temporary folder.
"""

from __future__ import annotations

import json
import math
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from sphlink.run import Simulation
from sphlink.waves import theory
from sphlink.waves.analysis import harmonics, record_gauges, separate_bound_free, zero_crossing_waves

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "waves2d" / "CaseWavesPiston2D_Def.xml"
DEPTH, HEIGHT, PERIOD, RAMP_T = 0.25, 0.04, 1.4, 2.0
BEACH_TOE = 4.0


def _variant(text: str, folder: Path, name: str, **subs: str) -> Path:
    for tag, value in subs.items():
        text, n = re.subn(rf'(<{tag} value=")[^"]*(")', rf"\g<1>{value}\g<2>", text, count=1)
        assert n == 1, tag
    path = folder / f"{name}_Def.xml"
    path.write_text(text)
    return path


def flume_run(order: int, tmax: float = 8.6) -> dict:
    """Run the flume with ``waveorder`` = order; return gauge records and their analysis."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _variant(EXAMPLE.read_text(), Path(tmp), f"Flume{order}", waveorder=str(order))
        sim = Simulation(path, None, threads=1)
        xs = np.round(np.arange(0.3, 1.81, 0.15), 6)
        t, eta = record_gauges(sim, xs, tmax, PERIOD / 28, zmin=0.1, zmax=0.4, swl=DEPTH)
    g = float(np.linalg.norm(sim.particles.constants.gravity))
    k = theory.wavenumber(PERIOD, DEPTH, g)
    cg = theory.group_velocity(PERIOD, DEPTH, g)
    ramp_end = RAMP_T * PERIOD
    heights = {}
    for x in (0.45, 0.9, 1.5):
        i = int(np.argmin(np.abs(xs - x)))
        t0 = ramp_end + xs[i] / cg
        t1 = min(tmax, (BEACH_TOE + (BEACH_TOE - xs[i])) / cg + PERIOD)
        sel = (t >= t0) & (t <= t1)
        w = zero_crossing_waves(t[sel], eta[i, sel])
        heights[float(xs[i])] = {"window": [t0, t1], "heights": w[:, 2].tolist(), "periods": w[:, 1].tolist(),
                                 "mean_height": float(np.mean(w[:, 2])) if len(w) else math.nan}
    # second harmonic along the flume, in a common window where all gauges are developed
    w2 = 2 * math.pi / PERIOD
    sel = (t >= 6.0) & (t <= tmax)
    a2 = np.array([harmonics(t[sel], eta[i, sel], w2, 3)[1] for i in range(len(xs))])
    a1 = np.array([harmonics(t[sel], eta[i, sel], w2, 3)[0] for i in range(len(xs))])
    k2 = theory.wavenumber(PERIOD / 2, DEPTH, g)
    bound, free = separate_bound_free(xs, a2, 2 * k, k2)
    return {"order": order, "x": xs.tolist(), "t": t.tolist(), "eta": eta.tolist(), "heights": heights,
            "a1": np.abs(a1).tolist(), "a2": np.abs(a2).tolist(), "bound2": abs(bound), "free2": abs(free),
            "bound2_theory": theory.stokes2_bound_amplitude(HEIGHT, PERIOD, DEPTH, g), "steps": sim.solver.nstep}


WALL_X = 2.0  # wall flume: vertical wall at x = 2 m (about one wavelength from the piston)
WALL_GEOMETRY = """                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | right</boxfill>
                        <point x="-0.25" y="-1" z="0" />
                        <size x="2.25" y="2" z="0.45" />
                    </drawbox>
"""
AWAS = """                    <awas_zsurf>
                        <swl value="0.25" />
                        <elevation value="1" />
                        <gaugex valueh="4.0" />
                        <gaugezmin value="0.1" />
                        <gaugezmax value="0.4" />
                        <gaugedp value="0.25" />
                        <savedata value="1" />
                        <limitace value="2.0" />
                        <correction coefstroke="1.8" coefperiod="1.0" powerfunc="3.0" />
                    </awas_zsurf>
"""
GEN_PERIODS = 3  # the piston generates 3 periods (1 of ramp), then only AWAS moves it


def wall_run(awas: bool, tmax: float = 11.5) -> dict:
    """Piston facing a wall: a 3-period train is reflected by the wall back to the piston, which (without AWAS)
    reflects it again.  Returns gauge records and the residual wave height 4σ(η) after the reflected train
    has reached the piston."""
    text = EXAMPLE.read_text()
    text = re.sub(r" *<setmkbound mk=\"0\" />\n *<drawprism.*?</drawprism>\n", WALL_GEOMETRY, text, count=1, flags=re.S)
    text = re.sub(r'<ramp value="2"[^>]*/>', f'<ramp value="1" />\n{AWAS if awas else ""}', text, count=1)
    text = re.sub(r'<duration value="0"[^>]*/>', f'<duration value="{GEN_PERIODS * PERIOD}" />', text, count=1)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"Wall{int(awas)}_Def.xml"
        path.write_text(text)
        sim = Simulation(path, None, threads=1)
        xs = np.array([0.6, 1.0, 1.4])
        t, eta = record_gauges(sim, xs, tmax, PERIOD / 28, zmin=0.1, zmax=0.4, swl=DEPTH)
    g = float(np.linalg.norm(sim.particles.constants.gravity))
    cg = theory.group_velocity(PERIOD, DEPTH, g)
    # the reflected train's tail reaches the piston at duration + 2·WALL_X/cg; measure one period later
    t0 = GEN_PERIODS * PERIOD + 2 * WALL_X / cg + PERIOD
    sel = t >= t0
    incident = (t >= RAMP_T * PERIOD) & (t <= GEN_PERIODS * PERIOD)
    return {"awas": awas, "x": xs.tolist(), "t": t.tolist(), "eta": eta.tolist(), "window": [t0, tmax],
            "residual_h": [4 * float(np.nanstd(e[sel])) for e in eta],
            "incident_h": [4 * float(np.nanstd(e[incident])) for e in eta], "steps": sim.solver.nstep}


if __name__ == "__main__":
    out = {}
    for arg in sys.argv[1:] or ["1", "2", "off", "on"]:
        r = flume_run(int(arg)) if arg in ("1", "2") else wall_run(arg == "on")
        out[arg] = r
        print(arg, json.dumps({k: v for k, v in r.items() if k not in ("t", "eta")}, indent=1), flush=True)
        Path(f"/tmp/flume_results_{arg}.json").write_text(json.dumps(r))
