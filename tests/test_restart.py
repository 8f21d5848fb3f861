"""Checkpoints and restart (issue 20): a run stopped and restarted leaves the files of a run never stopped.

Every leg runs in its own process through the CLI (``python -m sphlink run``), as a user restarts a run; the
runs compare byte for byte (every output file but the timing columns of Run.csv) and, through their final
checkpoints, bit for bit (every particle array in solver order, the bodies' and the engine's state).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from sphlink.io.checkpoint import CheckpointError, list_checkpoints, read_checkpoint, write_checkpoint
from sphlink.run import Simulation, parse_checkpoint_every

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "restart"
DAMBREAK = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"  # Verlet, fluid only
ROCK = DATA / "CaseSpringRock2D_Def.xml"  # Symplectic, MuJoCo: a spring link and NSC collisions
AWAS = DATA / "CaseAwasWall2D_Def.xml"  # Symplectic, piston with AWAS

#: Run.csv columns that are not timings (part, time, steps, dt_min, dt_mean, particles, particles_out).
RUN_CSV_COLUMNS = 7


def sphlink_run(case: Path, out: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run([sys.executable, "-m", "sphlink", "run", str(case), "-o", str(out), "--no-progress",
                           *args], capture_output=True, text=True, timeout=900)
    if check:
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc


def output_files(run: Path) -> list[str]:
    return sorted(str(p.relative_to(run)) for p in run.rglob("*") if p.is_file() and p.parent.name != "restart")


def assert_same_outputs(full: Path, leg: Path) -> None:
    """Same files, byte for byte (Run.csv: its non-timing columns)."""
    files = output_files(full)
    assert files == output_files(leg)
    for name in files:
        a, b = (full / name).read_bytes(), (leg / name).read_bytes()
        if name == "Run.csv":
            a, b = ([",".join(r.split(",")[:RUN_CSV_COLUMNS]) for r in x.decode().splitlines()] for x in (a, b))
        assert a == b, f"{name} differs"


def assert_same_state(full: Path, leg: Path) -> None:
    """The final checkpoints of both runs hold the same arrays, bit for bit (timers aside)."""
    a, b = (read_checkpoint(list_checkpoints(r)[-1]) for r in (full, leg))
    assert a.meta["nstep"] == b.meta["nstep"] and a.meta["time"] == b.meta["time"]
    keys = sorted(k for k in a.arrays if not k.endswith(("timers", "_time")))
    assert keys == sorted(k for k in b.arrays if not k.endswith(("timers", "_time")))
    assert any(k.startswith("solver/p/pos") for k in keys)
    for k in keys:
        assert np.array_equal(a.arrays[k], b.arrays[k], equal_nan=True), k


def test_fluid_case_stopped_at_half_time_restarts_bit_for_bit(tmp_path):
    """Dam break (Verlet): 0 -> T, and 0 -> T/2 then --restart -> T."""
    args = ("--dp", "0.04", "--tout", "0.02")
    sphlink_run(DAMBREAK, tmp_path / "full", "--tmax", "0.1", *args)
    sphlink_run(DAMBREAK, tmp_path / "leg", "--tmax", "0.05", *args)
    proc = sphlink_run(DAMBREAK, tmp_path / "leg", "--tmax", "0.1", "--restart")
    assert "restarted from Checkpoint_" in proc.stdout
    assert_same_outputs(tmp_path / "full", tmp_path / "leg")
    assert_same_state(tmp_path / "full", tmp_path / "leg")
    assert len(list_checkpoints(tmp_path / "leg")) == 2  # the last two are kept


def _restart_from_mid_run_checkpoint(case: Path, tmp_path: Path, tmax: str, every: str) -> tuple[Path, Path]:
    """Run 0 -> tmax writing a checkpoint at ``every``; copy the folder, drop its final checkpoint (the run is
    as if stopped there, with files written past the checkpoint that the restart must cut back) and
    restart it to tmax."""
    import shutil

    full, leg = tmp_path / "full", tmp_path / "leg"
    sphlink_run(case, full, "--tmax", tmax, "--checkpoint-every", every)
    shutil.copytree(full, leg)
    cks = list_checkpoints(leg)
    assert len(cks) == 2
    cks[-1].unlink()
    mid = read_checkpoint(cks[0])
    assert 0 < mid.meta["time"] < float(tmax)
    sphlink_run(case, leg, "--restart")
    return full, leg


def test_floating_case_with_links_and_collisions_restarts_bit_for_bit(tmp_path):
    """A block falls on a spring-moored buoy (MuJoCo tendon, NSC contact from t = 0.11 s); the checkpoint at
    0.12 s falls inside the contact."""
    full, leg = _restart_from_mid_run_checkpoint(ROCK, tmp_path, "0.15", "0.12s")
    assert_same_outputs(full, leg)
    assert_same_state(full, leg)
    forces = (full / "ChronoBody_forces.csv").read_text().splitlines()
    head = forces[0].split(";")
    k = head.index("Body_rock_fx") + 8  # the rock's contact force z
    cfz = np.array([float(r.split(";")[k]) for r in forces[1:]])
    assert np.count_nonzero(cfz) >= 2, "the block should hit the buoy"
    ck = read_checkpoint(list_checkpoints(leg)[0])  # (the restart's final one is the newest)
    assert any(k.startswith("coupling/engine/contacts/") for k in ck.arrays)


def test_sigterm_leaves_a_checkpoint_and_the_restart_matches(tmp_path):
    """SIGTERM in the middle of a wave case with AWAS: the step finishes, a checkpoint is written, exit 0;
    restarted to 0.3 s it gives the files of an uninterrupted 0 -> 0.3 s run."""
    full, leg = tmp_path / "full", tmp_path / "leg"
    sphlink_run(AWAS, full, "--tmax", "0.3")
    proc = subprocess.Popen([sys.executable, "-m", "sphlink", "run", str(AWAS), "-o", str(leg), "--tmax", "0.3",
                             "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 600
    while not (leg / "particles" / "Part_0002.vtu").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline, "the run produced no output in time"
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert "interrupted at t=" in stdout and "--restart" in stdout, stdout
    assert "Traceback" not in stderr
    ck = read_checkpoint(list_checkpoints(leg)[-1])
    assert 0.1 <= ck.meta["time"] < 0.3
    sphlink_run(AWAS, leg, "--restart")
    assert_same_outputs(full, leg)
    assert_same_state(full, leg)
    rows = (full / "WavePaddle_mk10_awas.csv").read_text().splitlines()
    assert len(rows) >= 2 + 5  # AWAS ran (from 0.1 s) and wrote a row per output (savedata 1: "by part")


@pytest.fixture(scope="module")
def short_run(tmp_path_factory) -> Path:
    """The AWAS case run to 0.02 s with a checkpoint every output (two kept)."""
    out = tmp_path_factory.mktemp("short")
    with Simulation(AWAS, out, tmax=0.02, tout=0.005, checkpoint_every="1out") as sim:
        sim.run(progress=False)
    return out


def test_a_truncated_or_corrupt_checkpoint_falls_back_to_the_previous_one(short_run, tmp_path):
    import shutil

    out = tmp_path / "run"
    shutil.copytree(short_run, out)
    old, new = list_checkpoints(out)
    new.write_bytes(new.read_bytes()[: new.stat().st_size // 2])  # truncated
    sim = Simulation.restart(out, tmax=0.03)
    assert sim.restarted_from == old
    assert any("unreadable checkpoint" in w and old.name in w for w in sim.warnings), sim.warnings
    sim.close()
    data = bytearray(old.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one flipped byte: a CRC or checksum error
    old.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="no usable checkpoint"):
        Simulation.restart(out)
    proc = sphlink_run(AWAS, out, "--restart", check=False)
    assert proc.returncode == 2 and "no usable checkpoint" in proc.stderr, proc.stderr


def test_a_checkpoint_of_another_case_options_or_version_is_refused(short_run, tmp_path):
    import shutil

    out = tmp_path / "run"
    shutil.copytree(short_run, out)
    with pytest.raises(CheckpointError, match="another case or has changed"):
        Simulation.restart(out, ROCK)
    changed = tmp_path / "CaseAwasWall2D_Def.xml"
    changed.write_text(AWAS.read_text().replace('key="Visco" value="0.01"', 'key="Visco" value="0.02"'))
    with pytest.raises(CheckpointError, match="has changed since"):
        Simulation.restart(out, changed)
    with pytest.raises(CheckpointError, match="started with tout=0.005, not 0.01"):
        Simulation.restart(out, tout=0.01)
    with pytest.raises(CheckpointError, match="solver configuration differs.*shifting"):
        Simulation.restart(out, shifting=3)
    proc = sphlink_run(AWAS, out, "--restart", "--dp", "0.02", check=False)
    assert proc.returncode == 2 and "started with dp=0.03, not 0.02" in proc.stderr, proc.stderr
    ck = read_checkpoint(list_checkpoints(out)[-1])
    ck.meta["sphlink"] = "0.0.1"
    del ck.meta["digests"]
    for p in list_checkpoints(out):
        p.unlink()
    write_checkpoint(out, ck.meta["nstep"], ck.meta, ck.arrays)
    with pytest.raises(CheckpointError, match="written by sphlink 0.0.1"):
        Simulation.restart(out)


def test_restart_without_checkpoint_and_of_a_finished_run(short_run, tmp_path):
    proc = sphlink_run(AWAS, tmp_path / "empty", "--restart", check=False)
    assert proc.returncode == 2 and "no checkpoint to restart from" in proc.stderr, proc.stderr
    import shutil

    out = tmp_path / "run"
    shutil.copytree(short_run, out)
    proc = sphlink_run(AWAS, out, "--restart")
    assert "nothing to do" in proc.stdout and "larger --tmax" in proc.stdout


def test_checkpoint_every_forms():
    assert parse_checkpoint_every("0.5s").kind == "time"
    assert parse_checkpoint_every("10out") == parse_checkpoint_every("10outputs")
    assert parse_checkpoint_every("30min").value == 30.0
    assert parse_checkpoint_every("none").kind is None and parse_checkpoint_every(None).kind is None
    for bad in ("10", "1.5out", "-2s", "fast"):
        with pytest.raises(ValueError, match="not valid|whole number"):
            parse_checkpoint_every(bad)
    proc = sphlink_run(AWAS, Path("unused"), "--checkpoint-every", "10", check=False)
    assert proc.returncode == 2 and "--checkpoint-every" in proc.stderr
