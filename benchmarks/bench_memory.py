"""Benchmark of the resident memory (RSS) of a long small-case run: does it stay flat over 10^5 steps?

Subsystem measured: the whole time loop of the Python API (:meth:`sphlink.run.Simulation.step`: solver step,
exclusion bookkeeping, the outputs that fall due: ``Part_XXXX.vtu``, the ``.pvd`` index and ``Run.csv``),
stepped one step at a time as a notebook or a coupling script would.

The case is a small bundled 2-D one, by default ``examples/dambreak2d/CaseDambreak2D_Def.xml`` at
``--dp 0.05`` (1001 particles, of which 800 fluid): the column collapses, sloshes and settles, so the run stays
alive for the whole 10^5 steps (``tmax`` is set far beyond the simulated time reached). Outputs go to a
temporary folder, deleted afterwards, at a realistic rate: a probe run of ``--probe`` steps (which also
compiles or loads the Numba kernels, outside the measurement) gives the mean dt, from which ``tout`` is chosen
for about ``--outputs`` outputs over the run (or give ``--tout``).

RSS is read from ``/proc/self/status`` (VmRSS; Linux) at step ``--first`` (10^3), then every ``--every`` steps
(10^4) up to ``--steps`` (10^5). Reported: a table of step, simulated time, RSS [MiB] and wall time, the growth
of RSS between step ``--every`` and the last step in percent (the issue asks for under 5 %), the peak RSS
(VmHWM) and particle-steps per second of the measured loop. ``--json PATH`` also writes the results as JSON
(tests/test_memory.py uses it). ``--tracemalloc`` additionally compares tracemalloc snapshots taken at step
``--every`` and at the last step and prints the lines whose Python/numpy allocations grew most (it slows the
run; allocations made inside Numba's nopython code are not traced). Run with the machine otherwise idle::

    python benchmarks/bench_memory.py                          # 10^5 steps, about 3 minutes on one core
    python benchmarks/bench_memory.py --steps 20000 --threads 1
    python benchmarks/bench_memory.py --steps 50000 --tracemalloc
    python benchmarks/bench_memory.py --json mem.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numba

from sphlink.errors import SimulationError
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CASE = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"
MIB = 1024.0 * 1024.0


def proc_status_kib(key: str) -> int:
    """A ``kB`` field of ``/proc/self/status`` (``VmRSS``, ``VmHWM``) in KiB."""
    with open("/proc/self/status", encoding="ascii") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"{key} not found in /proc/self/status")


def rss_mib() -> float:
    """Resident set size of this process [MiB]."""
    return proc_status_kib("VmRSS") / 1024.0


def sample_steps(steps: int, first: int, every: int) -> list[int]:
    """Steps at which RSS is sampled: ``first``, then every ``every`` steps, and the last step."""
    marks = {s for s in (first, *range(every, steps + 1, every)) if 0 < s <= steps}
    marks.add(steps)
    return sorted(marks)


def probe_dt(case: Path, dp: float, steps: int, threads: int | None) -> tuple[float, int, float]:
    """Mean dt of the first ``steps`` steps (no outputs), the particle count and the seconds taken (Numba
    compile or cache load included)."""
    t0 = time.perf_counter()
    sim = Simulation(case, None, tmax=1e9, tout=1e9, dp=dp, threads=threads)
    try:
        for _ in range(steps):
            sim.step()
        return sim.solver.time / max(1, sim.solver.nstep), len(sim.solver.state.idp), time.perf_counter() - t0
    finally:
        sim.close()


def top_growth(before, after, limit: int = 15) -> list[dict]:
    """The source lines whose traced allocations grew most between two tracemalloc snapshots."""
    out = []
    for st in after.compare_to(before, "lineno")[:limit]:
        fr = st.traceback[0]
        out.append({"where": f"{fr.filename}:{fr.lineno}", "size_diff_kib": st.size_diff / 1024.0,
                    "size_kib": st.size / 1024.0, "count_diff": st.count_diff})
    return out


def measure(case: Path, dp: float, steps: int, first: int, every: int, outputs: int, tout: float | None,
            probe: int, threads: int | None, trace: bool = False) -> dict:
    """Run ``steps`` steps of the case through ``Simulation.step`` with outputs to a temporary folder, sampling
    RSS at :func:`sample_steps`; returns the results (see the module docstring)."""
    dt_mean, n_probe, t_probe = probe_dt(case, dp, probe, threads)
    if tout is None:
        tout = steps * dt_mean / max(1, outputs)
    marks = sample_steps(steps, first, every)
    base_step = every if every in marks else marks[0]
    tracemalloc = None
    snaps = {}
    if trace:
        import tracemalloc
    outdir = Path(tempfile.mkdtemp(prefix="sphlink_bench_memory_"))
    rows = []
    error = None
    try:
        sim = Simulation(case, outdir, tmax=1e9, tout=tout, dp=dp, threads=threads)
        n = len(sim.solver.state.idp)
        rss0 = rss_mib()
        if tracemalloc is not None:
            tracemalloc.start()
        wall0 = time.perf_counter()
        k = 0
        try:
            for step in range(1, steps + 1):
                sim.step()
                if step == marks[k]:
                    rows.append({"step": step, "time": sim.solver.time, "rss_mib": rss_mib(),
                                 "wall_s": time.perf_counter() - wall0, "particles_out": int(sim.solver.nout)})
                    r = rows[-1]
                    print(f"{r['step']:>8d} {r['time']:>10.4f} {r['rss_mib']:>10.2f} {r['wall_s']:>9.1f} "
                          f"{r['particles_out']:>6d}", flush=True)
                    if tracemalloc is not None and step in (base_step, steps):
                        snaps[step] = tracemalloc.take_snapshot()
                    k += 1
        except SimulationError as exc:  # a blow-up: report what was measured; choose a gentler case
            error = str(exc)
        wall = time.perf_counter() - wall0
        done = sim.solver.nstep
        outputs_written = sim.summary().outputs
        sim.close()
    finally:
        if tracemalloc is not None and tracemalloc.is_tracing():
            tracemalloc.stop()
        shutil.rmtree(outdir, ignore_errors=True)
    base = next((r for r in rows if r["step"] == base_step), rows[0] if rows else None)
    last = rows[-1] if rows else None
    growth = (last["rss_mib"] - base["rss_mib"]) / base["rss_mib"] * 100.0 if rows else math.nan
    res = {
        "case": str(case), "dp": dp, "particles": n, "particles_probe": n_probe, "steps": done,
        "steps_requested": steps, "tout": tout, "dt_mean_probe": dt_mean, "outputs": outputs_written,
        "threads": numba.get_num_threads() if threads is None else threads, "probe_s": t_probe,
        "rss_before_loop_mib": rss0, "samples": rows, "base_step": base["step"] if base else None,
        "last_step": last["step"] if last else None, "growth_percent": growth,
        "peak_rss_mib": proc_status_kib("VmHWM") / 1024.0, "wall_s": wall,
        "steps_per_s": done / wall if wall > 0 else math.nan,
        "particle_steps_per_s": n * done / wall if wall > 0 else math.nan, "error": error,
    }
    if base_step in snaps and steps in snaps:
        res["tracemalloc_top"] = top_growth(snaps[base_step], snaps[steps])
    return res


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", type=Path, default=DEFAULT_CASE, help="case *_Def.xml (default: 2-D dam break)")
    ap.add_argument("--dp", type=float, default=0.05, help="particle spacing [m] (default 0.05: 1001 particles)")
    ap.add_argument("--steps", type=int, default=100_000, help="steps of the measured run (default 10^5)")
    ap.add_argument("--first", type=int, default=1_000, help="first RSS sample at this step (default 10^3)")
    ap.add_argument("--every", type=int, default=10_000,
                    help="then one sample every this many steps; the growth is measured from this step (10^4)")
    ap.add_argument("--outputs", type=int, default=100, help="about this many outputs over the run (default 100)")
    ap.add_argument("--tout", type=float, default=None, help="output interval [s] (default: from --outputs)")
    ap.add_argument("--probe", type=int, default=500, help="steps of the probe run that measures dt (default 500)")
    ap.add_argument("--threads", type=int, default=None, help="Numba threads (default: all cores)")
    ap.add_argument("--tracemalloc", action="store_true",
                    help="compare tracemalloc snapshots at step --every and the last step (slower)")
    ap.add_argument("--json", type=Path, default=None, help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    if args.steps < 1 or args.first < 1 or args.every < 1:
        ap.error("--steps, --first and --every must be >= 1")
    print(f"sphlink memory benchmark: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"numba {numba.__version__}, python {platform.python_version()}", flush=True)
    print(f"case {args.case} dp={args.dp:g}, {args.steps} steps, RSS at step {args.first} then every "
          f"{args.every}", flush=True)
    print(f"{'step':>8s} {'time [s]':>10s} {'RSS [MiB]':>10s} {'wall [s]':>9s} {'out':>6s}", flush=True)
    res = measure(args.case, args.dp, args.steps, args.first, args.every, args.outputs, args.tout, args.probe,
                  args.threads, args.tracemalloc)
    print(f"particles {res['particles']}, threads {res['threads']}, tout {res['tout']:.4g} s "
          f"(probe dt {res['dt_mean_probe']:.3g} s), {res['outputs']} outputs, probe + compile "
          f"{res['probe_s']:.1f} s")
    print(f"RSS before the loop {res['rss_before_loop_mib']:.2f} MiB, peak (VmHWM) {res['peak_rss_mib']:.2f} MiB")
    print(f"RSS growth between step {res['base_step']} and step {res['last_step']}: "
          f"{res['growth_percent']:+.2f} %")
    print(f"{res['steps']} steps in {res['wall_s']:.1f} s: {res['steps_per_s']:.0f} steps/s, "
          f"{res['particle_steps_per_s'] / 1e6:.3f} M particle-steps/s")
    for t in res.get("tracemalloc_top", []):
        print(f"  {t['size_diff_kib']:+10.1f} KiB ({t['count_diff']:+d} blocks, now {t['size_kib']:.1f} KiB)  "
              f"{t['where']}")
    if res["error"]:
        print(f"the run blew up after {res['steps']} steps: {res['error']} (choose a gentler case, e.g. still "
              "water)", file=sys.stderr)
    if args.json is not None:
        args.json.write_text(json.dumps(res, indent=2), encoding="utf-8")
    return 1 if res["error"] else 0


if __name__ == "__main__":
    sys.exit(main())
