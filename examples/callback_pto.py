"""A power take-off written in Python: a linear damper on a heaving floating box.

DualSPHysics users can only choose the PTO laws built into their XML; with sphlink any law is a
function.  Here a damper F = -c·w (w = heave velocity) acts on the box of
``examples/floating2d/CaseFloatingBox2D_Def.xml`` and the absorbed energy ∫ c·w² dt is reported.

    python examples/callback_pto.py [--tmax 1.0] [--damping 50] [--out out/pto]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sphlink.coupling import CouplingContext
from sphlink.run import Simulation

CASE = Path(__file__).resolve().parent / "floating2d" / "CaseFloatingBox2D_Def.xml"


class LinearDamperPTO:
    """F_z = -c·w on one body; accumulates the absorbed energy (J per metre of width in 2D)."""

    def __init__(self, damping: float, body: int = 0) -> None:
        self.c = damping
        self.body = body
        self.energy = 0.0
        self.history: list[tuple[float, float, float]] = []  # (t, heave velocity, PTO force)

    def __call__(self, ctx: CouplingContext) -> None:
        w = float(ctx.states.vel[self.body][2])
        force = -self.c * w
        ctx.add_force(self.body, force=(0.0, 0.0, force))
        self.energy += self.c * w * w * ctx.dt
        self.history.append((ctx.time, w, force))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tmax", type=float, default=1.0, help="simulated time [s]")
    ap.add_argument("--damping", type=float, default=50.0, help="PTO damping c [N·s/m per m of width]")
    ap.add_argument("--out", type=Path, default=None, help="output folder (default: no files)")
    args = ap.parse_args()
    pto = LinearDamperPTO(args.damping)
    sim = Simulation(CASE, args.out, tmax=args.tmax, callback=pto)
    summary = sim.run(progress=args.out is not None)
    z = sim.bodies.center[0][2]
    print(f"t={summary.time:.3f} s, {summary.steps} steps: box centre z={z:.4f} m, "
          f"PTO absorbed {pto.energy:.4f} J/m over {len(pto.history)} coupling steps")


if __name__ == "__main__":
    main()
