"""The engine-neutral, immutable description of the mechanical system of a case.

Bodies come from the case's floating (and, for later engines, fixed/moving) mk blocks with the mass
properties GenCase computes; links and contact settings are filled by later versions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sphlink.case.model import Case, VelocitySeries
from sphlink.case.particles import FLOATING, ParticleSet

__all__ = ["Body", "MultibodySystem", "series_value"]


def series_value(series: VelocitySeries | None, t: float) -> np.ndarray | None:
    """Linear interpolation of a (time, xyz) series at ``t`` (clamped at the ends); NaN = free."""
    if series is None:
        return None
    times = np.asarray(series.times, float)
    vals = np.asarray(series.values, float)
    out = np.empty(3)
    for i in range(3):
        col = vals[:, i]
        if np.isnan(col).all():
            out[i] = np.nan
            continue
        ok = ~np.isnan(col)
        out[i] = np.interp(t, times[ok], col[ok])
        # a component marked 'none' at the interval around t stays free
        k = int(np.searchsorted(times, t, side="right")) - 1
        if 0 <= k < len(times) and np.isnan(col[k]):
            out[i] = np.nan
    return out


@dataclass(frozen=True)
class Body:
    """One rigid body.  Vectors in the world frame at t = 0; SI units."""

    name: str
    mkbound: int
    mk: int
    kind: str  # "floating", "fixed" or "moving"
    mass: float  # kg
    center: np.ndarray  # (3,) m, centre of mass
    inertia: np.ndarray  # (3,3) kg m2 about the centre, world axes at t = 0
    translation_dof: np.ndarray  # (3,) bool: free world axes of translation
    rotation_dof: np.ndarray  # (3,) bool: free world axes of rotation
    linearvelini: np.ndarray  # (3,) m/s
    angularvelini: np.ndarray  # (3,) rad/s
    linearvel: VelocitySeries | None = None  # imposed velocity series (NaN component = free)
    angularvel: VelocitySeries | None = None
    linearforce: VelocitySeries | None = None  # external force series [N]
    angularforce: VelocitySeries | None = None  # external torque series [N m]
    material: dict[str, Any] | None = None
    geometry: Any = None  # collision geometry, for later engines


@dataclass(frozen=True)
class MultibodySystem:
    """Bodies, links and contact settings; ``is2d`` restricts motion to x–z and rotation to y."""

    bodies: tuple[Body, ...]
    gravity: np.ndarray
    is2d: bool = False
    ftpause: float = 0.0
    links: tuple[Any, ...] = ()
    contacts: Any = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def floating(self) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if b.kind == "floating")

    @classmethod
    def from_case(cls, case: Case, particles: ParticleSet) -> MultibodySystem:
        """The floating bodies of a case (one per floating mk block), with GenCase's mass properties."""
        bodies = []
        for fb in particles.floatings:
            tdof = np.asarray(fb.translation_dof, float) != 0
            rdof = np.asarray(fb.rotation_dof, float) != 0
            if case.is2d:
                tdof = tdof & np.array([True, False, True])
                rdof = rdof & np.array([False, True, False])
            mat = case.properties.resolve(fb.property) if fb.property else None
            bodies.append(Body(
                name=f"floating_mkbound{fb.mkbound}", mkbound=fb.mkbound, mk=fb.mk, kind="floating",
                mass=fb.massbody, center=np.array(fb.center, float), inertia=np.array(fb.inertia, float),
                translation_dof=tdof, rotation_dof=rdof,
                linearvelini=np.asarray(fb.linearvelini, float) * tdof,
                angularvelini=np.asarray(fb.angularvelini, float) * rdof,
                linearvel=fb.linearvel, angularvel=fb.angularvel, linearforce=fb.linearforce,
                angularforce=fb.angularforce, material=mat))
        assert all(particles.block(b.mk).ptype == FLOATING for b in bodies)
        return cls(bodies=tuple(bodies), gravity=np.asarray(particles.constants.gravity, float), is2d=case.is2d,
                   ftpause=float(case.parameters["FtPause"]))
