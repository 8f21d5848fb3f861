"""The engine-neutral, immutable description of the mechanical system of a case.

Bodies come from the case's floating (and fixed) mk blocks with the mass properties GenCase computes;
links (:class:`Link`) from the ``<chrono>`` block.  All points and vectors are in the world frame at t = 0,
SI units.  Engines read this and nothing else of the case.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sphlink.case.model import Case, VelocitySeries
from sphlink.case.particles import FLOATING, ParticleSet

__all__ = ["Body", "Link", "LINK_KINDS", "MultibodySystem", "ScalarSeries", "series_value"]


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
class ScalarSeries:
    """A coefficient that may vary in time: linear interpolation of ``(times, values)``, clamped at the ends;
    two equal times make a step (the later value holds from that time on).  One value = a constant."""

    times: tuple[float, ...]
    values: tuple[float, ...]

    @classmethod
    def constant(cls, value: float) -> ScalarSeries:
        return cls((0.0,), (float(value),))

    @property
    def variable(self) -> bool:
        return len(self.values) > 1

    def at(self, t: float) -> float:
        """Value at time ``t`` [s]."""
        if len(self.values) == 1:
            return self.values[0]
        times = np.asarray(self.times, float)
        k = int(np.searchsorted(times, t, side="right"))  # first entry after t: steps take the later value
        if k == 0:
            return self.values[0]
        if k >= len(times):
            return self.values[-1]
        t0, t1 = times[k - 1], times[k]
        v0, v1 = self.values[k - 1], self.values[k]
        return float(v0 if t1 <= t0 else v0 + (v1 - v0) * (t - t0) / (t1 - t0))


#: Link kinds (DualSPHysics' ``link_*`` element names without the prefix).
LINK_KINDS = ("hinge", "spheric", "pointline", "linearspring", "coulombdamping", "pulley")


@dataclass(frozen=True)
class Link:
    """One mechanical link between body ``body1`` and body ``body2`` (indices into ``system.bodies``; ``None`` =
    the ground).  World frame at t = 0.

    - ``hinge``: rotation about ``axis`` through ``point``; torsional ``stiffness`` [N·m/rad], ``damping``
      [N·m·s/rad] on the relative angle.
    - ``spheric``: ball joint at ``point``; the same torsional law on the relative rotation.
    - ``pointline``: ``point`` of body1 slides along the line through it along ``axis`` (fixed to body2) and
      rotates freely; with ``axis2`` (rotvector) it rotates only about ``axis2`` through ``point``; with
      ``axis3`` (rotvector2) too it does not rotate.  Torsional law on the free rotation.
    - ``linearspring``: spring–damper between ``point`` (on body1) and ``point2`` (on body2),
      ``F = −k (L − L0) − c dL/dt`` along the line, ``rest_length`` L0 [m].
    - ``coulombdamping``: dry friction of magnitude ``coulomb_force`` [N] opposing dL/dt between the two points.
    - ``pulley``: belt between body1 and body2: ``radius1·ω1 = radius2·ω2`` about ``axis``; body2 turns about
      ``axis`` through ``point`` (a hinge to the ground), body1 must be hinged (about a parallel axis).
    """

    kind: str
    name: str
    body1: int
    body2: int | None = None
    point: np.ndarray | None = None
    point2: np.ndarray | None = None
    axis: np.ndarray | None = None
    axis2: np.ndarray | None = None
    axis3: np.ndarray | None = None
    stiffness: ScalarSeries | None = None
    damping: ScalarSeries | None = None
    rest_length: float = 0.0
    coulomb_force: float = 0.0
    radius1: float = 0.0
    radius2: float = 0.0
    savevtk: Any = None  # spring drawing options, passed through to the outputs

    def __post_init__(self) -> None:
        if self.kind not in LINK_KINDS:
            raise ValueError(f"link kind {self.kind!r} is not one of {', '.join(LINK_KINDS)}")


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
    force_scale: VelocitySeries | None = None  # <scaleforce>: factors on the total linear force (x, y, z)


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

    def floating_index(self, body: int) -> int:
        """Index in :attr:`floating` (and in the engine's state arrays) of ``bodies[body]``; -1 if not floating."""
        k = -1
        for i, b in enumerate(self.bodies):
            if b.kind == "floating":
                k += 1
                if i == body:
                    return k
        return -1

    @classmethod
    def from_case(cls, case: Case, particles: ParticleSet, restitution: str = "exact") -> MultibodySystem:
        """The floating bodies of a case (one per floating mk block), with GenCase's mass properties.

        ``restitution``: how the collisions realise e (:data:`sphlink.multibody.contacts.RESTITUTION_RULES`).
        """
        chrono = getattr(case, "chrono", None)
        bodies = []
        for fb in particles.floatings:
            tdof = np.asarray(fb.translation_dof, float) != 0
            rdof = np.asarray(fb.rotation_dof, float) != 0
            if case.is2d:
                tdof = tdof & np.array([True, False, True])
                rdof = rdof & np.array([False, True, False])
            mat = case.properties.resolve(fb.property) if fb.property else None
            cb = chrono.body_for_mkbound(fb.mkbound) if chrono is not None else None
            bodies.append(Body(
                name=cb.name if cb is not None else f"floating_mkbound{fb.mkbound}", mkbound=fb.mkbound, mk=fb.mk,
                kind="floating",
                mass=fb.massbody, center=np.array(fb.center, float), inertia=np.array(fb.inertia, float),
                translation_dof=tdof, rotation_dof=rdof,
                linearvelini=np.asarray(fb.linearvelini, float) * tdof,
                angularvelini=np.asarray(fb.angularvelini, float) * rdof,
                linearvel=fb.linearvel, angularvel=fb.angularvel, linearforce=fb.linearforce,
                angularforce=fb.angularforce, material=mat,
                force_scale=_force_scale(chrono, fb.mkbound)))
        assert all(particles.block(b.mk).ptype == FLOATING for b in bodies)
        links: tuple[Link, ...] = ()
        extra: dict[str, Any] = {}
        contacts = None
        if chrono is not None:
            bodies.extend(_fixed_bodies(chrono, particles))
            links = _links(chrono, bodies)
            extra["chrono"] = chrono
            if chrono.use_collision:
                contacts, bodies = _collisions(case, chrono, particles, bodies, restitution)
        return cls(bodies=tuple(bodies), gravity=np.asarray(particles.constants.gravity, float), is2d=case.is2d,
                   ftpause=float(case.parameters["FtPause"]), links=links, contacts=contacts, extra=extra)


def _collisions(case: Case, chrono: Any, particles: ParticleSet, bodies: list[Body],
                restitution: str = "exact") -> tuple[Any, list[Body]]:
    """Contact settings and the collision geometry of every body with a ``modelfile`` (spec §2.3–2.4)."""
    import dataclasses

    from sphlink.errors import CaseError
    from sphlink.multibody.contacts import ContactSettings
    from sphlink.multibody.geometry import (
        BodyGeometry,
        GeometryError,
        mesh_is_closed,
        mesh_pieces,
        pieces_from_drawn,
        read_model_file,
    )

    col = chrono.collision
    if col.contactmethod not in (0, 1):
        raise CaseError(f"contactmethod={col.contactmethod}: only 0 (NSC) or 1 (SMC)", file=case.path,
                        line=chrono.line, element="collision")
    dp = float(case.definition.dp)
    settings = ContactSettings(method=col.method_name, distancedp=float(col.distancedp), dp=dp,
                               restitution=restitution)
    r = settings.thickness
    shapes = particles.shapes
    out = []
    for b in bodies:
        cb = chrono.body_for_mkbound(b.mkbound)
        if cb is None or not cb.modelfile:
            out.append(b)
            continue
        where = {"file": case.path, "line": cb.line, "element": f"body{cb.kind}"}
        low = cb.modelfile.lower()
        try:
            if low.endswith((".obj", ".stl")):
                path = Path(case.path).parent / cb.modelfile
                v, t = read_model_file(path)
                pieces, how = mesh_pieces(v, t, r, dp, mesh_is_closed(t), cb.modelnormal)
                notes = [f"{cb.modelfile}: {how}"]
            else:  # AutoActual, AutoDp, *.vtk: the shapes GenCase drew for this mk
                drawn = [ds.shape for ds in shapes if ds.mk == b.mk and ds.count > 0]
                if not drawn:
                    raise GeometryError(f"No geometry available for Model={cb.modelfile} and Mk={b.mk} "
                                        f"(mkbound={b.mkbound}): no shape was drawn with this mk")
                pieces, notes = pieces_from_drawn(drawn, r, dp, cb.modelnormal,
                                                  grow=0.5 * dp if low == "autodp" else 0.0)
        except GeometryError as exc:
            raise CaseError(f"body '{cb.name}': {exc}", **where) from None
        mat = b.material
        if mat is None:
            blk = particles.block(b.mk)
            prop = (blk.prop if blk is not None else None) or case.properties.for_mkbound(b.mkbound)
            mat = case.properties.resolve(prop) if prop else None
        geom = BodyGeometry(tuple(pieces), r, bool(cb.imposefric), cb.modelfile, tuple(notes))
        out.append(dataclasses.replace(b, geometry=geom, material=mat))
    return settings, out


def _force_scale(chrono: Any, mkbound: int) -> VelocitySeries | None:
    if chrono is None:
        return None
    for sf in chrono.scaleforce:
        if sf.mkbound == mkbound:
            if sf.factors is not None:
                return VelocitySeries(times=(0.0,), values=(tuple(float(v) for v in sf.factors),))
            times, values = sf.series
            return VelocitySeries(times=tuple(times), values=tuple(tuple(v) for v in values))
    return None


def _fixed_bodies(chrono: Any, particles: ParticleSet) -> list[Body]:
    """``<bodyfixed>`` bodies: anchors for links (frame at the centroid of their particles)."""
    out = []
    for cb in chrono.bodies:
        if cb.kind == "floating":
            continue
        blocks = [b for b in particles.blocks if b.mktype == cb.mkbound and b.ptype != FLOATING and b.ptype != 3]
        pts = np.concatenate([particles.pos[b.begin:b.begin + b.count] for b in blocks]) if blocks else np.zeros((1, 3))
        out.append(Body(name=cb.name, mkbound=cb.mkbound, mk=blocks[0].mk if blocks else -1, kind=cb.kind,
                        mass=float(cb.massbody or 0.0), center=pts.mean(axis=0), inertia=np.zeros((3, 3)),
                        translation_dof=np.zeros(3, bool), rotation_dof=np.zeros(3, bool),
                        linearvelini=np.zeros(3), angularvelini=np.zeros(3)))
    return out


def _series(c: Any) -> ScalarSeries | None:
    if c is None:
        return None
    if c.value is not None:
        return ScalarSeries.constant(c.value)
    return ScalarSeries(tuple(float(t) for t in c.times), tuple(float(v) for v in c.values))


def _vec(v: Any) -> np.ndarray | None:
    return None if v is None else np.asarray(v, float)


def _links(chrono: Any, bodies: list[Body]) -> tuple[Link, ...]:
    index = {b.name: i for i, b in enumerate(bodies)}
    out = []
    for lk in chrono.links:
        b1 = index[lk.body1]
        b2 = index[lk.body2] if lk.body2 is not None else None
        spring = lk.kind in ("linearspring", "coulombdamping")
        out.append(Link(
            kind=lk.kind, name=lk.name, body1=b1, body2=b2,
            point=_vec(lk.point_fb1 if spring else lk.rotpoint), point2=_vec(lk.point_fb2),
            axis=_vec(lk.slidingvector if lk.kind == "pointline" else lk.rotvector),
            axis2=_vec(lk.rotvector if lk.kind == "pointline" else None),
            axis3=_vec(lk.rotvector2 if lk.kind == "pointline" else None),
            stiffness=_series(lk.stiffness), damping=_series(lk.damping),
            rest_length=float(lk.rest_length or 0.0), coulomb_force=float(lk.coulomb_force or 0.0),
            radius1=float(lk.radius or 0.0), radius2=float(lk.radius2 or 0.0), savevtk=lk.savevtk))
    return tuple(out)
