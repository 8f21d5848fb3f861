"""``<special><damping>``: damping zones read from the case XML into frozen definitions, with located errors.

The format is DualSPHysics' ``_FmtXML_Damping.xml`` (class ``JDsDamping``): ``<dampingzone>`` (from a plane
through ``limitmin`` normal to ``limitmax − limitmin``, optionally inside a vertical prism ``<domain zmin zmax>``
with four ``<pointN x y>`` corners), ``<dampingbox>`` (between an inner box ``limitmin`` and an outer box
``limitmax``, each ``<pointini>``/``<pointend>``, on the sides listed by ``<directions>``) and
``<dampingcylinder>`` (radii ``limitmin``/``limitmax`` about the axis ``point1``–``point2``). Each takes
``overlimit`` (m beyond the maximum-reduction limit, default 0), ``redumax`` (default 10) and ``factorxyz``
(default 1, 1, 1). ``active="false"`` on ``<damping>`` or on a zone switches it off, as do ``_``-prefixed tags.

DualSPHysics requires ``<overlimit>``; sphlink takes 0 when it is missing (what the format documents as the
default). The solver side (what the zones do to the velocities) is :mod:`sphlink.sph.damping`.
"""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from sphlink.case.xmlread import XmlReader

__all__ = ["DampingPlane", "DampingBox", "DampingCylinder", "DampingZone", "read_damping", "BOX_DIRECTIONS"]

#: ``<directions>`` names of a box's sides (DualSPHysics' bit order) and ``all``.
BOX_DIRECTIONS = ("top", "bottom", "left", "right", "front", "back")


@dataclass(frozen=True)
class _Common:
    line: int
    overlimit: float  #: [m] the maximum reduction goes on this far beyond the maximum limit
    redumax: float  #: maximum reduction [1/s]: the velocity is scaled by 1 − dt·redumax·f² per step
    factorxyz: tuple[float, float, float]  #: factor on the reduction of each velocity component


@dataclass(frozen=True)
class DampingPlane(_Common):
    """``<dampingzone>``: reduction from 0 at the plane through ``limitmin`` to the maximum at ``limitmax``."""

    limitmin: tuple[float, float, float]
    limitmax: tuple[float, float, float]
    #: ``<domain>``: (zmin, zmax, four (x, y) corners) or None (the whole domain)
    domain: tuple[float, float, tuple[tuple[float, float], ...]] | None = None


@dataclass(frozen=True)
class DampingBox(_Common):
    """``<dampingbox>``: no reduction inside the box ``limitmin``, maximum from the box ``limitmax`` out."""

    directions: frozenset[str]  #: active sides (BOX_DIRECTIONS)
    limitmin: tuple[tuple[float, float, float], tuple[float, float, float]]
    limitmax: tuple[tuple[float, float, float], tuple[float, float, float]]


@dataclass(frozen=True)
class DampingCylinder(_Common):
    """``<dampingcylinder>``: reduction from radius ``limitmin`` to radius ``limitmax`` about ``point1``–``point2``."""

    point1: tuple[float, float, float]
    point2: tuple[float, float, float]
    limitmin: float
    limitmax: float


DampingZone = DampingPlane | DampingBox | DampingCylinder

_COMMON = ("overlimit", "redumax", "factorxyz")
_ALLOWED = {"dampingzone": _COMMON + ("limitmin", "limitmax", "domain"),
            "dampingbox": _COMMON + ("directions", "limitmin", "limitmax"),
            "dampingcylinder": _COMMON + ("point1", "point2", "limitmin", "limitmax")}


def _common(r: XmlReader, el: etree._Element) -> dict:
    over = r.child(el, "overlimit")
    fac = r.child(el, "factorxyz")
    return {"line": el.sourceline, "overlimit": r.value(over, 0.0, nonnegative=True) if over is not None else 0.0,
            "redumax": r.child_value(el, "redumax", 10.0, nonnegative=True),
            "factorxyz": r.vec3(fac, (1.0, 1.0, 1.0)) if fac is not None else (1.0, 1.0, 1.0)}


def _directions(r: XmlReader, el: etree._Element) -> frozenset[str]:
    """DualSPHysics' ``ReadXmlDirections``: names separated by spaces or commas, ``+name`` adds, ``-name`` removes,
    ``all`` all; nothing given: all."""
    d = r.child(el, "directions")
    text = r.text_attr(d, "value", "") if d is not None else ""
    words = text.replace(",", " ").lower().split()
    if not words:
        return frozenset(BOX_DIRECTIONS)
    out: set[str] = set()
    for w in words:
        add = not w.startswith("-")
        name = w.lstrip("+-")
        if name != "all" and name not in BOX_DIRECTIONS:
            raise r.error(d, f"directions: {w!r} is not one of all, {', '.join(BOX_DIRECTIONS)} (with + or -)")
        names = set(BOX_DIRECTIONS) if name == "all" else {name}
        out = out | names if add else out - names
    if not out:
        raise r.error(d, f"directions=\"{text}\" leaves no side active")
    return frozenset(out)


def _box_limit(r: XmlReader, el: etree._Element, tag: str) -> tuple[tuple[float, float, float], ...]:
    lim = r.child(el, tag, required=True)
    a = r.vec3(r.child(lim, "pointini", required=True))
    b = r.vec3(r.child(lim, "pointend", required=True))
    if not all(x <= y for x, y in zip(a, b, strict=True)):
        raise r.error(lim, f"<pointini> {a} must not exceed <pointend> {b} on any axis")
    return a, b


def _zone(r: XmlReader, el: etree._Element) -> DampingZone:
    tag = str(el.tag)
    list(r.children(el, allowed=_ALLOWED[tag]))  # unknown elements are errors
    kw = _common(r, el)
    if tag == "dampingzone":
        lo = r.child_vec3(el, "limitmin")
        hi = r.child_vec3(el, "limitmax")
        if lo == hi:
            raise r.error(r.child(el, "limitmax"), "limitmax must differ from limitmin (they give the zone's "
                                                   "direction and length)")
        dom = r.child(el, "domain")
        domain = None
        if dom is not None:
            list(r.children(dom, allowed=("point1", "point2", "point3", "point4")))
            zmin, zmax = r.number(dom, "zmin"), r.number(dom, "zmax")
            if not zmin <= zmax:
                raise r.error(dom, f"zmin={zmin:g} is above zmax={zmax:g}")
            pts = tuple((r.number(p, "x"), r.number(p, "y"))
                        for p in (r.child(dom, f"point{k}", required=True) for k in range(1, 5)))
            domain = (zmin, zmax, pts)
        return DampingPlane(**kw, limitmin=lo, limitmax=hi, domain=domain)
    if tag == "dampingbox":
        lo, hi = _box_limit(r, el, "limitmin"), _box_limit(r, el, "limitmax")
        if not (all(m <= n for m, n in zip(hi[0], lo[0], strict=True))
                and all(m <= n for m, n in zip(lo[1], hi[1], strict=True))):
            raise r.error(el, f"the limitmin box {lo} is not inside the limitmax box {hi}")
        return DampingBox(**kw, directions=_directions(r, el), limitmin=lo, limitmax=hi)
    p1, p2 = r.child_vec3(el, "point1"), r.child_vec3(el, "point2")
    if p1 == p2:
        raise r.error(r.child(el, "point2"), "point1 and point2 must differ (they give the cylinder's axis)")
    rmin = r.number(r.child(el, "limitmin", required=True), "radius", nonnegative=True)
    el_max = r.child(el, "limitmax", required=True)
    rmax = r.number(el_max, "radius", nonnegative=True)
    if rmin > rmax:
        raise r.error(el_max, f"radius {rmax:g} is smaller than limitmin's {rmin:g}")
    return DampingCylinder(**kw, point1=p1, point2=p2, limitmin=rmin, limitmax=rmax)


def read_damping(r: XmlReader, el: etree._Element) -> tuple[DampingZone, ...]:
    """The active zones of a ``<damping>`` element, in document order."""
    return tuple(_zone(r, ch) for ch in r.children(el, allowed=tuple(_ALLOWED)))
