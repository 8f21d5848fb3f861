"""2D dam break (CaseDambreakVal2D geometry) front position against DualSPHysics v5.4 and Koshizuka & Oka.

Usage: python benchmarks/validate_dambreak2d.py [CASE_XML] [--dp DP]
Default case: ../shared/data/dualsphysics_examples/main/01_DamBreak/CaseDambreakVal2D_Def.xml when present,
else the bundled examples/dambreak2d (dp = 0.02).  Prints a table and the errors.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from sphlink.measure import front_position
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
SHARED = ROOT.parent / "shared" / "data" / "dualsphysics_examples" / "main" / "01_DamBreak"
SHARED = SHARED / "CaseDambreakVal2D_Def.xml"


def read(path: Path) -> np.ndarray:
    return np.loadtxt([r for r in path.read_text().splitlines() if r and not r.startswith("#")][1:], delimiter=",")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", nargs="?", default=str(SHARED if SHARED.exists() else ROOT / "examples/dambreak2d/"
                                                   "CaseDambreak2D_Def.xml"))
    ap.add_argument("--dp", type=float, default=None)
    args = ap.parse_args()
    ref = read(DATA / "dambreak2d_front_dualsphysics_v54.csv")
    exp = read(DATA / "dambreak_front_koshizuka_oka_1996.csv")
    sim = Simulation(args.case, None, dp=args.dp)
    t0 = time.perf_counter()
    fronts = []
    for t in ref[:, 0]:
        while sim.solver.time < t - 1e-12:
            sim.solver.step()
        s = sim.solver.state
        fronts.append(front_position(s.pos[s.ptype == 3]))
    wall = time.perf_counter() - t0
    fronts = np.array(fronts)
    print(f"case {args.case} dp={sim.config.dp} particles={sim.particles.n} steps={sim.solver.nstep} "
          f"wall={wall:.1f} s ({sim.particles.n * sim.solver.nstep / wall:.3g} particle-steps/s incl. JIT)")
    print(f"{'t [s]':>6} {'sphlink':>8} {'DSPH 5.4':>8} {'error':>7}")
    for (t, xr), x in zip(ref, fronts, strict=True):
        print(f"{t:6.2f} {x:8.3f} {xr:8.3f} {100 * (x - xr) / xr:6.2f}%")
    sel = (exp[:, 1] > ref[0, 1]) & (exp[:, 1] < ref[-1, 1])
    lead_ours = np.mean(exp[sel, 0] - np.interp(exp[sel, 1], fronts, ref[:, 0]))
    lead_dsph = np.mean(exp[sel, 0] - np.interp(exp[sel, 1], ref[:, 1], ref[:, 0]))
    print(f"mean time lead over Koshizuka & Oka: sphlink {lead_ours:.4f} s, DualSPHysics {lead_dsph:.4f} s")


if __name__ == "__main__":
    main()
