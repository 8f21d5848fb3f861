"""The "Chrono Objects configuration:" console block of DualSPHysics (spec §5.5), for sphlink's engine.

The labels and their dot padding are DualSPHysics' own, so that logs can be compared line by line;
the library lines (``DSPHChronoLib vX``, ``Chrono version``) name sphlink's multibody engine instead.
Numbers use ``%g`` and vectors ``(x,y,z)`` like DualSPHysics' ``fun::Double3gStr``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from sphlink.case.chrono import ChronoBodyDef, ChronoDef, LinkDef

if TYPE_CHECKING:
    from sphlink.case.model import Case
    from sphlink.case.particles import ParticleSet

__all__ = ["BodyInfo", "chrono_configuration_block", "bodies_info_from", "DSPH_COUPLED_VERSION"]

DSPH_COUPLED_VERSION = "v5.4.322"  # the DualSPHysics coupling whose behaviour and formats are followed


@dataclass(frozen=True)
class BodyInfo:
    """What the block prints for a body: mass [kg], centre [m], inertia [kg·m²] (3x3) of a floating.

    The optional fields add DualSPHysics' conditional lines: DOF restrictions, initial velocities
    [m/s, rad/s] and the contact material (only for bodies that collide).
    """

    mass: float | None = None
    center: Sequence[float] | None = None
    inertia: Sequence[Sequence[float]] | None = None
    translation_dof: Sequence[float] = (1.0, 1.0, 1.0)
    rotation_dof: Sequence[float] = (1.0, 1.0, 1.0)
    linearvelini: Sequence[float] = (0.0, 0.0, 0.0)
    angularvelini: Sequence[float] = (0.0, 0.0, 0.0)
    kfric: float | None = None
    restitution: float | None = None
    young_modulus: float | None = None
    poisson_ratio: float | None = None


def _g(v: float) -> str:
    return f"{float(v):g}"


def _v3(v: Sequence[float]) -> str:
    return "(" + ",".join(_g(x) for x in v) + ")"


def _label(text: str, width: int) -> str:
    return text.ljust(width, ".")


def _as_info(raw: Any) -> BodyInfo:
    if isinstance(raw, BodyInfo):
        return raw
    mass, center, inertia = raw
    return BodyInfo(float(mass), tuple(center), tuple(tuple(row) for row in inertia))


def chrono_configuration_block(chrono: ChronoDef, bodies_info: Mapping[str, Any], engine_name: str,
                               engine_version: str, *, data_dir: str | None = None, solver: str | None = None,
                               time_stepper: str | None = None, collision_shapes: int | None = None) -> str:
    """The console block of spec §5.5 for ``chrono``.

    ``bodies_info`` maps a floating body's name to a :class:`BodyInfo` or a tuple ``(mass, center,
    inertia 3x3)``; a floating missing from it is printed without mass data.  ``data_dir``, ``solver``,
    ``time_stepper`` and ``collision_shapes`` add the lines DualSPHysics prints when they are known.
    """
    coll = chrono.collision
    use_coll = chrono.use_collision
    threads = chrono.ompthreads if chrono.ompthreads > 0 else (os.cpu_count() or 1)
    out = ["Chrono Objects configuration:",
           f"{engine_name} {engine_version}",
           "===================================",
           f"  {_label(f'{engine_name} version', 21)}: {engine_version}",
           f"  {_label('DSPH coupled version', 21)}: {DSPH_COUPLED_VERSION}"]
    if data_dir is not None:
        out.append(f"  {_label('Data directory', 21)}: [{data_dir}]")
    if solver is not None:
        out.append(f"  {_label('Solver', 21)}: {solver}")
    if time_stepper is not None:
        out.append(f"  {_label('Time Stepper', 21)}: {time_stepper}")
    out.append(f"  {_label('Collisions', 21)}: {'True' if use_coll else 'False'}")
    if use_coll and coll is not None:
        out.append(f"    {_label('Collision dp', 16)}: {_g(coll.distancedp)}")
        out.append(f"    {_label('Contact Method', 16)}: {coll.method_name}")
        if collision_shapes is not None:
            out.append(f"    {_label('Collision shapes', 16)}: {collision_shapes}")
    out.append(f"  {_label('Execution mode', 18)}: {'Multi Core' if threads > 1 else 'Single Core'}")
    out.append(f"  {_label('OpenMP Threads', 18)}: {threads}")
    out.append(f"  {_label('Bodies', 18)}: {len(chrono.bodies)}")
    out.append(f"  {_label('Links', 18)}: {len(chrono.links)}")
    for body in chrono.bodies:
        out.extend(_body_lines(chrono, body, bodies_info.get(body.name)))
    idb = {b.name: b.idb for b in chrono.bodies}
    for link in chrono.links:
        out.extend(_link_lines(link, idb))
    return "\n".join(out)


def _body_lines(chrono: ChronoDef, body: ChronoBodyDef, raw: Any) -> list[str]:
    out = [f'  Body_{body.idb:04d} "{body.name}" -  type: {body.kind.capitalize()}',
           f"    {_label('MkBound', 13)}: {body.mkbound}"]
    info = _as_info(raw) if raw is not None else None
    if body.kind == "moving" and body.massbody is not None:
        out.append(f"    {_label('Mass', 13)}: {_g(body.massbody)}")
    elif body.kind == "floating" and info is not None and info.mass is not None:
        assert info.center is not None and info.inertia is not None
        inn = info.inertia
        out.append(f"    {_label('Mass', 13)}: {_g(info.mass)}")
        out.append(f"    {_label('Center', 13)}: {_v3(info.center)}")
        out.append(f"    {_label('Inertia', 13)}: {_v3((inn[0][0], inn[1][1], inn[2][2]))} (xx,yy,zz)")
        out.append(f"    {_label('Inertia', 13)}: {_v3((inn[0][1], inn[1][2], inn[0][2]))} (xy,yz,xz)")
        if any(float(v) != 1.0 for v in (*info.translation_dof, *info.rotation_dof)):
            out.append(f"    {_label('MotionFree', 13)}: Translation:{_v3(info.translation_dof)} "
                       f"Rotation:{_v3(info.rotation_dof)}")
        if any(float(v) != 0.0 for v in (*info.linearvelini, *info.angularvelini)):
            out.append(f"    {_label('LinearVel0', 11)}: {_v3(info.linearvelini)} [m/s]   "
                       f"{_label('AngularVel0', 11)}: {_v3(info.angularvelini)} [rad/s]")
    if chrono.use_collision and body.modelfile is not None:
        if info is not None and info.kfric is not None:
            out.append(f"    {_label('Kfric', 13)}: {_g(info.kfric)}{' (Impose)' if body.imposefric else ''}")
        if info is not None and info.restitution is not None:
            out.append(f"    {_label('Restitution', 13)}: {_g(info.restitution)}")
        if chrono.collision is not None and chrono.collision.contactmethod == 1 and info is not None \
                and info.young_modulus is not None and info.poisson_ratio is not None:
            out.append(f"    {_label('Young_Modulus', 13)}: {_g(info.young_modulus)}  "
                       f"Poisson Ratio: {_g(info.poisson_ratio)}")
        out.append(f"    {_label('ModelFile', 13)}: {body.obj_name}")
        out.append(f"    {_label('ModelNormal', 13)}: "
                   f"{ {'original': 'Original', 'invert': 'Invert', 'twoface': 'TwoFace'}[body.modelnormal] }")
    sf = chrono.scaleforce_for(body.mkbound)
    if sf is not None:
        text = "Yes (Variable)" if sf.factors is None else _v3(sf.factors)
        out.append(f"    {_label('Scale Force', 13)}: {text}")
    if body.values:
        out.extend(_values_lines(body.values))
    links = chrono.links_of(body.name)
    if links:
        out.append(f"    {_label('Links', 11)}: {len(links)}")
        out.extend(f"      {lk.name}" for lk in links)
    return out


def _values_lines(values: Sequence[tuple[str, str, str]]) -> list[str]:
    out = [f"    {_label('Values', 9)}: {len(values)}"]
    width = max(len(f"{n} <{t}>") for n, t, _ in values) + 3
    out.extend(f"      {_label(f'{n} <{t}>', width)}: {v}" for n, t, v in values)
    return out


def _coef(c: Any) -> str:
    return "Variable" if c.variable else _g(c.value)


def _link_lines(link: LinkDef, idb: Mapping[str, int]) -> list[str]:
    out = [f'  Link "{link.name}" -  type: {link.type_name}']

    def add(label: str, text: str) -> None:
        out.append(f"    {_label(label, 14)}: {text}")

    if link.kind in ("hinge", "spheric", "pulley") or link.kind == "pointline":
        assert link.rotpoint is not None
        add("Rotation point", _v3(link.rotpoint))
    if link.kind in ("hinge", "pulley"):
        assert link.rotvector is not None
        add("Rotation axis", _v3(link.rotvector))
    if link.kind == "pointline":
        assert link.slidingvector is not None
        add("Sliding vector", _v3(link.slidingvector))
        if link.rotvector is not None:
            add("Rotation axis", _v3(link.rotvector))
        if link.rotvector2 is not None:
            add("Rotation axis2", _v3(link.rotvector2))
    if link.is_spring:
        assert link.point_fb1 is not None and link.point_fb2 is not None and link.rest_length is not None
        add("Point Body 1", _v3(link.point_fb1))
        add("Point Body 2", _v3(link.point_fb2))
        add("Rest length", _g(link.rest_length))
    if link.kind == "coulombdamping":
        assert link.coulomb_force is not None
        add("CoulombDamping", _g(link.coulomb_force))
    if link.kind == "pulley":
        assert link.radius is not None and link.radius2 is not None
        add("Radius body1", _g(link.radius))
        add("Radius body2", _g(link.radius2))
    if link.stiffness is not None and link.damping is not None:
        add("Stiffness", _coef(link.stiffness))
        add("Damping", _coef(link.damping))
    add("Bodies", str(len(link.bodies)))
    out.extend(f'      Body_{idb[name]:04d} "{name}"' for name in link.bodies)
    return out


def bodies_info_from(case: Case, particles: ParticleSet) -> dict[str, BodyInfo]:
    """:class:`BodyInfo` of every Chrono floating body, from the generated particles and materials."""
    chrono = case.chrono
    if chrono is None:
        return {}
    by_mk = {fb.mkbound: fb for fb in particles.floatings}
    props = {b.mktype: b.prop for b in particles.blocks if b.ptype != 3}
    out: dict[str, BodyInfo] = {}
    for body in chrono.bodies:
        mat: dict[str, Any] = {}
        prop = props.get(body.mkbound)
        if prop:
            try:
                mat = case.properties.resolve(prop)
            except KeyError:
                mat = {}
        fb = by_mk.get(body.mkbound)
        if body.kind != "floating" or fb is None:
            if mat:
                out[body.name] = BodyInfo(**_mat(mat))
            continue
        out[body.name] = BodyInfo(fb.massbody, tuple(float(x) for x in fb.center),
                                  tuple(tuple(float(x) for x in row) for row in fb.inertia),
                                  fb.translation_dof, fb.rotation_dof, fb.linearvelini, fb.angularvelini, **_mat(mat))
    return out


def _mat(values: Mapping[str, Any]) -> dict[str, float | None]:
    def num(key: str) -> float | None:
        v = values.get(key)
        return float(v) if isinstance(v, (int, float)) else None

    return {"kfric": num("Kfric"), "restitution": num("Restitution_Coefficient"),
            "young_modulus": num("Young_Modulus"), "poisson_ratio": num("PoissonRatio")}
