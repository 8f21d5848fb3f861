"""``<execution><special><chrono>``: multibody bodies, links, collisions and force scaling.

The whole block is read into validated, immutable dataclasses (:class:`ChronoDef`) with every rule
and message of DualSPHysics v5.4's ``JChronoObjects`` reader (``../shared/spec/coupling.md`` §1):

* direct children are name-checked strictly: an unknown element or a repeated singleton is an
  error, ``_name`` elements are ignored, ``active="false"`` switches an element off;
  ``configfea gravity timestepper nodes feafloating link_pointframe`` are accepted and ignored;
* bodies are read first (all types, XML order; one body per mkbound value, named ``id+mk`` when the
  range lists several values), then ``<scaleforce>``, then the links (XML order);
* every problem is a :class:`~sphlink.errors.CaseError` located ``FILE:LINE: <element>: message``.

Where DualSPHysics only fails later (a missing ``<stiffness>``/``<damping>`` gives "There are not
times." at the first step; a spring or Coulomb damper without a second body fails in the scheme
writer) the error is raised here, at read time, and says so.  Where DualSPHysics has a quirk
(§7/§8 of the spec) the data needed for the physically correct behaviour is kept instead: hinge,
pulley and pointline vectors are stored as given, each ``<scaleforce><body>`` keeps its own series.

Units: lengths [m], times [s], masses [kg]; linear spring stiffness [N/m] and damping [N·s/m];
torsional (hinge, spheric, pointline) stiffness [N·m/rad] and damping [N·m·s/rad]; Coulomb force [N].

Checks that need the generated particles (body types against particle blocks, floating data...)
are in :func:`check_chrono_against_particles`.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from lxml import etree

from sphlink.case.ranges import parse_range_list
from sphlink.case.xmlread import XmlReader
from sphlink.errors import CaseError

if TYPE_CHECKING:
    from sphlink.case.model import Case
    from sphlink.case.particles import ParticleSet

__all__ = [
    "Coefficient", "CollisionDef", "ChronoBodyDef", "SpringVtkDef", "LinkDef", "ScaleForceDef", "ChronoDef",
    "read_chrono", "check_chrono_against_particles", "chrono_body_mks", "BODY_TAGS", "LINK_TAGS", "SINGLETON_TAGS",
]

Vec3 = tuple[float, float, float]
BodyKind = Literal["floating", "fixed", "moving"]
LinkKind = Literal["hinge", "spheric", "pointline", "linearspring", "coulombdamping", "pulley"]
ModelNormal = Literal["original", "invert", "twoface"]
ValueEntry = tuple[str, str, str]  # (name, type, value as text)

SINGLETON_TAGS = ("configfea", "savedata", "schemescale", "gravity", "timestepper", "scaleforce", "ompthreads",
                  "collision", "nodes")
BODY_TAGS = ("bodyfixed", "bodyfloating", "bodymoving", "feafloating")
LINK_TAGS = ("link_hinge", "link_spheric", "link_pointline", "link_linearspring", "link_coulombdamping",
             "link_pulley", "link_pointframe")
_IGNORED = ("configfea", "gravity", "timestepper", "nodes")
_COLLISION_TAGS = ("distancedp", "contactmethod", "feacollision")
_VALUE_TAGS = ("vstr", "vint", "vuint", "vreal")
_VALUE_TYPES = {"vstr": "str", "vint": "int", "vuint": "uint", "vreal": "double"}


# =========================================================================== time series
def _interp(times: tuple[float, ...], t: float) -> tuple[int, int, float]:
    """Indices ``(i, j)`` and weight ``w`` so that ``f(t) = (1-w)·f[i] + w·f[j]``.

    Linear interpolation clamped at both ends; with two equal times the later entry wins from that
    time on (a step change), because ``i`` is the last entry whose time is ``<= t``.
    """
    n = len(times)
    k = bisect.bisect_right(times, t)
    if k == 0:
        return 0, 0, 0.0
    if k == n:
        return n - 1, n - 1, 0.0
    t0, t1 = times[k - 1], times[k]
    return k - 1, k, (t - t0) / (t1 - t0)


@dataclass(frozen=True)
class Coefficient:
    """A link stiffness or damping: a constant ``value`` or a time series ``(times, values)``.

    Exactly one form is set: ``value`` (with empty series) or ``value=None`` with at least one
    ``(time, value)`` pair, times non-decreasing [s].
    """

    value: float | None
    times: tuple[float, ...] = ()
    values: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.value is not None:
            if self.times or self.values:
                raise ValueError("a constant coefficient has no time series")
            return
        if not self.times or len(self.times) != len(self.values):
            raise ValueError("a variable coefficient needs as many values as times (at least one)")
        if any(b < a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("the times of a variable coefficient must be non-decreasing")

    @property
    def variable(self) -> bool:
        """True for a time series (printed as ``Variable`` by DualSPHysics)."""
        return self.value is None

    def at(self, t: float) -> float:
        """The coefficient at time ``t`` [s] (linear in time, clamped, later entry wins at a step)."""
        if self.value is not None:
            return self.value
        i, j, w = _interp(self.times, t)
        return self.values[i] if w == 0.0 else (1.0 - w) * self.values[i] + w * self.values[j]


@dataclass(frozen=True)
class CollisionDef:
    """``<collision>``: Chrono contacts on/off, mesh thickness ``distancedp·dp``, 0 = NSC / 1 = SMC."""

    activate: bool
    distancedp: float = 0.5
    contactmethod: int = 0

    @property
    def method_name(self) -> str:
        return "SMC" if self.contactmethod == 1 else "NSC"


@dataclass(frozen=True)
class ChronoBodyDef:
    """One multibody body (one mkbound value of a ``<bodyfloating|bodyfixed|bodymoving>``).

    ``id`` is the XML base id, ``name`` the body name links refer to (``id`` or ``id+mkbound``).
    ``massbody`` [kg] is given only for moving bodies (floatings take it from ``<floatings>``).
    ``modelfile`` has ``[CaseName]`` substituted; it is only used when collisions are active.
    ``values`` are the free ``<values>`` entries ``(name, type, text)``, display only.
    """

    kind: BodyKind
    id: str
    name: str
    mkbound: int
    massbody: float | None = None
    modelfile: str | None = None
    modelnormal: ModelNormal = "original"
    imposefric: bool = False
    values: tuple[ValueEntry, ...] = ()
    line: int | None = None
    idb: int = 0

    @property
    def obj_name(self) -> str:
        """File name of its collision mesh in ``chrono_objs/`` (``<id>_mkb%04u.obj``)."""
        return f"{self.id}_mkb{self.mkbound:04d}.obj"


@dataclass(frozen=True)
class SpringVtkDef:
    """``<savevtk>`` of a spring: ``nside`` >1 helix, 1 line, <=0 not drawn; radius and turn length in ds."""

    nside: int = 16
    radius: float = 3.0
    length: float = 1.0


@dataclass(frozen=True)
class LinkDef:
    """One ``<link_*>`` (points and vectors in the global frame at t = 0, [m]).

    ``body2`` is None for a link to the ground.  Which fields are set depends on ``kind``
    (spec §1.6 / §3): hinge ``rotpoint rotvector stiffness damping``; spheric ``rotpoint stiffness
    damping``; pointline ``slidingvector rotpoint [rotvector [rotvector2]] stiffness damping`` (zero
    vectors are stored as None); linearspring ``point_fb1 point_fb2 stiffness damping rest_length
    [savevtk]``; coulombdamping ``point_fb1 point_fb2 rest_length coulomb_force [savevtk]``; pulley
    ``rotpoint rotvector radius radius2``.  Vectors are stored as given (not normalised).
    """

    kind: LinkKind
    name: str
    body1: str
    body2: str | None = None
    rotpoint: Vec3 | None = None
    rotvector: Vec3 | None = None
    rotvector2: Vec3 | None = None
    slidingvector: Vec3 | None = None
    point_fb1: Vec3 | None = None
    point_fb2: Vec3 | None = None
    stiffness: Coefficient | None = None
    damping: Coefficient | None = None
    rest_length: float | None = None
    coulomb_force: float | None = None
    radius: float | None = None
    radius2: float | None = None
    savevtk: SpringVtkDef | None = None
    values: tuple[ValueEntry, ...] = ()
    line: int | None = None

    @property
    def bodies(self) -> tuple[str, ...]:
        return (self.body1,) if self.body2 is None else (self.body1, self.body2)

    @property
    def type_name(self) -> str:
        """DualSPHysics' display name (``Hinge``, ``LinearSpring``...)."""
        return _LINK_DISPLAY[self.kind]

    @property
    def is_spring(self) -> bool:
        return self.kind in ("linearspring", "coulombdamping")


_LINK_DISPLAY = {"hinge": "Hinge", "spheric": "Spheric", "pointline": "PointLine", "linearspring": "LinearSpring",
                 "coulombdamping": "CoulombDamping", "pulley": "Pulley"}


@dataclass(frozen=True)
class ScaleForceDef:
    """``<scaleforce><body>`` for one mkbound: constant ``factors`` or a series ``(times, xyz)``.

    Each component of the total linear force on the body is multiplied by the factor (not torque).
    """

    mkbound: int
    factors: Vec3 | None = None
    series: tuple[tuple[float, ...], tuple[Vec3, ...]] | None = None
    line: int | None = None

    @property
    def variable(self) -> bool:
        return self.factors is None

    def at(self, t: float) -> Vec3:
        """The factors at time ``t`` [s] (linear, clamped, later entry wins at a step)."""
        if self.factors is not None:
            return self.factors
        assert self.series is not None
        times, vals = self.series
        i, j, w = _interp(times, t)
        a, b = vals[i], vals[j]
        return ((1 - w) * a[0] + w * b[0], (1 - w) * a[1] + w * b[1], (1 - w) * a[2] + w * b[2])


@dataclass(frozen=True)
class ChronoDef:
    """The whole ``<chrono>`` block.

    ``savedata`` [s]: CSV interval (<0 none, 0 every call); ``schemescale``: glyph unit
    ``ds = dp·schemescale``; ``ompthreads``: as given (<=0 = all cores); ``collision`` None when the
    element is absent (collisions off).
    """

    savedata: float = -1.0
    schemescale: float = 1.0
    ompthreads: int = 1
    collision: CollisionDef | None = None
    bodies: tuple[ChronoBodyDef, ...] = ()
    links: tuple[LinkDef, ...] = ()
    scaleforce: tuple[ScaleForceDef, ...] = ()
    line: int | None = None
    file: str | None = field(default=None, compare=False)

    @property
    def use_collision(self) -> bool:
        return self.collision is not None and self.collision.activate

    def body(self, name: str) -> ChronoBodyDef | None:
        """The body called ``name`` (what ``idbody1``/``idbody2`` refer to), or None."""
        for b in self.bodies:
            if b.name == name:
                return b
        return None

    def body_for_mkbound(self, mk: int) -> ChronoBodyDef | None:
        for b in self.bodies:
            if b.mkbound == mk:
                return b
        return None

    def scaleforce_for(self, mk: int) -> ScaleForceDef | None:
        for s in self.scaleforce:
            if s.mkbound == mk:
                return s
        return None

    def links_of(self, name: str) -> tuple[LinkDef, ...]:
        """The links that body ``name`` takes part in (XML order)."""
        return tuple(lk for lk in self.links if name in lk.bodies)

    def floating_bodies(self) -> tuple[ChronoBodyDef, ...]:
        return tuple(b for b in self.bodies if b.kind == "floating")


# =========================================================================== reading
def _case_name(path: Path) -> str:
    from sphlink.case.reader import case_name  # late import: reader imports this module indirectly

    return case_name(path)


def read_chrono(r: XmlReader, el: etree._Element, case_name: str | None = None) -> ChronoDef:
    """Read and validate an (active) ``<chrono>`` element.

    ``case_name`` replaces ``[CaseName]``/``[casename]`` in model file names (default: from the
    file name, ``CaseX_Def.xml`` -> ``CaseX``).  Warnings go to ``r.warnings``.
    """
    name = case_name if case_name is not None else _case_name(r.path)
    seen: dict[str, int] = {}
    body_els: list[etree._Element] = []
    link_els: list[etree._Element] = []
    kw: dict = {}
    for ch in r.children(el, allowed=SINGLETON_TAGS + BODY_TAGS + LINK_TAGS):
        tag = str(ch.tag)
        if tag in SINGLETON_TAGS:
            if tag in seen:
                raise r.error(ch, f"may appear only once inside <chrono> (first at line {seen[tag]})")
            seen[tag] = ch.sourceline
            if tag == "savedata":
                kw["savedata"] = r.value(ch)
            elif tag == "schemescale":
                kw["schemescale"] = r.value(ch, positive=True)
            elif tag == "ompthreads":
                kw["ompthreads"] = r.integer(ch, "value")
            elif tag == "collision":
                kw["collision"] = _read_collision(r, ch)
            elif tag in _IGNORED:
                r.warn(ch, "ignored (as in DualSPHysics v5.4)")
        elif tag in BODY_TAGS:
            if tag == "feafloating":
                r.warn(ch, "FEA bodies are ignored (as in DualSPHysics v5.4)")
            else:
                body_els.append(ch)
        elif tag == "link_pointframe":
            r.warn(ch, "ignored (as in DualSPHysics v5.4)")
        else:
            link_els.append(ch)
    collision: CollisionDef | None = kw.get("collision")
    use_coll = collision is not None and collision.activate
    bodies = _read_bodies(r, body_els, name, use_coll)
    scale_el = next((c for c in r.children(el) if c.tag == "scaleforce"), None)
    scaleforce = _read_scaleforce(r, scale_el, bodies) if scale_el is not None else ()
    links = _read_links(r, link_els, bodies)
    return ChronoDef(bodies=bodies, links=links, scaleforce=scaleforce, line=el.sourceline, file=r.file, **kw)


def _read_collision(r: XmlReader, el: etree._Element) -> CollisionDef:
    if el.get("activate") is None:
        raise r.error(el, "missing attribute 'activate' (required by DualSPHysics v5.4 when <collision> exists)")
    if not r.boolean(el, "activate"):
        return CollisionDef(activate=False)
    kw: dict = {}
    seen: dict[str, int] = {}
    for c in r.children(el, allowed=_COLLISION_TAGS):
        tag = str(c.tag)
        if tag in seen:
            raise r.error(c, f"may appear only once inside <collision> (first at line {seen[tag]})")
        seen[tag] = c.sourceline
        if tag == "distancedp":
            kw["distancedp"] = r.value(c, positive=True)
        elif tag == "contactmethod":
            raw = (c.get("value") or "").strip()
            v = r.integer(c, "value")
            if v not in (0, 1):
                raise r.error(c, f"The value '{raw}' is not allowed for contactmethod attribute. Only 0 or 1.")
            kw["contactmethod"] = v
    return CollisionDef(activate=True, **kw)


def _range(r: XmlReader, el: etree._Element, attr: str) -> tuple[int, ...]:
    raw = r.text_attr(el, attr)
    try:
        return parse_range_list(raw)
    except ValueError as exc:
        raise r.error(el, f"{attr}=\"{raw}\": {exc}") from None


def _read_values(r: XmlReader, owner: etree._Element) -> tuple[ValueEntry, ...]:
    out: list[ValueEntry] = []
    names: set[str] = set()
    for vals in r.children(owner):
        if vals.tag != "values":
            continue
        for v in r.children(vals, allowed=_VALUE_TAGS):
            tag = str(v.tag)
            nm = r.text_attr(v, "name")
            if nm in names:
                raise r.error(v, "Name is already in use for other Value.")
            names.add(nm)
            typ = _VALUE_TYPES[tag]
            if tag == "vstr":
                out.append((nm, typ, r.text_attr(v, "v")))
                continue
            if v.get("v") is None and all(v.get(a) is not None for a in "xyz"):
                comps = [_typed_value(r, v, a, tag) for a in "xyz"]
                out.append((nm, typ + "3", "(" + ",".join(comps) + ")"))
            else:
                out.append((nm, typ, _typed_value(r, v, "v", tag)))
    return tuple(out)


def _typed_value(r: XmlReader, el: etree._Element, attr: str, tag: str) -> str:
    if tag == "vreal":
        return f"{r.number(el, attr):g}"
    return str(r.integer(el, attr, nonnegative=(tag == "vuint")))


def _read_bodies(r: XmlReader, els: list[etree._Element], case_name: str,
                 use_collision: bool) -> tuple[ChronoBodyDef, ...]:
    out: list[ChronoBodyDef] = []
    names: dict[str, int] = {}
    mks: dict[int, str] = {}
    no_model: list[int] = []
    for el in els:
        kind: BodyKind = str(el.tag)[len("body"):]  # type: ignore[assignment]
        bid = r.text_attr(el, "id")
        if bid == "NULL":
            raise r.error(el, "Id='NULL' is invalid.")
        if not bid:
            raise r.error(el, "attribute id is empty")
        mkvalues = _range(r, el, "mkbound")
        massbody = None
        if kind == "moving":
            if el.get("massbody") is None:
                raise r.error(el, f"missing attribute 'massbody': BodyMoving '{bid}' without mass or center data.")
            massbody = r.number(el, "massbody", positive=True)
        elif el.get("massbody") is not None:
            r.warn(el, f"massbody is ignored for body{kind} (the mass comes from <floatings> or is not used)")
        modelfile = el.get("modelfile")
        if modelfile is not None:
            modelfile = modelfile.strip().replace("[CaseName]", case_name).replace("[casename]", case_name) or None
        normal_raw = (el.get("modelnormal") or "original").strip()
        normal = normal_raw.lower()
        if normal not in ("original", "invert", "twoface"):
            raise r.error(el, f"modelnormal=\"{normal_raw}\" is invalid: use original, invert or twoface")
        imposefric = r.boolean(el, "imposefric", False)
        if use_collision and modelfile is not None:
            _check_modelfile(r, el, modelfile, normal, len(mkvalues))
        values = _read_values(r, el)
        for ch in r.children(el):
            if ch.tag != "values":
                r.warn(ch, f"ignored inside <{el.tag}>")
        for mk in mkvalues:
            name = bid if len(mkvalues) == 1 else f"{bid}{mk}"
            if name in names:
                raise r.error(el, f"Id='{name}' is already in use for other body.")
            if mk in mks:
                raise r.error(el, f"MkBound {mk} is already in use for other body with id='{mks[mk]}'.")
            names[name] = el.sourceline
            mks[mk] = name
            if use_collision and modelfile is None:
                no_model.append(mk)
            out.append(ChronoBodyDef(kind=kind, id=bid, name=name, mkbound=mk, massbody=massbody,
                                     modelfile=modelfile, modelnormal=normal,  # type: ignore[arg-type]
                                     imposefric=imposefric, values=values, line=el.sourceline, idb=len(out)))
    if no_model:
        from sphlink.case.ranges import format_range_list

        r.warn(els[0].getparent() if els else None,
               "The collisions with Chrono is activated but some bodies "
               f"(mkbound=[{format_range_list(no_model)}]) do not have model file defined.")
    return tuple(out)


def _check_modelfile(r: XmlReader, el: etree._Element, modelfile: str, normal: str, nmk: int) -> None:
    """Model file rules of DualSPHysics (spec §2.4), applied only when collisions are active."""
    low = modelfile.lower()
    if low.endswith(".obj"):
        if nmk > 1:
            raise r.error(el, "Model file OBJ is invalid for several MK values.")
        if normal != "original":
            raise r.error(el, "Only ModelNormal=Original is valid for Model file OBJ.")
        path = r.path.parent / modelfile
        if not path.is_file():
            raise r.error(el, f"Error: File was not found. (modelfile '{modelfile}' relative to {r.path.parent})")
    elif low not in ("autoactual", "autodp") and not low.endswith(".vtk"):
        raise r.error(el, f"Model file format is invalid. (modelfile=\"{modelfile}\": use *.obj, *.vtk, "
                          "AutoActual or AutoDp)")


# --------------------------------------------------------------------------- series files
def _read_series_file(r: XmlReader, el: etree._Element, file: str, ncols: int) -> list[list[float]]:
    """A CSV series (DualSPHysics JLinearValue): the first line is a header, ``;`` or ``,``, >= 2 rows."""
    path = r.path.parent / file
    if not path.is_file():
        raise r.error(el, f"file '{file}' not found (relative to the case folder {r.path.parent})")
    try:
        lines = path.read_text(encoding="latin-1").splitlines()
    except OSError as exc:
        raise r.error(el, f"cannot read file '{file}': {exc}") from None
    rows: list[list[float]] = []
    for lineno, line in enumerate(lines, 1):
        s = line.strip()
        if lineno == 1:
            if s and _all_numbers(s):
                r.warn(el, f"{file}: the first line is a header for DualSPHysics and is skipped")
            continue
        if not s:
            continue
        parts = [p.strip() for p in s.replace(",", ";").split(";")]
        while parts and parts[-1] == "":
            parts.pop()
        if len(parts) < ncols:
            raise r.error(el, f"{file}:{lineno}: expected {ncols} columns, found {len(parts)}")
        try:
            vals = [float(p) for p in parts[:ncols]]
        except ValueError:
            raise r.error(el, f"{file}:{lineno}: non-numeric value in '{s[:60]}'") from None
        if not all(math.isfinite(v) for v in vals):
            raise r.error(el, f"{file}:{lineno}: non-finite value in '{s[:60]}'")
        rows.append(vals)
    if len(rows) < 2:
        raise r.error(el, f"{file}: Cannot be less than two values.")
    return rows


def _all_numbers(s: str) -> bool:
    try:
        [float(p) for p in s.replace(",", ";").split(";") if p.strip()]
    except ValueError:
        return False
    return True


def _ignore_children(r: XmlReader, el: etree._Element, why: str) -> None:
    for ch in r.children(el):
        r.warn(ch, f"ignored: {why} in <{el.tag}>")


def _check_times(r: XmlReader, el: etree._Element, times: list[float]) -> None:
    for a, b in zip(times, times[1:], strict=False):
        if b < a:
            raise r.error(el, f"times must be non-decreasing ({b:g} after {a:g})")


def _read_coefficient(r: XmlReader, link: etree._Element, tag: str, entry: str,
                      nonnegative: bool = True) -> Coefficient:
    """``<stiffness>``/``<damping>``: ``value`` (constant), ``file`` or ``<k|c time value>`` children."""
    el = r.child(link, tag)
    if el is None:
        raise r.error(link, f"missing required element <{tag}> (DualSPHysics v5.4 would stop at the first step "
                            f"with \"There are not times.\"; give <{tag} value=\"0\"/> for none)")
    if el.get("value") is not None:
        _ignore_children(r, el, "'value' is given")
        return Coefficient(r.value(el, nonnegative=nonnegative))
    file = el.get("file")
    if file is not None:
        _ignore_children(r, el, "'file' is given")
        rows = _read_series_file(r, el, file.strip(), 2)
        times, vals = [row[0] for row in rows], [row[1] for row in rows]
    else:
        times, vals = [], []
        for c in r.children(el, allowed=(entry,)):
            times.append(r.number(c, "time"))
            vals.append(r.number(c, "value"))
        if not times:
            raise r.error(el, f"no 'value' attribute, 'file' or <{entry} time=\"..\" value=\"..\"/> entries "
                              "(DualSPHysics v5.4 would stop with \"There are not times.\")")
    _check_times(r, el, times)
    if nonnegative and any(v < 0 for v in vals):
        raise r.error(el, f"{tag} values must be >= 0")
    return Coefficient(None, tuple(times), tuple(vals))


# --------------------------------------------------------------------------- scaleforce
def _read_scaleforce(r: XmlReader, el: etree._Element,
                     bodies: tuple[ChronoBodyDef, ...]) -> tuple[ScaleForceDef, ...]:
    by_mk = {b.mkbound: b for b in bodies}
    out: dict[int, ScaleForceDef] = {}
    for ch in r.children(el):
        if not str(ch.tag).endswith("body"):
            raise r.unknown(ch, ("body",))
        mks = _range(r, ch, "mkbound")
        given = [ch.get(a) is not None for a in "xyz"]
        factors: Vec3 | None = None
        series = None
        if all(given):
            factors = r.vec3(ch)
            _ignore_children(r, ch, "constant x, y, z factors are given")
        elif any(given):
            raise r.error(ch, "give all of x, y, z (constant factors) or none of them (variable series)")
        else:
            series = _read_scale_series(r, ch)
        for mk in mks:
            if mk not in by_mk:
                raise r.error(ch, f"Mk of requested body is invalid. (mkbound {mk} has no Chrono body)")
            if mk in out:
                raise r.error(ch, f"mkbound {mk} already has a scale force (line {out[mk].line})")
            if by_mk[mk].kind != "floating":
                r.warn(ch, f"scaleforce on mkbound {mk} has no effect: '{by_mk[mk].name}' is not a floating body")
            out[mk] = ScaleForceDef(mk, factors, series, ch.sourceline)
    return tuple(out.values())


def _read_scale_series(r: XmlReader, el: etree._Element) -> tuple[tuple[float, ...], tuple[Vec3, ...]]:
    file = el.get("file")
    if file is not None:
        _ignore_children(r, el, "'file' is given")
        rows = _read_series_file(r, el, file.strip(), 4)
    else:
        rows = []
        for c in r.children(el, allowed=("scale",)):
            rows.append([r.number(c, "time"), *r.vec3(c)])
        if not rows:
            raise r.error(el, "no x, y, z factors, 'file' or <scale time=\"..\" x=\"..\" y=\"..\" z=\"..\"/> "
                              "entries")
    times = [row[0] for row in rows]
    _check_times(r, el, times)
    return tuple(times), tuple((row[1], row[2], row[3]) for row in rows)


# --------------------------------------------------------------------------- links
_LINK_CHILDREN: dict[str, tuple[str, ...]] = {
    "hinge": ("rotpoint", "rotvector", "stiffness", "damping", "values"),
    "spheric": ("rotpoint", "stiffness", "damping", "values"),
    "pointline": ("slidingvector", "rotpoint", "rotvector", "rotvector2", "stiffness", "damping", "values"),
    "linearspring": ("point_fb1", "point_fb2", "stiffness", "damping", "rest_length", "savevtk", "values"),
    "coulombdamping": ("point_fb1", "point_fb2", "rest_length", "damping", "savevtk", "values"),
    "pulley": ("rotpoint", "rotvector", "radius", "radius2", "values"),
}


def _vector(r: XmlReader, link: etree._Element, tag: str, nonzero: bool = False) -> Vec3:
    el = r.child(link, tag)
    if el is None:
        raise r.error(link, f"missing required element <{tag}>")
    v = r.vec3(el)
    if nonzero and v == (0.0, 0.0, 0.0):
        raise r.error(el, f"<{tag}> must not be the zero vector")
    return v


def _optional_vector(r: XmlReader, link: etree._Element, tag: str) -> Vec3 | None:
    el = r.child(link, tag)
    if el is None:
        return None
    v = r.vec3(el, (0.0, 0.0, 0.0))
    return None if v == (0.0, 0.0, 0.0) else v


def _read_savevtk(r: XmlReader, link: etree._Element) -> SpringVtkDef | None:
    el = r.child(link, "savevtk")
    if el is None:
        return None
    kw: dict = {}
    for c in r.children(el, allowed=("nside", "radius", "length")):
        if c.tag == "nside":
            kw["nside"] = r.integer(c, "value")
        else:
            kw[str(c.tag)] = r.value(c, positive=True)
    return SpringVtkDef(**kw)


def _read_links(r: XmlReader, els: list[etree._Element], bodies: tuple[ChronoBodyDef, ...]) -> tuple[LinkDef, ...]:
    names = {b.name for b in bodies}
    out: list[LinkDef] = []
    used: set[str] = set()
    for el in els:
        kind: LinkKind = str(el.tag)[len("link_"):]  # type: ignore[assignment]
        b1 = el.get("idbody1")
        if b1 is None:
            raise r.error(el, "missing attribute 'idbody1'")
        b1 = b1.strip()
        if b1 not in names:
            raise r.error(el, f"idbody1 '{b1}' is not found.")
        b2 = el.get("idbody2")
        if b2 is not None:
            b2 = b2.strip()
            if b2 == "NULL":
                b2 = None
            elif b2 not in names:
                raise r.error(el, f"idbody2 '{b2}' is not found.")
        if b2 == b1:
            raise r.error(el, f"idbody1 and idbody2 are the same body '{b1}'")
        if b2 is None and kind in ("linearspring", "coulombdamping", "pulley"):
            what = "spring" if kind != "pulley" else "pulley"
            raise r.error(el, f"link_{kind} needs two bodies: give idbody2 (use a <bodyfixed> as the anchor of a "
                              f"{what}); DualSPHysics v5.4 fails later with \"Link without two bodies reference.\"")
        explicit = el.get("name")
        if explicit is not None and explicit.strip():
            name = explicit.strip()
            if name in used:
                raise r.error(el, f"Name='{name}' is already in use for other Link.")
        else:
            base = f"Link_{b1}_{b2}" if b2 is not None else f"Link_{b1}"
            name, k = base, 1
            while name in used:
                k += 1
                name = f"{base}_{k}"
        used.add(name)
        allowed = _LINK_CHILDREN[kind]
        for ch in r.children(el):
            if ch.tag not in allowed:
                r.warn(ch, f"ignored inside <{el.tag}>")
        kw: dict = {}
        if kind in ("hinge", "pulley"):
            kw["rotpoint"] = _vector(r, el, "rotpoint")
            kw["rotvector"] = _vector(r, el, "rotvector", nonzero=True)
        elif kind == "spheric":
            kw["rotpoint"] = _vector(r, el, "rotpoint")
        elif kind == "pointline":
            kw["slidingvector"] = _vector(r, el, "slidingvector", nonzero=True)
            kw["rotpoint"] = _vector(r, el, "rotpoint")
            kw["rotvector"] = _optional_vector(r, el, "rotvector")
            rv2 = _optional_vector(r, el, "rotvector2")
            if rv2 is not None and kw["rotvector"] is None:
                r.warn(r.child(el, "rotvector2"), "ignored without a non-zero <rotvector> (as in DualSPHysics)")
                rv2 = None
            kw["rotvector2"] = rv2
        else:
            kw["point_fb1"] = _vector(r, el, "point_fb1")
            kw["point_fb2"] = _vector(r, el, "point_fb2")
            kw["rest_length"] = r.child_value(el, "rest_length", nonnegative=True)
            kw["savevtk"] = _read_savevtk(r, el)
        if kind in ("hinge", "spheric", "pointline", "linearspring"):
            kw["stiffness"] = _read_coefficient(r, el, "stiffness", "k")
            kw["damping"] = _read_coefficient(r, el, "damping", "c")
        elif kind == "coulombdamping":
            d = r.child(el, "damping")
            if d is None:
                raise r.error(el, "missing required element <damping value=\"..\"/> (the Coulomb force [N])")
            kw["coulomb_force"] = r.value(d, nonnegative=True)
        elif kind == "pulley":
            kw["radius"] = r.child_value(el, "radius", positive=True)
            kw["radius2"] = r.child_value(el, "radius2", positive=True)
        out.append(LinkDef(kind=kind, name=name, body1=b1, body2=b2, values=_read_values(r, el),
                           line=el.sourceline, **kw))
    hinged = {b for lk in out if lk.kind == "hinge" for b in lk.bodies}
    for lk, el in zip(out, els, strict=True):
        if lk.kind == "pulley" and lk.body1 not in hinged:
            r.warn(el, f'The body "{lk.body1}" also should belong to a link_hinge.')
    return tuple(out)


# =========================================================================== particles
def _err(case: Case, line: int | None, element: str, message: str) -> CaseError:
    return CaseError(message, file=case.path, line=line, element=element)


def check_chrono_against_particles(case: Case, particles: ParticleSet) -> list[str]:
    """Checks of the ``<chrono>`` block that need the particle blocks (DualSPHysics' Init checks).

    Raises a located :class:`CaseError` for a ``bodyfloating`` whose mkbound is not a ``<floating>``,
    a body whose type does not match its particle block ("Body with indicated Mk is not a floating
    body." and its fixed/moving twins, named after the block type), a body mkbound without particles,
    no bodies at all, and materials missing for bodies that collide.  Returns warnings (Chrono
    disabled without floating particles, ``scaleforce`` outside 2D).
    """
    chrono = case.chrono
    warnings: list[str] = []
    if chrono is None:
        return warnings
    from sphlink.case.particles import FIXED, FLOATING, FLUID, MOVING, TYPE_NAMES

    where = f"{case.path}:{chrono.line}: <chrono>:"
    if particles.count(FLOATING) == 0:
        warnings.append(f"{where} The use of CHRONO was disabled because there are no floating objects.")
        return warnings
    if not chrono.bodies:
        raise _err(case, chrono.line, "chrono", "There are no defined bodies to use Chrono.")
    blocks = {b.mktype: b for b in particles.blocks if b.ptype != FLUID}
    floating_mks = set(case.floating_mkbounds())
    kind_of = {FIXED: "fixed", MOVING: "moving", FLOATING: "floating"}
    for body in chrono.bodies:
        tag = f"body{body.kind}"
        block = blocks.get(body.mkbound)
        if body.kind == "floating" and body.mkbound not in floating_mks:
            extra = f" (mkbound {body.mkbound} is a {TYPE_NAMES[block.ptype]} block, not a <floating>)" \
                if block is not None else f" (mkbound {body.mkbound} has no particles and no <floating>)"
            raise _err(case, body.line, tag,
                       f"BodyFloating '{body.name}' without data from floating body with mkbound.{extra}")
        if block is None:
            if body.kind == "moving":
                raise _err(case, body.line, tag,
                           f"Center of body '{body.name}' (mkbound={body.mkbound}) is not available. "
                           "(no particles with this mkbound)")
            raise _err(case, body.line, tag, f"body '{body.name}': mkbound {body.mkbound} has no particles")
        block_kind = kind_of[block.ptype]
        if block_kind != body.kind:
            raise _err(case, body.line, tag,
                       f"Body with indicated Mk is not a {block_kind} body. ('{body.name}' is a body{body.kind} "
                       f"but mkbound {body.mkbound} is a {block_kind} block)")
        if chrono.use_collision and body.modelfile is not None:
            _check_materials(case, chrono, body, block.prop)
    if chrono.scaleforce and not case.is2d:
        warnings.append(f"{where} The option 'scaleforce' should be used only for 2D simulations.")
    return warnings


def _check_materials(case: Case, chrono: ChronoDef, body: ChronoBodyDef, prop: str | None) -> None:
    """Material values needed by colliding bodies (spec §2.1 ``CheckParams``)."""
    values = case.properties.resolve(prop) if prop else {}
    keys = ["Kfric", "Restitution_Coefficient"]
    assert chrono.collision is not None
    if chrono.collision.contactmethod == 1:
        keys += ["Young_Modulus", "PoissonRatio"]
    for key in keys:
        if not isinstance(values.get(key), float):
            extra = f" (property '{prop}')" if prop else " (no property is linked to this mkbound)"
            raise _err(case, body.line, f"body{body.kind}",
                       f"Object mkbound={body.mkbound} - Value of {key} is invalid.{extra}")


def chrono_body_mks(chrono: ChronoDef, mkboundfirst: int) -> Mapping[str, int]:
    """Body name -> DualSPHysics mk (``mkbound + MkBoundFirst``), e.g. for the scheme VTK's ``Mk`` field."""
    return {b.name: b.mkbound + mkboundfirst for b in chrono.bodies}
