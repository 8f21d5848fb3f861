"""Reading DualSPHysics XML with lxml: element filtering, typed attributes, located errors.

Conventions of DualSPHysics that apply everywhere:

* elements whose name starts with ``_`` are ignored (the "comment-out" convention);
* an element with ``active="false"`` is ignored;
* numeric attributes may be ``#``-expressions evaluated with the current variables
  (:mod:`sphlink.case.expr`).

Every problem raises :class:`~sphlink.errors.CaseError` naming the file, the line and the element.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from lxml import etree

from sphlink.case.expr import ExpressionError, evaluate
from sphlink.errors import CaseError

__all__ = ["XmlReader", "MISSING"]


class _Missing:
    def __repr__(self) -> str:  # pragma: no cover - debugging aid
        return "MISSING"


MISSING: Any = _Missing()

_TRUE = {"true", "1", "yes"}
_FALSE = {"false", "0", "no"}


class XmlReader:
    """Typed access to the elements of one XML file, with the file name for error messages."""

    def __init__(self, path: str | Path, variables: dict[str, float] | None = None) -> None:
        self.path = Path(path)
        self.file = str(path)
        self.variables: dict[str, float] = dict(variables or {})
        self.warnings: list[str] = []

    # ------------------------------------------------------------------ loading
    def parse(self) -> etree._Element:
        """Parse the file; a missing file or an XML syntax error becomes a CaseError."""
        if not self.path.is_file():
            raise CaseError("file not found", file=self.file)
        parser = etree.XMLParser(remove_comments=False, resolve_entities=False, no_network=True,
                                 huge_tree=False)
        try:
            tree = etree.parse(str(self.path), parser)
        except etree.XMLSyntaxError as exc:
            line = exc.position[0] if exc.position else None
            msg = str(exc.msg if hasattr(exc, "msg") else exc)
            raise CaseError(f"XML syntax error: {msg}", file=self.file, line=line) from None
        except OSError as exc:
            raise CaseError(f"cannot read file: {exc}", file=self.file) from None
        return tree.getroot()

    # ------------------------------------------------------------------ errors
    def error(self, el: etree._Element | None, message: str) -> CaseError:
        """A CaseError located at ``el``."""
        if el is None:
            return CaseError(message, file=self.file)
        return CaseError(message, file=self.file, line=el.sourceline, element=str(el.tag))

    def warn(self, el: etree._Element | None, message: str) -> None:
        line = f":{el.sourceline}" if el is not None else ""
        tag = f" <{el.tag}>" if el is not None else ""
        self.warnings.append(f"{self.file}{line}:{tag} {message}")

    # ------------------------------------------------------------------ elements
    @staticmethod
    def is_active(el: etree._Element) -> bool:
        if not isinstance(el.tag, str) or el.tag.startswith("_"):
            return False
        act = el.get("active")
        return act is None or act.strip().lower() not in _FALSE

    def children(self, el: etree._Element, allowed: Iterable[str] | None = None) -> Iterator[etree._Element]:
        """Active child elements; with ``allowed`` an unknown tag is an error."""
        allowed_set = set(allowed) if allowed is not None else None
        for ch in el:
            if not self.is_active(ch):
                continue
            if allowed_set is not None and ch.tag not in allowed_set:
                raise self.unknown(ch, allowed_set)
            yield ch

    def unknown(self, el: etree._Element, allowed: Iterable[str]) -> CaseError:
        allowed = sorted(allowed)
        close = difflib.get_close_matches(str(el.tag), allowed, n=1)
        hint = f" (did you mean <{close[0]}>?)" if close else ""
        parent = el.getparent()
        where = f" inside <{parent.tag}>" if parent is not None else ""
        return self.error(el, f"unknown element{where}{hint}")

    def child(self, el: etree._Element, tag: str, required: bool = False) -> etree._Element | None:
        """The first active child named ``tag`` (error if required and absent)."""
        for ch in self.children(el):
            if ch.tag == tag:
                return ch
        if required:
            raise self.error(el, f"missing required element <{tag}>")
        return None

    def all_children(self, el: etree._Element, tag: str) -> list[etree._Element]:
        return [ch for ch in self.children(el) if ch.tag == tag]

    # ------------------------------------------------------------------ attributes
    def text_attr(self, el: etree._Element, name: str, default: Any = MISSING) -> Any:
        val = el.get(name)
        if val is None:
            if default is MISSING:
                raise self.error(el, f"missing attribute '{name}'")
            return default
        return val.strip()

    def number(self, el: etree._Element, name: str, default: Any = MISSING, *, positive: bool = False,
               nonnegative: bool = False) -> Any:
        """A float attribute (plain number or ``#``-expression)."""
        raw = el.get(name)
        if raw is None:
            if default is MISSING:
                raise self.error(el, f"missing attribute '{name}'")
            return default
        value = self.to_number(el, name, raw)
        if positive and not value > 0:
            raise self.error(el, f"attribute {name}=\"{raw.strip()}\" must be > 0")
        if nonnegative and value < 0:
            raise self.error(el, f"attribute {name}=\"{raw.strip()}\" must be >= 0")
        return value

    def to_number(self, el: etree._Element, name: str, raw: str) -> float:
        s = raw.strip()
        try:
            if s.startswith("#"):
                value = evaluate(s[1:], self.variables)
            else:
                value = float(s)
        except ExpressionError as exc:
            raise self.error(el, f"attribute {name}=\"{s}\": {exc}") from None
        except ValueError:
            raise self.error(el, f"attribute {name}=\"{s}\" is not a number") from None
        if not math.isfinite(value):
            raise self.error(el, f"attribute {name}=\"{s}\" is not a finite number")
        return value

    def integer(self, el: etree._Element, name: str, default: Any = MISSING, *, nonnegative: bool = False) -> Any:
        raw = el.get(name)
        if raw is None:
            if default is MISSING:
                raise self.error(el, f"missing attribute '{name}'")
            return default
        v = self.to_number(el, name, raw)
        if v != int(v):
            raise self.error(el, f"attribute {name}=\"{raw.strip()}\" must be an integer")
        if nonnegative and v < 0:
            raise self.error(el, f"attribute {name}=\"{raw.strip()}\" must be >= 0")
        return int(v)

    def boolean(self, el: etree._Element, name: str, default: Any = MISSING) -> Any:
        raw = el.get(name)
        if raw is None:
            if default is MISSING:
                raise self.error(el, f"missing attribute '{name}'")
            return default
        s = raw.strip().lower()
        if s in _TRUE:
            return True
        if s in _FALSE:
            return False
        raise self.error(el, f"attribute {name}=\"{raw.strip()}\" is not a boolean (true/false/1/0)")

    def vec3(self, el: etree._Element, default: tuple[float, float, float] | Any = MISSING,
             names: tuple[str, str, str] = ("x", "y", "z")) -> tuple[float, float, float]:
        """Attributes x, y, z; a missing component takes the default's (or is an error)."""
        out = []
        for i, n in enumerate(names):
            d = MISSING if default is MISSING else default[i]
            out.append(self.number(el, n, d))
        return (out[0], out[1], out[2])

    def value(self, el: etree._Element, default: Any = MISSING, **kw: Any) -> Any:
        """Shorthand for the very common ``<tag value="..."/>``."""
        return self.number(el, "value", default, **kw)

    def child_value(self, el: etree._Element, tag: str, default: Any = MISSING, **kw: Any) -> Any:
        ch = self.child(el, tag)
        if ch is None:
            if default is MISSING:
                raise self.error(el, f"missing required element <{tag}>")
            return default
        return self.value(ch, default, **kw)

    def child_vec3(self, el: etree._Element, tag: str, default: Any = MISSING) -> Any:
        ch = self.child(el, tag)
        if ch is None:
            if default is MISSING:
                raise self.error(el, f"missing required element <{tag}>")
            return default
        return self.vec3(ch, default if default is not MISSING and default is not None else MISSING)

    def text(self, el: etree._Element) -> str:
        """The element's own text, stripped (``<boxfill>solid</boxfill>`` -> ``solid``)."""
        return (el.text or "").strip()

    # ------------------------------------------------------------------ raw tree
    def raw(self, el: etree._Element) -> dict[str, Any]:
        """A raw but filtered (``_`` and inactive elements removed) copy of a subtree.

        Used for blocks parsed now and run by later versions, so that ``check`` can report them.
        """
        return {
            "tag": str(el.tag),
            "line": el.sourceline,
            "attrs": {k: v for k, v in el.attrib.items()},
            "text": self.text(el),
            "children": [self.raw(c) for c in self.children(el)],
        }
