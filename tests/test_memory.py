"""A long small-case run keeps its resident memory flat: RSS grows under 5 % between step 10^4 and 10^5.

The measurement is benchmarks/bench_memory.py (the 2-D dam break at dp = 0.05 m, 1001 particles, stepped
through ``Simulation.step`` with about 100 outputs to a temporary folder), run in a fresh interpreter so that
nothing else of the test session sits in its memory; it writes its results with ``--json``.
Measured (sphlink 0.1, one Numba thread, 2-core x86_64): RSS 182.48 MiB at step 10^4, 182.63 MiB at 10^5,
growth +0.08 % (99 outputs, 42 fluid particles out by the end); 577 steps/s, about 3 minutes.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks" / "bench_memory.py"
STEPS = 100_000
#: The issue's bound on the RSS growth between step 10^4 and 10^5 [%].
MAX_GROWTH = 5.0


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads VmRSS from /proc/self/status (Linux)")
def test_rss_flat_over_long_run(tmp_path):
    """10^5 steps of a 1001-particle 2-D case with ~100 outputs: RSS at the last step within 5 % of step 10^4."""
    out = tmp_path / "memory.json"
    proc = subprocess.run([sys.executable, str(BENCH), "--steps", str(STEPS), "--first", "1000", "--every", "10000",
                           "--threads", "1", "--json", str(out)], capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    res = json.loads(out.read_text(encoding="utf-8"))
    assert res["error"] is None
    assert res["steps"] == STEPS
    assert res["outputs"] >= 50, res["outputs"]  # outputs written at a realistic rate, not skipped
    assert res["base_step"] == 10_000 and res["last_step"] == STEPS
    assert res["growth_percent"] < MAX_GROWTH, proc.stdout
