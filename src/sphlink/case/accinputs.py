"""``<special><accinputs>``: external accelerations read from the case XML, with located errors.

The format is DualSPHysics' ``_FmtXML_AccInput.xml`` (class ``JDsAccInput``): each ``<accinput>`` applies, to the
fluid of ``mkfluid`` or the floating bodies of ``mkbound`` (a value or a list of ranges such as ``"10-15,20"``),
a linear acceleration [m/s²] and an angular acceleration [rad/s²] about ``<acccentre>`` given in time by
``<acctimes><timevalue time linx liny linz angx angy angz/>`` (missing components are 0) or by the file
``<acctimesfile value>`` (columns time; linx; liny; linz; angx; angy; angz), between ``<time start end>``
(default: the whole run). ``<globalgravity value>`` (required, as DualSPHysics): 1 keeps the case's gravity on
those particles, 0 removes it (the input then holds the whole acceleration, gravity included). Each mk may have
one input only. What the input does to the particles is :mod:`sphlink.sph.accinput`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree

from sphlink.case.sections import range_attr, read_table
from sphlink.case.xmlread import XmlReader

__all__ = ["AccInputDef", "read_accinputs"]

_COMPONENTS = ("linx", "liny", "linz", "angx", "angy", "angz")


@dataclass(frozen=True)
class AccInputDef:
    """One ``<accinput>``."""

    line: int
    bound: bool  #: True: ``mkbound`` (floating bodies), False: ``mkfluid``
    mks: tuple[int, ...]  #: the mkbound or mkfluid values
    start: float  #: [s]
    end: float  #: [s] (inf: to the end)
    centre: tuple[float, float, float]  #: [m]
    globalgravity: bool
    times: tuple[float, ...]  #: [s], increasing
    values: tuple[tuple[float, ...], ...]  #: (linx, liny, linz [m/s²], angx, angy, angz [rad/s²]) at each time
    file: str | None = None  #: the data file, when given by ``<acctimesfile>``


def _input(r: XmlReader, el: etree._Element) -> AccInputDef:
    list(r.children(el, allowed=("time", "acccentre", "globalgravity", "acctimes", "acctimesfile")))
    has_b, has_f = el.get("mkbound") is not None, el.get("mkfluid") is not None
    if has_b == has_f:
        raise r.error(el, "give mkfluid or mkbound (one of them)")
    bound = has_b
    mks = range_attr(r, el, "mkbound" if bound else "mkfluid")
    t = r.child(el, "time")
    start = r.number(t, "start", 0.0) if t is not None else 0.0
    end = r.number(t, "end", math.inf) if t is not None else math.inf
    centre = r.child_vec3(el, "acccentre")
    gg = r.child(el, "globalgravity", required=True)
    globalgravity = r.boolean(gg, "value")
    tab, fel = r.child(el, "acctimes"), r.child(el, "acctimesfile")
    if (tab is None) == (fel is None):
        raise r.error(el, "give <acctimes> or <acctimesfile> (one of them)")
    file = None
    if tab is not None:
        rows = []
        for tv in r.children(tab, allowed=("timevalue",)):
            rows.append([r.number(tv, "time")] + [r.number(tv, c, 0.0) for c in _COMPONENTS])
        if not rows:
            raise r.error(tab, "no <timevalue>")
        data = np.array(rows)
        where = tab
    else:
        name = r.text_attr(fel, "value")
        path = Path(name) if Path(name).is_absolute() else r.path.parent / name
        if not path.is_file():
            raise r.error(fel, f"file '{name}' not found (looked for {path})")
        data = read_table(r, fel, path, 7)
        file, where = str(path), fel
    if len(data) < 2:
        raise r.error(where, "needs at least two times (the acceleration is interpolated between them)")
    if np.any(np.diff(data[:, 0]) <= 0):
        raise r.error(where, "the times must increase")
    return AccInputDef(line=el.sourceline, bound=bound, mks=mks, start=start, end=end, centre=centre,
                       globalgravity=globalgravity, times=tuple(float(v) for v in data[:, 0]),
                       values=tuple(tuple(float(v) for v in row) for row in data[:, 1:7]), file=file)


def read_accinputs(r: XmlReader, el: etree._Element) -> tuple[AccInputDef, ...]:
    """The active inputs of an ``<accinputs>`` element (an mk given twice is an error)."""
    out = []
    seen: dict[tuple[bool, int], int] = {}
    for ch in r.children(el, allowed=("accinput",)):
        inp = _input(r, ch)
        for mk in inp.mks:
            if (inp.bound, mk) in seen:
                raise r.error(ch, f"an input already exists for {'mkbound' if inp.bound else 'mkfluid'}={mk} "
                                  f"(line {seen[(inp.bound, mk)]})")
            seen[(inp.bound, mk)] = inp.line
        out.append(inp)
    return tuple(out)
