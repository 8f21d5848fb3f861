"""Slow SPH validation of ``<piston_solitary>`` (``pytest -m slow``; one thread, about 10 min).

The case ``tests/data/waves_solitary/CaseSolitary2D_Def.xml``: a 2-D flat flume, depth d = 0.15 m, one
Boussinesq (Goring 1978) solitary wave H = 0.03 m (H/d = 0.2), dp = d/15 = 0.01 m, a solid wall 18 d from the
piston.  The free surface is recorded at gauges 3 d and 13 d from the piston's rest position (10 depths of
travel between them); each crest (height and arrival time) is the vertex of a parabola fitted to the samples
around the record's maximum.  Acceptance (the issue's criterion): the crest height at the far gauge within 3 %
of H, and the celerity (gauge distance / difference of the crest arrival times) within 3 % of c = √(g(d+H)).

Measured (dp = 0.01 m, 6291 particles, 20155 steps, 4 min on one thread, DBC walls): still-water level found
7.1 mm (0.7 dp) above the nominal depth at both gauges (subtracted); crest heights 30.55 mm at 3 d (+1.8 %) and
30.03 mm at 13 d (+0.1 %); celerity 1.3177 m/s against 1.3288 m/s (-0.8 %).

Runnable alone: ``python tests/waves/test_solitary_slow.py [dbc]`` prints the measured numbers.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sphlink.case import load_case
from sphlink.run import Simulation
from sphlink.waves.analysis import record_gauges

CASE = Path(__file__).resolve().parents[1] / "data" / "waves_solitary" / "CaseSolitary2D_Def.xml"
DEPTH, HEIGHT = 0.15, 0.03
GAUGES = (3 * DEPTH, 13 * DEPTH)
TMAX = 2.9  # the crest reaches the far gauge at about 2.58 s
SAMPLE_DT = 0.005
CALM = 0.2  # [s] the still-water level is measured before this time (the paddle has moved 0.2 mm)


def _crest(t: np.ndarray, eta: np.ndarray, half: int = 3) -> tuple[float, float]:
    """Time and height of the crest: vertex of a least-squares parabola through the 2·half + 1 samples around
    the maximum."""
    ok = np.isfinite(eta)
    i = int(np.nanargmax(np.where(ok, eta, -np.inf)))
    sl = slice(max(i - half, 0), min(i + half + 1, len(t)))
    tt, ee = t[sl], eta[sl]
    a, b, c = np.polyfit(tt - t[i], ee, 2)
    if not a < 0:
        return float(t[i]), float(eta[i])
    tv = -b / (2 * a)
    return float(t[i] + tv), float(c - b * b / (4 * a))


def analyse(t: np.ndarray, eta: np.ndarray, g: float) -> dict:
    """Crests at :data:`GAUGES` relative to each gauge's still-water level (the mean of its record before the
    wave arrives, t <= :data:`CALM`: the gauge finds the surface of the resting particles 0.7 dp above the
    nominal depth), and their errors against theory."""
    xs = np.array(GAUGES)
    still = np.array([float(np.nanmean(e[t <= CALM])) for e in eta])
    crests = [_crest(t, e) for e in eta]
    heights = [c[1] - s for c, s in zip(crests, still, strict=True)]
    c_theory = math.sqrt(g * (DEPTH + HEIGHT))
    celerity = (xs[1] - xs[0]) / (crests[1][0] - crests[0][0])
    return {"x": xs.tolist(), "still_level": still.tolist(), "crest_times": [c[0] for c in crests],
            "crest_heights": heights, "celerity": celerity, "celerity_theory": c_theory,
            "height_error_pct": 100 * (heights[1] / HEIGHT - 1),
            "near_height_error_pct": 100 * (heights[0] / HEIGHT - 1),
            "celerity_error_pct": 100 * (celerity / c_theory - 1)}


def solitary_run(path: Path = CASE, dp: float | None = None, tmax: float = TMAX, **overrides) -> dict:
    """Run the solitary-wave flume; return the gauge records and :func:`analyse`'s result."""
    wall0 = time.time()
    sim = Simulation(load_case(path, dp=dp), None, threads=1, **overrides)
    t, eta = record_gauges(sim, np.array(GAUGES), tmax, SAMPLE_DT, zmin=0.05, zmax=0.35, swl=DEPTH)
    out = analyse(t, eta, float(np.linalg.norm(sim.particles.constants.gravity)))
    out.update({"particles": int(sim.particles.n), "dp": float(sim.particles.constants.dp),
                "steps": int(sim.solver.nstep), "wall_s": time.time() - wall0, "t": t.tolist(), "eta": eta.tolist()})
    return out


@pytest.mark.slow
def test_solitary_height_and_celerity_within_3_percent():
    r = solitary_run()
    summary = {k: v for k, v in r.items() if k not in ("t", "eta")}
    assert r["crest_heights"][1] == pytest.approx(HEIGHT, rel=0.03), summary
    assert r["celerity"] == pytest.approx(r["celerity_theory"], rel=0.03), summary


if __name__ == "__main__":
    res = solitary_run(**({"wall_density": 2} if "extrapolated" in sys.argv[1:] else {}))
    print(json.dumps({k: v for k, v in res.items() if k not in ("t", "eta")}, indent=1), flush=True)
    Path("/tmp/solitary_result.json").write_text(json.dumps(res))
