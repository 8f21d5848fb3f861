"""Range lists such as ``mkbound="0,2-3,10"`` (DualSPHysics' JRangeFilter syntax)."""

from __future__ import annotations

__all__ = ["parse_range_list", "format_range_list"]


def parse_range_list(text: str) -> tuple[int, ...]:
    """Parse ``"a,b-c,..."`` into the sorted tuple of unique non-negative integers it names.

    Raises :class:`ValueError` with a short reason for empty items, non-integers, negative
    values and reversed ranges such as ``5-3``.
    """
    if text is None or not text.strip():
        raise ValueError("empty range list")
    values: set[int] = set()
    for raw in text.split(","):
        item = raw.strip()
        if not item:
            raise ValueError(f"empty item in range list '{text}'")
        if "-" in item[1:]:
            lo_s, hi_s = item.split("-", 1) if not item.startswith("-") else (item, "")
            lo, hi = _int(lo_s, text), _int(hi_s, text)
            if hi < lo:
                raise ValueError(f"range '{item}' in '{text}' ends before it begins")
            values.update(range(lo, hi + 1))
        else:
            values.add(_int(item, text))
    return tuple(sorted(values))


def _int(s: str, text: str) -> int:
    s = s.strip()
    if not s.isdigit():
        raise ValueError(f"'{s}' in range list '{text}' is not a non-negative integer")
    return int(s)


def format_range_list(values: tuple[int, ...] | list[int]) -> str:
    """Inverse of :func:`parse_range_list` (compact ``a-b`` runs)."""
    vals = sorted(set(values))
    out: list[str] = []
    i = 0
    while i < len(vals):
        j = i
        while j + 1 < len(vals) and vals[j + 1] == vals[j] + 1:
            j += 1
        out.append(str(vals[i]) if i == j else f"{vals[i]}-{vals[j]}")
        i = j + 1
    return ",".join(out)
