"""Prescribed motion of moving boundaries (``<motion>``, DualSPHysics' JMotion).

Each ``<objreal ref=R>`` gives, at every time t, a rigid transform ``P(t)`` (4×4, from the initial
positions of mkbound R to its positions at t).  Movements run in a chain: ``<begin mov start
finish>`` starts movement ``mov`` at ``start``; each movement lasts ``duration`` (−1 = forever) and
then hands over to ``next`` (no ``next``: the object stops); after ``finish`` the object stays where
it is.  Nested ``<obj>`` groups move their children with them (child pose = parent ∘ child).

Movement laws, over the local time τ since the movement started (angles in radians):

* ``mvrect``: x = v·τ;  ``mvrectace``: x = v0·τ + ½a·τ² (v0 = ``velini`` or the velocity reached);
* ``mvrot``: rotation by ω·τ about the axis ``axisp1 → axisp2``;  ``mvrotace``: ω0·τ + ½α·τ²;
* ``mvcir``/``mvcirace``/``mvcirsinu``: the object translates so that its ``ref`` point turns about
  the axis (orientation kept);
* ``mvrectsinu``: x_i = A_i·sin(2πf_i·τ + φ_i) − A_i·sin φ_i;  ``mvrotsinu``: θ = A·sin(2πfτ+φ) − A·sin φ;
* ``mvrectfile``/``mvfile``: displacement = p(τ) − p(0), linearly interpolated in the file's table
  (held at the last row after its end);  ``mvrotfile``: angle θ(τ) − θ(0) from the file;
* ``wait``/``mvnull``: no motion (``mvnull`` marks paddles driven by ``<wavepaddles>``).

:class:`CaseMotion` implements the solver's motion contract: ``transforms(t, dt)`` returns, for each
moving mk, the matrix ``P(t+dt)·P(t)⁻¹`` that maps positions at t to positions at t+dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphlink.case.model import Case, MotionObject, MotionSegment
from sphlink.sph.motion import rotation_matrix, translation_matrix

__all__ = ["CaseMotion", "ObjectMotion"]


@dataclass
class _Carry:
    """Rates reached at the end of a movement, used by a following ``*ace`` movement without velini."""

    vel: np.ndarray
    omega: float


def _segment_pose(seg: MotionSegment, tau: float, carry: _Carry) -> tuple[np.ndarray, _Carry]:
    """Transform of one movement after local time ``tau`` and the rates at that time."""
    p = seg.params
    k = seg.kind
    zero = np.zeros(3)
    if k in ("wait", "mvnull"):
        return np.eye(4), _Carry(zero, 0.0)
    if k == "mvrect":
        v = np.asarray(p["vel"], float)
        return translation_matrix(v * tau), _Carry(v, 0.0)
    if k == "mvrectace":
        v0 = np.asarray(p["velini"], float) if p["velini"] is not None else carry.vel
        a = np.asarray(p["ace"], float)
        return translation_matrix(v0 * tau + 0.5 * a * tau * tau), _Carry(v0 + a * tau, 0.0)
    if k in ("mvrot", "mvrotace", "mvcir", "mvcirace"):
        if k.endswith("ace"):
            w0 = p["velini"] if p["velini"] is not None else carry.omega
            ang, w = w0 * tau + 0.5 * p["ace"] * tau * tau, w0 + p["ace"] * tau
        else:
            ang, w = p["vel"] * tau, p["vel"]
        rot = rotation_matrix(p["axisp1"], np.subtract(p["axisp2"], p["axisp1"]), ang)
        if k.startswith("mvcir"):
            ref = np.asarray(p["ref"], float)
            return translation_matrix(rot[:3, :3] @ ref + rot[:3, 3] - ref), _Carry(zero, w)
        return rot, _Carry(zero, w)
    if k == "mvrectsinu":
        f, amp, ph = (np.asarray(p[n], float) for n in ("freq", "ampl", "phase"))
        arg = 2 * np.pi * f * tau + ph
        return translation_matrix(amp * np.sin(arg) - amp * np.sin(ph)), _Carry(amp * 2 * np.pi * f * np.cos(arg), 0.0)
    if k in ("mvrotsinu", "mvcirsinu"):
        arg = 2 * math.pi * p["freq"] * tau + p["phase"]
        ang = p["ampl"] * (math.sin(arg) - math.sin(p["phase"]))
        rot = rotation_matrix(p["axisp1"], np.subtract(p["axisp2"], p["axisp1"]), ang)
        w = p["ampl"] * 2 * math.pi * p["freq"] * math.cos(arg)
        if k == "mvcirsinu":
            ref = np.asarray(p["ref"], float)
            return translation_matrix(rot[:3, :3] @ ref + rot[:3, 3] - ref), _Carry(zero, w)
        return rot, _Carry(zero, w)
    if k in ("mvrectfile", "mvfile", "mvpredef"):
        times, pos = p["times"], p["positions"]
        t0 = times[0]
        cur = np.array([np.interp(t0 + tau, times, pos[:, i]) for i in range(3)])
        start = np.array([np.interp(t0, times, pos[:, i]) for i in range(3)])
        return translation_matrix(cur - start), _Carry(zero, 0.0)
    if k == "mvrotfile":
        times, angles = p["times"], p["angles"]
        ang = float(np.interp(times[0] + tau, times, angles) - angles[0])
        return rotation_matrix(p["axisp1"], np.subtract(p["axisp2"], p["axisp1"]), ang), _Carry(zero, 0.0)
    raise ValueError(f"unknown movement type {k}")  # pragma: no cover - validated when read


class ObjectMotion:
    """The pose P(t) of one motion object (``objreal`` or ``obj``), evaluated incrementally."""

    def __init__(self, obj: MotionObject) -> None:
        self.obj = obj
        self.segments = {s.id: s for s in obj.segments}
        self._reset()

    def _reset(self) -> None:
        self._seg = self.segments.get(self.obj.begin_mov) if self.obj.begin_mov is not None else None
        self._seg_start = self.obj.begin_start
        self._base = np.eye(4)  # pose at the start of the current movement
        self._carry = _Carry(np.zeros(3), 0.0)
        self._last_t = -math.inf

    def state_dict(self) -> dict[str, np.ndarray]:
        """The incremental evaluation's position in the chain of movements (a checkpoint)."""
        return {"seg": np.array([-1 if self._seg is None else 0, 0 if self._seg is None else self._seg.id], np.int64),
                "seg_start": np.asarray(float(self._seg_start)), "base": self._base.copy(),
                "carry_vel": np.array(self._carry.vel, float), "carry_omega": np.asarray(float(self._carry.omega)),
                "last_t": np.asarray(float(self._last_t))}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        flag, sid = (int(v) for v in d["seg"])
        if flag >= 0 and sid not in self.segments:
            raise ValueError(f"the checkpoint's motion is at movement {sid}, which this case does not have")
        self._seg = None if flag < 0 else self.segments[sid]
        self._seg_start = float(d["seg_start"])
        self._base = np.array(d["base"], float)
        self._carry = _Carry(np.array(d["carry_vel"], float), float(d["carry_omega"]))
        self._last_t = float(d["last_t"])

    def pose(self, t: float) -> np.ndarray:
        """4×4 transform from the initial positions to the positions at time ``t`` (s)."""
        if t < self._last_t:
            self._reset()
        self._last_t = t
        if self.obj.begin_finish is not None:
            t = min(t, self.obj.begin_finish)
        if self._seg is None or t <= self._seg_start:
            return self._base.copy()
        # advance through finished movements
        while True:
            seg = self._seg
            dur = seg.duration
            if dur < 0 or t < self._seg_start + dur:
                local, _ = _segment_pose(seg, t - self._seg_start, self._carry)
                return local @ self._base
            local, carry = _segment_pose(seg, dur, self._carry)
            self._base = local @ self._base
            self._carry = carry
            self._seg_start += dur
            nxt = self.segments.get(seg.next) if seg.next is not None else None
            if nxt is None:
                self._seg = None
                return self._base.copy()
            self._seg = nxt


class CaseMotion:
    """All moving objects of a case; the solver's motion provider (``transforms(t, dt)``)."""

    def __init__(self, case: Case) -> None:
        self.items: list[tuple[int, list[ObjectMotion]]] = []  # (mk, chain of ancestors + itself)
        for obj in case.motion:
            self._collect(case, obj, [])

    def _collect(self, case: Case, obj: MotionObject, parents: list[ObjectMotion]) -> None:
        chain = parents + [ObjectMotion(obj)]
        if obj.ref is not None:
            self.items.append((case.mkconfig.mk_of_bound(obj.ref), chain))
        for ch in obj.children:
            self._collect(case, ch, chain)

    def _objects(self) -> list[ObjectMotion]:
        """Every ObjectMotion once (chains share their ancestors), in a fixed order."""
        seen: dict[int, ObjectMotion] = {}
        for _, chain in self.items:
            for om in chain:
                seen.setdefault(id(om), om)
        return list(seen.values())

    def state_dict(self) -> dict[str, np.ndarray]:
        """The state of every motion object (a checkpoint)."""
        return {f"{k}/{name}": v for k, om in enumerate(self._objects()) for name, v in om.state_dict().items()}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        objs = self._objects()
        if any(k.split("/", 1)[0] not in {str(i) for i in range(len(objs))} for k in d):
            raise ValueError("the checkpoint has another number of motion objects")
        for k, om in enumerate(objs):
            om.load_state_dict({name[len(f"{k}/"):]: v for name, v in d.items() if name.startswith(f"{k}/")})

    @property
    def mks(self) -> list[int]:
        return [mk for mk, _ in self.items]

    def pose(self, mk: int, t: float) -> np.ndarray:
        for m, chain in self.items:
            if m == mk:
                return self._chain_pose(chain, t)
        raise KeyError(mk)

    @staticmethod
    def _chain_pose(chain: list[ObjectMotion], t: float) -> np.ndarray:
        m = np.eye(4)
        for om in chain:
            m = m @ om.pose(t)
        return m

    def transforms(self, t: float, dt: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """For each moving mk: (array of that mk, matrix from positions at t to positions at t+dt)."""
        out = []
        for mk, chain in self.items:
            p0 = self._chain_pose(chain, t)
            p1 = self._chain_pose(chain, t + dt)
            out.append((np.array([mk], dtype=np.int32), p1 @ np.linalg.inv(p0)))
        return out
