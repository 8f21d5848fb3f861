"""Particle counts and flow rates through boxes over a run, like DualSPHysics' FlowTool.

FlowTool "generates CSV files with number of particles that enter or leave the domains, volume and flow rates"
(help text). Here a domain is an axis-aligned box (``name:xmin,ymin,zmin:xmax,ymax,zmax``; FlowTool's general
prisms of ``-fileboxes`` are not read); in a 2-D run the y limits are ignored. Particles are followed by their id
(``idp``), so for each box and each output k after the first (the first output only gives the count):

* ``count``: particles inside at output k (limits included);
* ``in`` / ``out``: particles inside at k and not at k−1 / inside at k−1 and not at k;
* ``in_acc`` / ``out_acc``: their sums since the first output;
* ``vol`` = count·V [m³] (m² per metre of width in 2-D), V = massfluid/rhop0 = dp^dim the nominal particle
  volume (FlowTool counts particles, so the volume is that of the counted particles, not the compressed one);
* ``flow_in`` / ``flow_out`` = in·V/Δt, out·V/Δt and ``flow`` = (in − out)·V/Δt = Δvol/Δt [m³/s; m²/s in 2-D],
  Δt the time between the two outputs (``units="l/s"`` multiplies volumes and rates by 1000, FlowTool's
  ``-units:1``).

The rates are averages over each output interval: a particle that enters and leaves a box between two outputs is
not seen, so the box should be longer than the distance a particle travels in one output interval.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sphlink.measure import read_particles
from sphlink.post.partvtk import (
    _table,
    _write_csv,
    check_filters,
    in_box,
    parse_box,
    read_run_info,
    run_outputs,
    select_mask,
)

__all__ = ["FlowBox", "parse_flow_box", "flow", "flow_counts"]

_UNITS = {"m3/s": 1.0, "l/s": 1000.0}


@dataclass(frozen=True)
class FlowBox:
    """An axis-aligned control box: ``name`` and limits ``pmin``, ``pmax`` (3,) [m]."""

    name: str
    pmin: tuple[float, float, float]
    pmax: tuple[float, float, float]

    @property
    def limits(self) -> np.ndarray:
        return np.array([self.pmin, self.pmax], dtype=float)


def parse_flow_box(spec: str | FlowBox, index: int = 0) -> FlowBox:
    """``"name:xmin,ymin,zmin:xmax,ymax,zmax"`` or ``"xmin,ymin,zmin:xmax,ymax,zmax"`` (name ``Box<index+1>``)."""
    if isinstance(spec, FlowBox):
        return spec
    parts = [p.strip() for p in spec.split(":")]
    name = f"Box{index + 1}"
    if len(parts) == 3:
        name, parts = parts[0], parts[1:]
    if len(parts) != 2 or not re.fullmatch(r"[A-Za-z_][\w.-]*", name):
        raise ValueError(f"box '{spec}': expected name:xmin,ymin,zmin:xmax,ymax,zmax (name: letters, digits, _)")
    lim = parse_box(",".join(parts))
    return FlowBox(name, tuple(lim[0]), tuple(lim[1]))  # type: ignore[arg-type]


def flow_counts(frames: Sequence[tuple[float, np.ndarray, np.ndarray]], boxes: Sequence[FlowBox], volume: float,
                dim: int = 3, scale: float = 1.0) -> dict[str, np.ndarray]:
    """The FlowTool columns (module docstring) from ``frames`` = (time [s], pos (n, 3), idp (n,)) of the selected
    particles, in time order; ``volume`` [m³] per particle; ``scale`` multiplies volumes and rates."""
    nt = len(frames)
    times = np.asarray([f[0] for f in frames], dtype=float)
    cols: dict[str, np.ndarray] = {"time": times}
    v = volume * scale
    for box in boxes:
        count = np.zeros(nt, np.int64)
        nin = np.zeros(nt, np.int64)
        nout = np.zeros(nt, np.int64)
        prev: np.ndarray | None = None
        for k, (_, pos, idp) in enumerate(frames):
            ids = np.unique(np.asarray(idp)[in_box(np.asarray(pos, float), box.limits, dim)])
            count[k] = len(ids)
            if prev is not None:
                nin[k] = len(np.setdiff1d(ids, prev, assume_unique=True))
                nout[k] = len(np.setdiff1d(prev, ids, assume_unique=True))
            prev = ids
        dt = np.diff(times, prepend=np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            fin, fout = nin * v / dt, nout * v / dt
        fin[0] = fout[0] = np.nan
        n = box.name
        cols.update({f"{n}_count": count, f"{n}_in": nin, f"{n}_out": nout, f"{n}_in_acc": np.cumsum(nin),
                     f"{n}_out_acc": np.cumsum(nout), f"{n}_vol": count * v, f"{n}_flow_in": fin,
                     f"{n}_flow_out": fout, f"{n}_flow": fin - fout})
    return cols


def flow(rundir: str | Path, boxes: Sequence[str | FlowBox], *, csv: str | Path | None = None,
         onlytype: Any = None, onlymk: Any = None, first: int | None = None, last: int | None = None,
         units: str = "m3/s", csvsep: int = 0, progress: bool = True, frame: bool | None = None):
    """Counts and flow rates through ``boxes`` for every output of the run folder ``rundir`` (module docstring).

    ``onlytype`` preselects the fluid; ``csv``: a file to write (``;`` separator unless ``csvsep=1``; the default
    None writes nothing, the CLI writes ``<rundir>/FlowBoxes.csv``). Returns one row per output (``part``, ``time``
    and the columns of each box) as a pandas DataFrame (``frame`` None: when pandas is installed) or a dict of
    NumPy arrays.
    """
    from tqdm import tqdm

    if units not in _UNITS:
        raise ValueError(f"units={units!r}: expected one of {', '.join(_UNITS)}")
    boxes = [parse_flow_box(b, k) for k, b in enumerate(boxes)]
    if not boxes:
        raise ValueError("flow needs at least one box")
    if len({b.name for b in boxes}) != len(boxes):
        raise ValueError("flow: box names must differ")
    check_filters(onlytype=onlytype, onlymk=onlymk)
    rundir = Path(rundir)
    info = read_run_info(rundir)
    dim = int(info.get("dim", 3))
    volume = float(info["massfluid"]) / float(info.get("rhop0", 1000.0))
    outs = run_outputs(rundir, first, last)
    frames = []
    for _, t, f in tqdm(outs, desc="flow", unit="file", disable=not progress):
        data = read_particles(f)
        mask = select_mask(data, onlytype=onlytype, onlymk=onlymk, default_types=("fluid",), dim=dim)
        frames.append((t, np.asarray(data["pos"])[mask], np.asarray(data["idp"])[mask]))
    cols = {"part": np.asarray([o[0] for o in outs], dtype=np.int64)}
    cols.update(flow_counts(frames, boxes, volume, dim, _UNITS[units]))
    if csv is not None:
        _write_csv(Path(csv), cols, "," if csvsep else ";")
    return _table(cols, frame)
