"""Time to generate particles (GenCase's job) for the bundled 3D dam break at several dp.

Usage: python benchmarks/bench_gencase.py [--target 1000000]
Prints particles, seconds and particles per second for ~170 k and ~target particles.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from sphlink.case import generate, load_case

CASE = Path(__file__).resolve().parents[1] / "examples" / "dambreak3d" / "CaseDambreak3D_Def.xml"


def run(dp: float) -> tuple[int, float, float]:
    t0 = time.perf_counter()
    case = load_case(CASE, dp=dp)
    t1 = time.perf_counter()
    p = generate(case)
    t2 = time.perf_counter()
    return p.n, t1 - t0, t2 - t1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--target", type=float, default=1.0e6, help="approximate particle count of the large run")
    args = ap.parse_args()
    base_dp = 0.0085
    n0, _, _ = run(base_dp)
    print(f"{'dp [m]':>10} {'particles':>10} {'read [s]':>9} {'generate [s]':>12} {'particles/s':>12}")
    for dp in (base_dp, base_dp * (n0 / args.target) ** (1 / 3)):
        n, tr, tg = run(dp)
        print(f"{dp:10.5f} {n:10d} {tr:9.3f} {tg:12.3f} {n / tg:12.3g}")


if __name__ == "__main__":
    main()
