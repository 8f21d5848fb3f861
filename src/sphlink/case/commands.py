"""The GenCase drawing language: ``<commands><mainlist>`` parsed into command objects.

Variables (``newvarcte``, ``newvar``, ``setvar``) are evaluated while reading, in document order,
so later attributes see them; ``runlist`` is expanded in place.  Each command keeps its source
location for the messages raised when it is executed (:mod:`sphlink.case.geometry`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lxml import etree

from sphlink.case.expr import ExpressionError, evaluate
from sphlink.case.model import Located, Vec3
from sphlink.case.xmlread import XmlReader

__all__ = ["Command", "read_commands", "read_predefinition", "BOX_FACES", "SUPPORTED_COMMANDS"]

BOX_FACES = ("bottom", "top", "left", "right", "front", "back")


@dataclass(frozen=True)
class Command:
    """One drawing command: its name (the XML tag), its parameters and where it was written."""

    name: str
    params: dict[str, Any]
    where: Located


# Commands that only affect GenCase's own debug output or our reporting: accepted, no effect.
_NO_EFFECT = {"debugout", "cellsout", "pointsmkout", "printf", "setactive", "setshapemode",
              "setnormalinvert", "setdpctes", "dpctessave", "dpctesload", "dpctesreset",
              "setfrdrawmode", "setmknextauto"}
_VARS = {"newvarcte", "newvar", "setvar", "newvarstr", "newvarstrcte", "setvarstr", "delvar",
         "exportvar", "varssave", "varsload"}
# Known GenCase commands that this version does not draw: a clear error rather than a wrong case.
_NOT_YET = {"drawpyramid", "drawextrude", "drawellipsoid", "drawtriangle", "drawquadri", "drawtrianglesstrip",
            "drawtrianglesfan", "drawpolygon", "drawtriangles", "drawfigure", "drawwave", "drawfileply",
            "drawfilevtk", "drawfilevtm", "drawfilecsv", "drawbathymetry", "fillfigure", "fillprism",
            "redraw", "redrawbox", "redrawnear", "redrawnearbox", "clipdomain", "clipplane", "clipbox",
            "clipreset", "setpattern", "setmkbackvoid", "setmkbackfluid", "setmkbackbound",
            "setmkbackclear", "rotateline", "rotateadv", "setlinebegin", "drawlineto", "drawline",
            "drawlines", "setboxlimitmode", "resetdraw", "statesave", "stateload", "mksave", "mkload",
            "setmknextfluid", "setmknextbound", "abort", "fillvoidpoint"}
SUPPORTED_COMMANDS = ("setmkfluid", "setmkbound", "setmkvoid", "setdrawmode", "setshapemode", "drawbox",
                      "drawcylinder", "drawsphere", "drawprism", "drawbeach", "drawfilestl", "drawpoint",
                      "drawpoints", "fillbox", "fillpoint", "shapeout", "move", "rotate", "scale",
                      "matrixreset", "matrixsave", "matrixload", "runlist", "newvarcte", "newvar", "setvar")


class _CommandReader:
    def __init__(self, reader: XmlReader, lists: dict[str, etree._Element]) -> None:
        self.r = reader
        self.lists = lists
        self.out: list[Command] = []
        self.depth = 0

    def loc(self, el: etree._Element) -> Located:
        return Located(self.r.file, el.sourceline, str(el.tag))

    def add(self, el: etree._Element, **params: Any) -> None:
        self.out.append(Command(str(el.tag), params, self.loc(el)))

    # ------------------------------------------------------------------ helpers
    def points(self, el: etree._Element, n: int | None = None) -> list[Vec3]:
        pts = [self.r.vec3(p) for p in self.r.all_children(el, "point")]
        if n is not None and len(pts) != n:
            raise self.r.error(el, f"needs exactly {n} <point> elements, found {len(pts)}")
        return pts

    def box_extent(self, el: etree._Element) -> tuple[Vec3, Vec3]:
        p = self.r.child(el, "point", required=True)
        pt = self.r.vec3(p)
        size_el = self.r.child(el, "size")
        end_el = self.r.child(el, "endpoint")
        if size_el is not None and end_el is not None:
            raise self.r.error(el, "give <size> or <endpoint>, not both")
        if size_el is not None:
            size = self.r.vec3(size_el)
            for c, n in zip(size, "xyz", strict=True):
                if c < 0:
                    raise self.r.error(size_el, f"size {n}={c:g} is negative")
            end = (pt[0] + size[0], pt[1] + size[1], pt[2] + size[2])
        elif end_el is not None:
            end = self.r.vec3(end_el)
            for a, b, n in zip(pt, end, "xyz", strict=True):
                if b < a:
                    raise self.r.error(end_el, f"endpoint {n}={b:g} is lower than point {n}={a:g}")
        else:
            raise self.r.error(el, "missing <size> or <endpoint>")
        return pt, end

    def mask(self, el: etree._Element) -> tuple[int, ...]:
        raw = el.get("mask")
        if raw is None or not raw.strip():
            return ()
        out = []
        for item in raw.replace(",", "|").split("|"):
            item = item.strip()
            if not item.isdigit():
                raise self.r.error(el, f"mask=\"{raw}\": '{item}' is not a face number")
            if int(item):
                out.append(int(item))
        return tuple(sorted(set(out)))

    def modefill(self, el: etree._Element) -> frozenset[str]:
        mf = self.r.child(el, "modefill")
        text = self.r.text(mf) if mf is not None else "void"
        modes = {t.strip().lower() for t in text.split("|") if t.strip()}
        bad = modes - {"void", "fluid", "bound", "border"}
        if bad or not modes:
            raise self.r.error(mf if mf is not None else el,
                               f"modefill '{text}': allowed values are void, fluid, bound, border")
        return frozenset(modes)

    def variables(self, el: etree._Element) -> None:
        tag = el.tag
        if tag not in ("newvarcte", "newvar", "setvar"):
            raise self.r.error(el, "text variables and variable files are not supported by this version")
        for key, raw in el.attrib.items():
            if key.startswith("_") or key in ("comment", "active"):
                continue
            if tag == "setvar" and key.lower() not in {k.lower() for k in self.r.variables}:
                raise self.r.error(el, f"setvar of undefined variable '{key}'")
            try:
                self.r.variables[key] = evaluate(raw, self.r.variables)
            except ExpressionError as exc:
                raise self.r.error(el, f"variable {key}=\"{raw}\": {exc}") from None

    # ------------------------------------------------------------------ main
    def read_list(self, el: etree._Element) -> None:
        r = self.r
        for ch in r.children(el):
            tag = str(ch.tag)
            if tag in _VARS:
                self.variables(ch)
            elif tag == "runlist":
                name = r.text_attr(ch, "name")
                times = r.integer(ch, "times", 1, nonnegative=True)
                if name not in self.lists:
                    raise r.error(ch, f"list '{name}' is not defined")
                if self.depth > 20:
                    raise r.error(ch, "runlist nesting is too deep (recursive lists?)")
                self.depth += 1
                for _ in range(times):
                    self.read_list(self.lists[name])
                self.depth -= 1
            elif tag in _NO_EFFECT:
                if tag == "setshapemode":
                    self.add(ch, modes=r.text(ch))
                elif tag == "printf":
                    self.add(ch, text=ch.get("text", ""))
            elif tag in _NOT_YET:
                raise r.error(ch, "this GenCase command is not supported by this version of sphlink")
            elif hasattr(self, f"cmd_{tag}"):
                getattr(self, f"cmd_{tag}")(ch)
            else:
                raise r.unknown(ch, SUPPORTED_COMMANDS)

    def cmd_setmkfluid(self, el: etree._Element) -> None:
        self.add(el, mk=self.r.integer(el, "mk", nonnegative=True))

    def cmd_setmkbound(self, el: etree._Element) -> None:
        self.add(el, mk=self.r.integer(el, "mk", nonnegative=True))

    def cmd_setmkvoid(self, el: etree._Element) -> None:
        self.add(el)

    def cmd_setdrawmode(self, el: etree._Element) -> None:
        mode = self.r.text_attr(el, "mode").lower()
        if mode not in ("full", "solid", "face", "wire"):
            raise self.r.error(el, f"mode=\"{mode}\": allowed values are full, solid, face, wire")
        self.add(el, mode=mode)

    def cmd_drawbox(self, el: etree._Element) -> None:
        bf = self.r.child(el, "boxfill")
        text = self.r.text(bf) if bf is not None else "solid"
        if self.r.child(el, "layers") is not None:
            raise self.r.error(el, "<layers> (multi-layer walls for mDBC) is not supported by this version")
        pmin, pmax = self.box_extent(el)
        self.add(el, fill=_parse_boxfill(self.r, bf if bf is not None else el, text), pmin=pmin, pmax=pmax)

    def cmd_drawcylinder(self, el: etree._Element) -> None:
        radius = self.r.number(el, "radius", positive=True)
        p = self.points(el, 2)
        if p[0] == p[1]:
            raise self.r.error(el, "the two axis points of the cylinder are equal")
        self.add(el, radius=radius, p1=p[0], p2=p[1], mask=self.mask(el))

    def cmd_drawsphere(self, el: etree._Element) -> None:
        radius = self.r.number(el, "radius", positive=True)
        self.add(el, radius=radius, center=self.points(el, 1)[0])

    def cmd_drawprism(self, el: etree._Element) -> None:
        pts = self.points(el)
        if len(pts) < 6 or len(pts) % 2:
            raise self.r.error(el, f"needs an even number (>= 6) of <point> elements, found {len(pts)}")
        self.add(el, points=tuple(pts), mask=self.mask(el))

    def cmd_drawbeach(self, el: etree._Element) -> None:
        pts = self.points(el)
        if len(pts) < 2:
            raise self.r.error(el, "needs at least 2 <point> elements")
        self.add(el, points=tuple(pts), mask=self.mask(el))

    def cmd_drawpoint(self, el: etree._Element) -> None:
        self.add(el, points=(self.r.vec3(el),))

    def cmd_drawpoints(self, el: etree._Element) -> None:
        self.add(el, points=tuple(self.points(el)))

    def cmd_drawfilestl(self, el: etree._Element) -> None:
        r = self.r
        fname = r.text_attr(el, "file")
        path = Path(fname)
        if not path.is_absolute():
            path = r.path.parent / path
        if not path.is_file():
            raise r.error(el, f"STL file '{fname}' not found (looked for {path})")
        if r.boolean(el, "advanced", False):
            raise r.error(el, "advanced=\"true\" (depth drawing) is not supported by this version")
        tr: dict[str, Any] = {}
        for ch in r.children(el, allowed=("drawmove", "drawrotate", "drawscale", "drawcenter")):
            if ch.tag == "drawrotate":
                tr["rotate"] = r.vec3(ch, names=("angx", "angy", "angz"))
            else:
                tr[ch.tag[4:]] = r.vec3(ch)
        self.add(el, file=str(path), autofill=r.boolean(el, "autofill", False), transform=tr)

    def cmd_fillbox(self, el: etree._Element) -> None:
        seed = self.r.vec3(el)
        pmin, pmax = self.box_extent(el)
        self.add(el, seed=seed, modefill=self.modefill(el), pmin=pmin, pmax=pmax)

    def cmd_fillpoint(self, el: etree._Element) -> None:
        self.add(el, seed=self.r.vec3(el), modefill=self.modefill(el))

    def cmd_shapeout(self, el: etree._Element) -> None:
        self.add(el, file=el.get("file", ""), reset=self.r.boolean(el, "reset", False))

    def cmd_move(self, el: etree._Element) -> None:
        self.add(el, v=self.r.vec3(el))

    def cmd_scale(self, el: etree._Element) -> None:
        v = self.r.vec3(el)
        if 0.0 in v:
            raise self.r.error(el, "scale factors must not be zero")
        self.add(el, v=v)

    def cmd_rotate(self, el: etree._Element) -> None:
        ang = self.r.number(el, "ang")
        axis = self.r.vec3(el)
        if axis == (0.0, 0.0, 0.0):
            raise self.r.error(el, "rotation axis is the zero vector")
        self.add(el, ang=ang, axis=axis)

    def cmd_matrixreset(self, el: etree._Element) -> None:
        self.add(el)

    def cmd_matrixsave(self, el: etree._Element) -> None:
        self.add(el)

    def cmd_matrixload(self, el: etree._Element) -> None:
        self.add(el)


def _parse_boxfill(r: XmlReader, el: etree._Element, text: str) -> frozenset[str]:
    """``solid``, ``all``, ``a | b``, ``all ^ top`` -> the set of faces, or {'solid'}."""
    t = text.replace(" ", "").lower()
    if t == "solid":
        return frozenset({"solid"})
    minus: set[str] = set()
    if "^" in t:
        t, rest = t.split("^", 1)
        minus = set(rest.split("|"))
    faces: set[str] = set()
    for item in t.split("|"):
        if item == "all":
            faces.update(BOX_FACES)
        elif item in BOX_FACES:
            faces.add(item)
        else:
            raise r.error(el, f"boxfill '{text}': '{item}' is not solid, all or one of {', '.join(BOX_FACES)}")
    bad = minus - set(BOX_FACES)
    if bad:
        raise r.error(el, f"boxfill '{text}': '{sorted(bad)[0]}' is not a box face")
    faces -= minus
    if not faces:
        raise r.error(el, f"boxfill '{text}' selects no face")
    return frozenset(faces)


def read_commands(reader: XmlReader, commands_el: etree._Element | None) -> tuple[Command, ...]:
    """Parse ``<commands>``: named ``<list>`` definitions and the ``<mainlist>``."""
    if commands_el is None:
        return ()
    lists: dict[str, etree._Element] = {}
    main = None
    for ch in reader.children(commands_el, allowed=("list", "mainlist")):
        if ch.tag == "list":
            lists[reader.text_attr(ch, "name")] = ch
        else:
            if main is not None:
                raise reader.error(ch, "more than one <mainlist>")
            main = ch
    if main is None:
        raise reader.error(commands_el, "missing <mainlist>")
    cr = _CommandReader(reader, lists)
    cr.read_list(main)
    return tuple(cr.out)


def read_predefinition(reader: XmlReader, el: etree._Element | None) -> None:
    """``<geometry><predefinition>``: variables defined before anything else is read."""
    if el is None:
        return
    cr = _CommandReader(reader, {})
    for ch in reader.children(el, allowed=("newvarcte", "newvar")):
        cr.variables(ch)
