"""Floating-body motion over the outputs of a run (DualSPHysics' FloatingInfo), from ``floatings.csv``.

The run writes one row per output with, per body ``mk<mkbound>``, the centre, linear and angular velocity, the fluid
force and torque (about the centre), the external force and torque and roll/pitch/yaw [deg]. :func:`floating_info`
returns, per body, those with FloatingInfo's quantities: the displacement of the centre from the first output
(surge, sway, heave) and the accelerations ``face``/``faceomega`` as ``(v_t1 − v_t0)/dt`` between outputs
(FloatingInfo takes them between the steps it stores; 0 at the first output). FloatingInfo's ``pre-acelin`` and
``pre-aceang`` (accelerations before constraints) are not written by the run and are left out.

:func:`write_floating_info` writes ``<name>_mk<mkbound>.csv`` per body (``FloatingMotion_mk61.csv``, the name
DualSPHysics' post-processing scripts give ``-savedata``), ``;`` separated, with FloatingInfo's column names
(:data:`CSV_COLUMNS`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["floating_info", "write_floating_info", "read_floatings_csv", "body_mkbounds", "INFO_FIELDS",
           "CSV_COLUMNS"]

_V = "xyz"
#: fields of each body's table, in order
INFO_FIELDS = (["part", "time"] + [f"vel_{c}" for c in _V] + [f"omega_{c}" for c in _V]
               + [f"center_{c}" for c in _V] + ["surge", "sway", "heave", "roll", "pitch", "yaw"]
               + [f"ace_{c}" for c in _V] + [f"alpha_{c}" for c in _V]
               + [f"extforce_{c}" for c in _V] + [f"exttorque_{c}" for c in _V]
               + [f"fluidforce_{c}" for c in _V] + [f"fluidtorque_{c}" for c in _V])

#: FloatingInfo's CSV column of each field (names and units of its help text)
CSV_COLUMNS = {"part": "Part", "time": "Time [s]",
               **{f"vel_{c}": f"fvel.{c} [m/s]" for c in _V}, **{f"omega_{c}": f"fomega.{c} [rad/s]" for c in _V},
               **{f"center_{c}": f"center.{c} [m]" for c in _V},
               "surge": "surge [m]", "sway": "sway [m]", "heave": "heave [m]",
               "roll": "roll [deg]", "pitch": "pitch [deg]", "yaw": "yaw [deg]",
               **{f"ace_{c}": f"face.{c} [m/s^2]" for c in _V},
               **{f"alpha_{c}": f"faceomega.{c} [rad/s^2]" for c in _V},
               **{f"extforce_{c}": f"extforcelin.{c} [N]" for c in _V},
               **{f"exttorque_{c}": f"extforceang.{c} [N*m]" for c in _V},
               **{f"fluidforce_{c}": f"fluidforcelin.{c} [N]" for c in _V},
               **{f"fluidtorque_{c}": f"fluidforceang.{c} [N*m]" for c in _V}}

_DTYPE = np.dtype([(f, np.int64 if f == "part" else np.float64) for f in INFO_FIELDS])


def read_floatings_csv(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a run's ``floatings.csv`` (``,`` separated, one row per output) as float arrays."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no floatings.csv (the run has no floating bodies?)")
    lines = [s for s in path.read_text().splitlines() if s.strip()]
    head = lines[0].split(",")
    vals = np.array([[float(v) for v in s.split(",")] for s in lines[1:]], float).reshape(-1, len(head))
    return {h: vals[:, k] for k, h in enumerate(head)}


def body_mkbounds(data: dict[str, np.ndarray]) -> list[int]:
    """The mkbound of each body in a :func:`read_floatings_csv` table, in file order."""
    out: list[int] = []
    for h in data:
        if h.startswith("mk") and h.endswith("_centerx"):
            out.append(int(h[2:-len("_centerx")]))
    return out


def _body_table(data: dict[str, np.ndarray], mb: int) -> np.ndarray:
    t = data["time"]
    n = len(t)
    out = np.zeros(n, dtype=_DTYPE)
    out["part"] = np.arange(n)
    out["time"] = t
    p = f"mk{mb}_"
    for src, dst in (("vel", "vel"), ("omega", "omega"), ("center", "center"), ("extforce", "extforce"),
                     ("exttorque", "exttorque"), ("fluidforce", "fluidforce"), ("fluidtorque", "fluidtorque")):
        for c in _V:
            key = f"{p}{src}{c}"
            if key in data:
                out[f"{dst}_{c}"] = data[key]
    for a in ("roll", "pitch", "yaw"):
        out[a] = data[f"{p}{a}"]
    for c, name in zip(_V, ("surge", "sway", "heave"), strict=True):
        out[name] = out[f"center_{c}"] - out[f"center_{c}"][0]
    if n > 1:
        dt = np.diff(t)
        dt = np.where(dt > 0, dt, np.nan)
        for c in _V:
            out[f"ace_{c}"][1:] = np.diff(out[f"vel_{c}"]) / dt
            out[f"alpha_{c}"][1:] = np.diff(out[f"omega_{c}"]) / dt
    return out


def floating_info(rundir: str | Path, mkbound: int | Sequence[int] | None = None, *, as_frame: bool = False,
                  first: int | None = None, last: int | None = None) -> dict[int, Any]:
    """Motion and loads of each floating body at each output of a run (FloatingInfo).

    Args:
        rundir: the run folder (with ``floatings.csv``).
        mkbound: only these bodies (``-onlymk``, by mkbound as in ``floatings.csv``); default all.
        as_frame: pandas DataFrames (need pandas) instead of NumPy structured arrays.
        first, last: output numbers to start and end at (inclusive).

    Returns:
        ``{mkbound: table}``, each table one row per output with the fields :data:`INFO_FIELDS` (units in
        :data:`CSV_COLUMNS`).

    Raises:
        FileNotFoundError: the run has no ``floatings.csv``.
        ValueError: an mkbound that is not a floating body of the run.
    """
    data = read_floatings_csv(Path(rundir) / "floatings.csv")
    have = body_mkbounds(data)
    want = have if mkbound is None else [int(v) for v in np.atleast_1d(mkbound)]
    missing = sorted(set(want) - set(have))
    if missing:
        raise ValueError(f"mkbound {missing} is not a floating body of the run (bodies: {have})")
    out: dict[int, Any] = {}
    for mb in want:
        tab = _body_table(data, mb)
        keep = np.ones(len(tab), bool)
        if first is not None:
            keep &= tab["part"] >= first
        if last is not None:
            keep &= tab["part"] <= last
        tab = tab[keep]
        if as_frame:
            import pandas as pd

            tab = pd.DataFrame(tab)
        out[mb] = tab
    return out


def write_floating_info(info: dict[int, Any], outdir: str | Path, name: str = "FloatingMotion", sep: str = ";",
                        motion: bool = True) -> list[Path]:
    """Write each body's :func:`floating_info` table as ``<outdir>/<name>_mk<mkbound>.csv``; ``motion=False``
    leaves out the motion columns (FloatingInfo's ``-savemotion:0``: only part, time and the loads)."""
    from sphlink.io.atomic import write_text_atomic

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    fields = list(INFO_FIELDS)
    if not motion:
        fields = [f for f in fields if f in ("part", "time") or f.startswith(("extforce", "exttorque", "fluid"))]
    paths = []
    for mb, tab in info.items():
        if hasattr(tab, "to_records"):
            tab = tab.to_records(index=False)
        lines = [sep.join(CSV_COLUMNS[f] for f in fields)]
        for row in tab:
            lines.append(sep.join(str(int(row[f])) if f == "part" else f"{float(row[f]):.9g}" for f in fields))
        p = outdir / f"{name}_mk{mb}.csv"
        write_text_atomic(p, "\n".join(lines) + "\n")
        paths.append(p)
    return paths
