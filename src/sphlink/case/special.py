"""``<execution><special>``: blocks kept raw-but-validated so ``sphlink check`` can report them.

This version runs only ``<wavepaddles>`` (gauges, Chrono, ... arrive with later issues);
they are checked for structure now so that mistakes show up early: for ``<chrono>`` the child names
(strictly, as DualSPHysics does), body ids and mkbound range lists, and link body references; for
``<gauges>`` the element names.  ``<wavepaddles>`` runs: it is read into typed definitions
(:mod:`sphlink.waves.paddles`, kept in ``SpecialBlock.parsed``).
"""

from __future__ import annotations

from lxml import etree

from sphlink.case.model import SpecialBlock
from sphlink.case.ranges import parse_range_list
from sphlink.case.xmlread import XmlReader

__all__ = ["read_special", "SPECIAL_BLOCKS"]

# name -> (what it is, runs in this version)
SPECIAL_BLOCKS: dict[str, tuple[str, bool]] = {
    "gauges": ("measurement gauges (velocity, swl, maxz, force, mesh)", False),
    "shifting": ("shifting zones", False),
    "damping": ("damping zones", False),
    "accinputs": ("external accelerations", False),
    "wavepaddles": ("wave makers (piston, flap, spectra, AWAS)", True),
    "mlayerpistons": ("multi-layer pistons", False),
    "relaxationzones": ("relaxation zones", False),
    "chrono": ("multibody coupling (bodies, links, collisions)", False),
    "moorings": ("MoorDynPlus moorings", False),
    "forcepoints": ("force points", False),
    "inout": ("inlet/outlet zones", False),
    "flexstrucs": ("flexible structures", False),
    "outputparts": ("filters of saved particles", False),
    "savedt": ("dt output", False),
    "timeout": ("variable output interval", False),
    "initialize": ("solver-side initialisation", False),
    "vres": ("variable resolution", False),
    "nnphases": ("non-Newtonian phases", False),
}
_REJECTED = {"boundextrap": "obsolete and rejected by DualSPHysics v5.4",
             "boundcorr": "obsolete and rejected by DualSPHysics v5.4"}

_CHRONO_ONCE = ("configfea", "savedata", "schemescale", "gravity", "timestepper", "scaleforce", "ompthreads",
                "collision", "nodes")
_CHRONO_BODIES = ("bodyfixed", "bodyfloating", "bodymoving", "feafloating")
_CHRONO_LINKS = ("link_hinge", "link_spheric", "link_pointline", "link_linearspring", "link_coulombdamping",
                 "link_pulley", "link_pointframe")
_GAUGES = ("default", "velocity", "swl", "maxz", "force", "mesh")


def _check_chrono(r: XmlReader, el: etree._Element) -> str:
    seen: set[str] = set()
    names: dict[str, int] = {}
    mks: dict[int, str] = {}
    nbodies = nlinks = 0
    for ch in r.children(el, allowed=_CHRONO_ONCE + _CHRONO_BODIES + _CHRONO_LINKS):
        tag = str(ch.tag)
        if tag in _CHRONO_ONCE:
            if tag in seen:
                raise r.error(ch, "may appear only once inside <chrono>")
            seen.add(tag)
            if tag == "collision":
                if ch.get("activate") is None:
                    raise r.error(ch, "missing attribute 'activate'")
                if r.boolean(ch, "activate"):
                    for c in r.children(ch, allowed=("distancedp", "contactmethod", "feacollision")):
                        if c.tag == "contactmethod":
                            v = r.integer(c, "value")
                            if v not in (0, 1):
                                raise r.error(c, f"The value '{v}' is not allowed for contactmethod attribute."
                                              " Only 0 or 1.")
                        elif c.tag == "distancedp":
                            r.value(c, positive=True)
        elif tag in _CHRONO_BODIES:
            bid = r.text_attr(ch, "id")
            if bid == "NULL":
                raise r.error(ch, "Id='NULL' is invalid.")
            raw = r.text_attr(ch, "mkbound")
            try:
                values = parse_range_list(raw)
            except ValueError as exc:
                raise r.error(ch, f"mkbound=\"{raw}\": {exc}") from None
            normal = (ch.get("modelnormal") or "original").lower()
            if normal not in ("original", "invert", "twoface"):
                raise r.error(ch, f"modelnormal=\"{normal}\" must be original, invert or twoface")
            for mk in values:
                name = bid if len(values) == 1 else f"{bid}{mk}"
                if name in names:
                    raise r.error(ch, f"Id='{name}' is already in use for other body.")
                if mk in mks:
                    raise r.error(ch, f"MkBound {mk} is already in use for other body with id='{mks[mk]}'.")
                names[name] = ch.sourceline
                mks[mk] = name
                nbodies += 1
        else:
            nlinks += 1
            for attr in ("idbody1", "idbody2"):
                ref = ch.get(attr)
                if ref is None:
                    if attr == "idbody1":
                        raise r.error(ch, "missing attribute 'idbody1'")
                    continue
                if ref not in names:
                    raise r.error(ch, f"{attr} '{ref}' is not found.")
    return f"{nbodies} bodies, {nlinks} links" + (", collisions" if "collision" in seen else "")


def read_special(r: XmlReader, el: etree._Element | None) -> tuple[SpecialBlock, ...]:
    if el is None:
        return ()
    out: list[SpecialBlock] = []
    for ch in r.children(el):
        tag = str(ch.tag)
        if tag in _REJECTED:
            raise r.error(ch, _REJECTED[tag])
        if tag not in SPECIAL_BLOCKS:
            raise r.unknown(ch, SPECIAL_BLOCKS)
        desc, runs = SPECIAL_BLOCKS[tag]
        summary = desc
        parsed = None
        if tag == "chrono":
            summary = _check_chrono(r, ch)
        elif tag == "gauges":
            kinds = [str(g.tag) for g in r.children(ch, allowed=_GAUGES) if g.tag != "default"]
            summary = f"{len(kinds)} gauges ({', '.join(sorted(set(kinds)))})" if kinds else "no gauges"
        elif tag == "wavepaddles":
            from sphlink.waves.paddles import read_wavepaddles

            parsed = read_wavepaddles(r, ch)
            summary = ", ".join(f"{p.kind}{' + AWAS' if p.awas else ''} (mkbound {p.mkbound})" for p in parsed) \
                or "no paddles"
        out.append(SpecialBlock(tag, ch.sourceline, summary, runs, r.raw(ch), parsed))
    return tuple(out)
