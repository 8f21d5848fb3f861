"""The CSV files of DualSPHysics' Chrono coupling, written by sphlink for any engine (coupling.md §5.1–§5.3).

- ``ChronoExchange_mkbound_<N>.csv``: per floating body, what the fluid gave the engine (``face`` = total force
  / mass, ``fomegaace`` = world inertia⁻¹ · total torque, before ``<scaleforce>``) and what came back (velocity,
  centre, angular velocity).
- ``ChronoBody_forces.csv``: per body of the engine's list (the case's bodies in XML order, then one
  ``virtual_body`` per single-body link and one ``virtual_body_pulley`` per pulley, as Chrono) the applied
  force and torque and the contact force and torque.
- ``ChronoLink_forces.csv``: per link (point-line ``_AUTO``/``_AUTO2`` sub-links and the pulley's hidden
  revolute included) the spring/damper force and torque; 0 for pure constraints.

Headers and separators are DualSPHysics' (``;``; the forces files end every line with ``;``). Differences,
all deliberate: numbers are written with full precision (shortest round-trip form) instead of ``%f``; the
``time`` of a row is the time of the state it holds (sphlink's bodies move over the same interval as the
fluid, DualSPHysics reports the start of the step with a one-step lag); torques and link forces are in the
world frame (Chrono writes torques in body axes and link forces in the second marker's axes).

The writer takes the coupling's objects duck-typed (``sphlink.io`` does not import ``sphlink.multibody``): a
``MultibodySystem`` (``floating`` bodies with ``name``, ``mkbound``, ``mass``, ``inertia``; ``links`` with
``name``; ``write_collision_vtk(path)``), an engine (``state()``, ``report()``) and per call the loads
(``force``, ``torque``) and states (``vel``, ``center``, ``omega``) arrays.

Rows are written with the ``savedata`` rule of §5.1 (``< 0`` none, ``0`` every call including the
Symplectic predictor, ``> 0`` one row per interval at committed calls). Each row is appended with a single
``write`` on a file opened in append mode, so a killed run leaves whole lines only.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from sphlink.io.checkpoint import CheckpointError
from sphlink.rotations import quat_to_matrix

__all__ = ["ChronoOutputs", "EXCHANGE_HEADER"]

EXCHANGE_HEADER = ("nstep;time [s];dt [s];predictor;face.x [m/s^2];face.y [m/s^2];face.z [m/s^2];"
                   "fomegaace.x [rad/s^2];fomegaace.y [rad/s^2];fomegaace.z [rad/s^2];fvel.x [m/s];fvel.y [m/s];"
                   "fvel.z [m/s];fcenter.x [m];fcenter.y [m];fcenter.z [m];fomega.x [rad/s];fomega.y [rad/s];"
                   "fomega.z [rad/s]")
_BODY_COLS = ("fx", "fy", "fz", "mx", "my", "mz", "cfx", "cfy", "cfz", "cmx", "cmy", "cmz")
_LINK_COLS = ("forcex", "fy", "fz", "mx", "my", "mz")


def _num(v: float) -> str:
    return repr(float(v))


class _AppendFile:
    """A text file written line by line, each line with one ``os.write`` (O_APPEND).

    ``resume_size``: continue a file a checkpoint left (a restart): cut it back to that many bytes and append,
    without writing the header again.
    """

    def __init__(self, path: Path, header: str, resume_size: int | None = None) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        if resume_size is None:
            self.fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_APPEND, 0o644)
            self.write(header)
            return
        size = path.stat().st_size if path.exists() else -1
        if size < resume_size:
            raise CheckpointError(f"the run's file is shorter ({max(size, 0)} bytes) than when the checkpoint was "
                                  f"written ({resume_size} bytes): it cannot be continued", file=str(path))
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND)
        os.ftruncate(self.fd, resume_size)

    def write(self, line: str) -> None:
        os.write(self.fd, (line + "\n").encode())

    def size(self) -> int:
        """Bytes written so far."""
        return os.fstat(self.fd).st_size

    def close(self) -> None:
        os.close(self.fd)


def engine_body_names(chrono: Any) -> list[str]:
    """Chrono's body list: the XML bodies in order, then the virtual bodies created by links."""
    names = [b.name for b in chrono.bodies]
    for lk in chrono.links:
        if lk.kind == "pulley":
            names.append("virtual_body_pulley")
        elif lk.body2 is None:
            names.append("virtual_body")
    return names


def engine_link_names(chrono: Any) -> list[str]:
    """Chrono's link list with the extra point-line sub-links and the pulley's hidden revolute."""
    names = []
    for lk in chrono.links:
        names.append(lk.name)
        if lk.kind == "pointline" and lk.rotvector is not None:
            names.append(f"{lk.name}_AUTO")
            if lk.rotvector2 is not None:
                names.append(f"{lk.name}_AUTO2")
        if lk.kind == "pulley":
            names.append(f"{lk.name}_revolute")
    return names


class ChronoOutputs:
    """Recorder of the coupling (``FloatingCoupling.recorder``) that writes the three CSV kinds."""

    def __init__(self, outdir: str | Path, system: Any, chrono: Any, engine: Any,
                 resume: dict[str, np.ndarray] | None = None) -> None:
        self.system = system
        self.chrono = chrono
        self.engine = engine
        self.savedata = float(chrono.savedata)
        self.next_time = 0.0 if self.savedata >= 0 else float("inf")
        self.last_time_ok = -1.0
        self.enabled = self.savedata >= 0
        self._files: dict[str, _AppendFile] = {}
        if not self.enabled:
            return
        out = Path(outdir)
        system.write_collision_vtk(out / "chrono_objs" / "CollisionGeometry.vtk")  # if it has contact geometry
        if resume is not None:  # a restart: the schedule and the files' lengths at the checkpoint
            self.next_time, self.last_time_ok = float(resume["next_time"]), float(resume["last_time_ok"])
        sizes = {} if resume is None else {k[len("size/"):]: int(v) for k, v in resume.items() if k.startswith("size/")}
        floating = system.floating
        self._float_index = {b.name: i for i, b in enumerate(floating)}
        self.inertia0 = [np.asarray(b.inertia, float) for b in floating]
        self.mass = np.array([b.mass for b in floating])
        for b in floating:
            self._files[f"x{b.mkbound}"] = _AppendFile(out / f"ChronoExchange_mkbound_{b.mkbound}.csv",
                                                       EXCHANGE_HEADER, sizes.get(f"x{b.mkbound}"))
        self.body_names = engine_body_names(chrono)
        self.link_names = engine_link_names(chrono)
        head = "Time;" + "".join(f"Body_{n}_{_BODY_COLS[0]};" + "".join(f"{c};" for c in _BODY_COLS[1:])
                                 for n in self.body_names)
        self._files["bodies"] = _AppendFile(out / "ChronoBody_forces.csv", head, sizes.get("bodies"))
        head = "Time;" + "".join(f"Link_{n}_{_LINK_COLS[0]};" + "".join(f"{c};" for c in _LINK_COLS[1:])
                                 for n in self.link_names)
        self._files["links"] = _AppendFile(out / "ChronoLink_forces.csv", head, sizes.get("links"))
        self._link_index = {lk.name: k for k, lk in enumerate(system.links)}

    def _due(self, t: float, predictor: bool) -> bool:
        tol = 1e-12 * max(1.0, abs(t))
        ok = (abs(self.last_time_ok - t) <= tol or self.next_time <= t + tol) and (self.savedata == 0 or not predictor)
        if ok and abs(self.last_time_ok - t) > tol:
            if self.savedata > 0:
                while self.next_time <= t + tol:
                    self.next_time += self.savedata
            self.last_time_ok = t
        return ok

    def __call__(self, solver: Any, stage: str, dt: float, loads: Any, states: Any) -> None:
        if not self.enabled:
            return
        predictor = stage == "predictor"
        t = float(solver.time + dt)
        if not self._due(t, predictor):
            return
        committed = self.engine.state()
        nstep = int(solver.nstep)
        for i, b in enumerate(self.system.floating):
            r = quat_to_matrix(committed.quat[i])
            iw = r @ self.inertia0[i] @ r.T
            face = loads.force[i] / self.mass[i]
            alpha = np.linalg.lstsq(iw, loads.torque[i], rcond=None)[0] if np.any(iw) else np.zeros(3)
            vals = [*face, *alpha, *states.vel[i], *states.center[i], *states.omega[i]]
            self._files[f"x{b.mkbound}"].write(f"{nstep};{_num(t)};{_num(dt)};{'True' if predictor else 'False'};"
                                               + ";".join(_num(v) for v in vals))
        rep = self.engine.report() if not predictor else None
        applied_f = rep["applied_force"] if rep is not None else loads.force
        applied_t = rep["applied_torque"] if rep is not None else loads.torque
        row = [_num(t)]
        for name in self.body_names:
            i = self._float_index.get(name)
            vals = np.zeros(12)
            if i is not None:
                vals[:3] = applied_f[i]
                vals[3:6] = applied_t[i]
                if rep is not None and "contact_force" in rep:
                    vals[6:9] = rep["contact_force"][i]
                    vals[9:12] = rep["contact_torque"][i]
            row.extend(_num(v) for v in vals)
        self._files["bodies"].write(";".join(row) + ";")
        rep = rep if rep is not None else self.engine.report()
        row = [_num(t)]
        for name in self.link_names:
            k = self._link_index.get(name)
            vals = np.zeros(6)
            if k is not None and "link_force" in rep:
                vals[:3] = rep["link_force"][k]
                vals[3:] = rep["link_torque"][k]
            row.extend(_num(v) for v in vals)
        self._files["links"].write(";".join(row) + ";")

    def state_dict(self) -> dict[str, np.ndarray]:
        """The row schedule and each file's length (a checkpoint; ``resume=`` continues from it)."""
        d = {"next_time": np.asarray(self.next_time), "last_time_ok": np.asarray(self.last_time_ok)}
        d.update({f"size/{k}": np.asarray(f.size(), np.int64) for k, f in self._files.items()})
        return d

    def close(self) -> None:
        for f in self._files.values():
            f.close()
        self._files.clear()
