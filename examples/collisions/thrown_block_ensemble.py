"""Does the SMC block bounce higher than the NSC one? The seed's collision test over many throws.

Run: ``python examples/collisions/thrown_block_ensemble.py [spins] [speeds]`` (comma lists; default
``0,2,4,6,8,10,12`` rad/s and ``5,6,7`` m/s upwards, 6 m/s forwards as in the case).

The seed (DualSPHysics + Chrono) threw a soft-wood block on a steel floor with NSC and with SMC contacts and saw
the SMC block rise higher after the impact. One throw of a spinning block decides nothing: which corner lands
first decides the rebound, and a small change of the throw reorders the two methods. This script throws
``CaseThrownBlock_Def.xml``'s block with every spin and upward speed given, for NSC and SMC under both
restitution rules (``exact``: every impact returns e; ``chrono``: Chrono's rules, see
:data:`sphlink.multibody.contacts.RESTITUTION_RULES`), and prints the mean first-rebound apex of the centre
[m] with its standard error and how often SMC went higher than NSC (same throw).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
from lxml import etree

from sphlink.run import Simulation

CASE = Path(__file__).with_name("CaseThrownBlock_Def.xml")


def throw(spin: float, speed: float, method: str, rule: str, workdir: Path, tmax: float = 2.0) -> float:
    """First-rebound apex [m] of the block's centre for one throw (spin about y [rad/s], upward speed [m/s])."""
    tree = etree.parse(str(CASE))
    fl = tree.find(".//floatings/floating")
    fl.find("angularvelini").set("y", repr(spin))
    fl.find("linearvelini").set("z", repr(speed))
    tree.find(".//collision/contactmethod").set("value", "1" if method == "SMC" else "0")
    path = workdir / f"CaseThrow_{method}_{spin:g}_{speed:g}_Def.xml"
    tree.write(str(path))
    sim = Simulation(path, outdir=None, tmax=tmax, restitution=rule, threads=1)
    sim.run(progress=False)
    z = np.array([r["mk50_centerz"] for r in sim._body_rows])
    vz = np.array([r["mk50_velz"] for r in sim._body_rows])
    falling = int(np.argmax(vz < 0))  # past the top of the throw
    bounce = falling + int(np.argmax(vz[falling:] > 0))  # the first impact turns it up
    apex = bounce + int(np.argmax(vz[bounce:] < 0))  # and the rebound's top
    return float(z[apex])


def ensemble(spins, speeds, tmax: float = 2.0,
             rules=("exact", "chrono")) -> dict[tuple[str, str], np.ndarray]:
    """Apexes per (method, rule), one per throw (spins × speeds, same order for all)."""
    out: dict[tuple[str, str], list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for spin in spins:
            for speed in speeds:
                for method in ("NSC", "SMC"):
                    for rule in rules:
                        out.setdefault((method, rule), []).append(throw(spin, speed, method, rule, Path(tmp), tmax))
    return {k: np.array(v) for k, v in out.items()}


if __name__ == "__main__":
    spins = [float(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "0,2,4,6,8,10,12").split(",")]
    speeds = [float(x) for x in (sys.argv[2] if len(sys.argv) > 2 else "5,6,7").split(",")]
    res = ensemble(spins, speeds)
    n = len(spins) * len(speeds)
    for (method, rule), a in res.items():
        print(f"{method} {rule:6s}: mean apex {a.mean():.3f} ± {a.std(ddof=1) / np.sqrt(n):.3f} m over {n} throws")
    for rule in ("exact", "chrono"):
        d = res[("SMC", rule)] - res[("NSC", rule)]
        print(f"{rule:6s}: SMC − NSC {d.mean():+.3f} ± {d.std(ddof=1) / np.sqrt(n):.3f} m, SMC higher in "
              f"{int((d > 0).sum())}/{n} throws")
