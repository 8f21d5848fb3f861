"""The built-in engine: free rigid bodies, Newton–Euler with quaternions (no links, no contacts).

Translation over a step of length dt with constant total force F (exact for constant loads):
``x' = x + v·dt + ½·a·dt²``, ``v' = v + a·dt``, ``a = F/m`` restricted to the free axes.

Rotation, all rotational DOF free: the symmetric splitting of Dullweber, Leimkuhler & McLachlan
(J. Chem. Phys. 107, 5840, 1997): half kick of the world angular momentum by the torque, then exact
rotations about the principal axes x(½) y(½) z(1) y(½) x(½) of the free-body flow, then a half kick.
It conserves the spatial angular momentum exactly and the kinetic energy without drift, and includes
the gyroscopic term ω × Iω by construction.  The inertia used is the principal decomposition of
the body's tensor.

Restricted rotation (``rotationDOF`` with zeros, or 2D): the angular velocity is confined to the
free world axes S, ``(Sᵀ I S)·α̇ = Sᵀ(τ − ω × Iω)`` — a projection of the equations, not a velocity
reset — and the orientation turns by ``exp(ω·dt)``.  With one free axis this is exact.

Locked translation axes get no acceleration and no velocity: their coordinates stay exactly at their
initial values.  Imposed velocity components (``linearvel``/``angularvel``, NaN = free) override the
computed ones, positions then follow the trapezoidal rule of the imposed velocity.  While
``t < FtPause`` bodies do not move and report zero velocity; they start with their initial velocity
when the pause ends.
"""

from __future__ import annotations

import numpy as np

from sphlink.multibody.interface import BodyLoads, BodyStates
from sphlink.multibody.system import MultibodySystem, series_value
from sphlink.rotations import matrix_to_quat, quat_from_rotvec, quat_multiply, quat_to_matrix

__all__ = ["RigidEngine"]


def _axis_rotation(axis: int, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    if axis == 0:
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


class RigidEngine:
    """Free rigid bodies under the loads the fluid gives them (DualSPHysics' RigidAlgorithm=1)."""

    name = "sphlink rigid"
    version = "1.0"

    def __init__(self) -> None:
        self.system: MultibodySystem | None = None
        self._state: BodyStates | None = None
        self._report: dict[str, np.ndarray] = {}

    # ------------------------------------------------------------------ protocol
    def configure(self, system: MultibodySystem) -> None:
        self.system = system
        bodies = system.floating
        n = len(bodies)
        self.mass = np.array([b.mass for b in bodies])
        self.tdof = np.array([b.translation_dof for b in bodies], dtype=bool).reshape(n, 3)
        self.rdof = np.array([b.rotation_dof for b in bodies], dtype=bool).reshape(n, 3)
        self.inertia0 = np.array([b.inertia for b in bodies]).reshape(n, 3, 3)
        # principal axes: inertia0 = P diag(Ip) P^T; the "principal frame" is P at t = 0
        self.ip = np.zeros((n, 3))
        self.pax = np.zeros((n, 3, 3))
        for i in range(n):
            w, v = np.linalg.eigh(self.inertia0[i])
            if np.linalg.det(v) < 0:
                v[:, 0] = -v[:, 0]
            self.ip[i], self.pax[i] = w, v
        vel = np.array([b.linearvelini for b in bodies]).reshape(n, 3) * self.tdof
        omg = np.array([b.angularvelini for b in bodies]).reshape(n, 3) * self.rdof
        q = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
        self._state = BodyStates(np.array([b.center for b in bodies]).reshape(n, 3), q, vel, omg)
        self._report = {"applied_force": np.zeros((n, 3)), "applied_torque": np.zeros((n, 3))}
        self._paused = system.ftpause > 0

    def state(self) -> BodyStates:
        assert self._state is not None, "configure() first"
        return self._state.copy()

    def advance(self, t: float, dt: float, loads: BodyLoads, commit: bool) -> BodyStates:
        assert self.system is not None and self._state is not None, "configure() first"
        s = self._state
        new = s.copy()
        bodies = self.system.floating
        pause = self.system.ftpause
        tol = 1e-9 * max(dt, 1e-300)
        paused = t + dt <= pause + tol
        if paused:
            new.vel[:] = 0.0
            new.omega[:] = 0.0
        else:
            for i, body in enumerate(bodies):
                if self._paused:  # the pause has just ended: start with the initial velocities
                    new.vel[i] = body.linearvelini * self.tdof[i]
                    new.omega[i] = body.angularvelini * self.rdof[i]
                    s_i = BodyStates(s.center[i:i + 1], s.quat[i:i + 1], new.vel[i:i + 1], new.omega[i:i + 1])
                else:
                    s_i = BodyStates(s.center[i:i + 1], s.quat[i:i + 1], s.vel[i:i + 1], s.omega[i:i + 1])
                self._advance_body(i, body, t, dt, loads.force[i], loads.torque[i], s_i, new)
        if commit:
            self._paused = paused
            self._state = new.copy()
            self._report = {"applied_force": np.array(loads.force, float).copy(),
                            "applied_torque": np.array(loads.torque, float).copy()}
        return new

    def report(self) -> dict[str, np.ndarray]:
        return {k: v.copy() for k, v in self._report.items()}

    def state_dict(self) -> dict[str, np.ndarray]:
        """The committed body states, the pause flag and the last report (a checkpoint)."""
        s = self._state
        out = {"center": s.center, "quat": s.quat, "vel": s.vel, "omega": s.omega, "paused": self._paused}
        out.update({f"report/{k}": v for k, v in self._report.items()})
        return {k: np.array(v) for k, v in out.items()}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        if d["center"].shape != self._state.center.shape:
            raise ValueError("the checkpoint has another number of bodies")
        self._state = BodyStates(*(np.array(d[k]) for k in ("center", "quat", "vel", "omega")))
        self._paused = bool(d["paused"])
        self._report = {k[len("report/"):]: np.array(v) for k, v in d.items() if k.startswith("report/")}

    def summary(self) -> str:
        assert self.system is not None
        lines = [f"Multibody engine: {self.name} v{self.version} (free rigid bodies, Newton–Euler)",
                 f"  bodies: {len(self.system.floating)}  2D: {self.system.is2d}  FtPause: {self.system.ftpause:g} s"]
        for b in self.system.floating:
            tr = "".join(a for a, f in zip("xyz", b.translation_dof, strict=True) if f) or "-"
            ro = "".join(a for a, f in zip("xyz", b.rotation_dof, strict=True) if f) or "-"
            lines.append(f"  {b.name}: mass {b.mass:.6g} kg, centre ({', '.join(f'{c:.6g}' for c in b.center)}) m, "
                         f"free translation {tr}, rotation {ro}")
        return "\n".join(lines)

    # ------------------------------------------------------------------ dynamics
    def _advance_body(self, i: int, body, t: float, dt: float, force: np.ndarray, torque: np.ndarray,
                      s: BodyStates, out: BodyStates) -> None:
        tdof, rdof = self.tdof[i], self.rdof[i]
        x, v = s.center[0], s.vel[0]
        a = np.where(tdof, np.asarray(force, float) / self.mass[i], 0.0)
        v_new = np.where(tdof, v + a * dt, 0.0)
        x_new = x + np.where(tdof, v * dt + 0.5 * a * dt * dt, 0.0)
        imp = series_value(body.linearvel, t + dt)
        if imp is not None:
            imp0 = series_value(body.linearvel, t)
            m = ~np.isnan(imp)
            v_new[m] = imp[m]
            x_new[m] = x[m] + 0.5 * (np.where(np.isnan(imp0), v, imp0)[m] + imp[m]) * dt
        out.center[i], out.vel[i] = x_new, v_new

        q, w = s.quat[0], s.omega[0]
        tau = np.asarray(torque, float)
        imp_w = series_value(body.angularvel, t + dt)
        if rdof.all() and imp_w is None:
            q_new, w_new = self._dlm(i, q, w, tau, dt)
        else:
            q_new, w_new = self._restricted(i, q, w, tau, dt, rdof)
            if imp_w is not None:
                m = ~np.isnan(imp_w)
                w_new[m] = imp_w[m]
        out.quat[i], out.omega[i] = q_new / np.linalg.norm(q_new), w_new

    def _world_inertia(self, i: int, r: np.ndarray) -> np.ndarray:
        return r @ self.inertia0[i] @ r.T

    def _dlm(self, i: int, q: np.ndarray, w: np.ndarray, tau: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        r = quat_to_matrix(q)
        lw = self._world_inertia(i, r) @ w + 0.5 * dt * tau  # half kick
        # principal frame: Q = R P maps principal-frame vectors to the world
        qm = r @ self.pax[i]
        lb = qm.T @ lw
        ip = self.ip[i]
        for axis, frac in ((0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)):
            if ip[axis] <= 0:
                continue
            ang = frac * dt * lb[axis] / ip[axis]
            rot = _axis_rotation(axis, ang)
            lb = rot.T @ lb
            qm = qm @ rot
        lw = qm @ lb + 0.5 * dt * tau  # half kick
        r_new = qm @ self.pax[i].T
        w_new = np.linalg.solve(self._world_inertia(i, r_new), lw)
        return matrix_to_quat(r_new), w_new

    def _restricted(self, i: int, q: np.ndarray, w: np.ndarray, tau: np.ndarray, dt: float,
                    rdof: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not rdof.any():
            return q.copy(), np.zeros(3)
        sel = np.eye(3)[:, rdof]  # free world axes as columns
        r = quat_to_matrix(q)
        iw = self._world_inertia(i, r)
        rhs = sel.T @ (tau - np.cross(w, iw @ w))
        alpha = np.linalg.solve(sel.T @ iw @ sel, rhs)
        w_free = sel.T @ w + alpha * dt
        w_new = sel @ w_free
        q_new = quat_multiply(quat_from_rotvec(0.5 * (w + w_new) * dt), q)
        return q_new, w_new
