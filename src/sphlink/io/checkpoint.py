"""Checkpoint files: everything a run needs to continue bit for bit, in one ``.npz`` per checkpoint.

A checkpoint is a flat mapping ``name -> numpy array`` (the state of every part of the run, each part under
its own prefix, e.g. ``solver/pos``, ``engine/qpos``) plus a JSON header (``meta``: format and sphlink
versions, the case's fingerprint, the run options, the output bookkeeping). Both go into one uncompressed
NumPy ``.npz`` (a zip archive: CRC-checked members), written to a temporary file beside the target, flushed to
disk and renamed into place, so a run killed at any moment leaves the previous checkpoint or the new one,
never a torn file. The header also holds the SHA-256 of every array: a file altered after it was written
(a copy gone wrong, a disk error) is refused on reading, as is a truncated one.

Files are ``<outdir>/restart/Checkpoint_<step>.npz``; :func:`write_checkpoint` keeps the newest ``KEEP`` and
:func:`newest_checkpoint` reads the newest valid one, falling back to the older one with a warning.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sphlink.errors import CaseError
from sphlink.io.atomic import atomic_path

__all__ = ["FORMAT", "KEEP", "Checkpoint", "CheckpointError", "checkpoint_dir", "list_checkpoints",
           "newest_checkpoint", "read_checkpoint", "write_checkpoint", "subtree", "prefixed"]

#: Version of the checkpoint layout (bumped when a reader could misread an older file).
FORMAT = 1
#: Checkpoints kept in a run folder (the newest ones).
KEEP = 2
_META = "__meta__"
_NAME = re.compile(r"^Checkpoint_(\d+)\.npz$")


class CheckpointError(CaseError):
    """A checkpoint that cannot be used (missing, corrupt, truncated, or from another case or version)."""


@dataclass
class Checkpoint:
    """A checkpoint read back: its header, its arrays and where it came from."""

    meta: dict[str, Any]
    arrays: dict[str, np.ndarray]
    path: Path
    warnings: list[str] = field(default_factory=list)  #: newer checkpoints that could not be used, and why


def checkpoint_dir(outdir: str | Path) -> Path:
    """The folder of a run's checkpoints."""
    return Path(outdir) / "restart"


def _digest(arr: np.ndarray) -> str:
    h = hashlib.sha256()
    h.update(f"{arr.dtype.str}{arr.shape}".encode())
    h.update(np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def prefixed(prefix: str, arrays: dict[str, Any]) -> dict[str, np.ndarray]:
    """``arrays`` with every name under ``prefix/`` (values turned into arrays)."""
    return {f"{prefix}/{k}": np.asarray(v) for k, v in arrays.items()}


def subtree(arrays: dict[str, np.ndarray], prefix: str) -> dict[str, np.ndarray]:
    """The arrays under ``prefix/``, with the prefix removed."""
    p = prefix + "/"
    return {k[len(p):]: v for k, v in arrays.items() if k.startswith(p)}


def list_checkpoints(outdir: str | Path) -> list[Path]:
    """The checkpoint files of a run folder, oldest first."""
    d = checkpoint_dir(outdir)
    if not d.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in d.iterdir() if (m := _NAME.match(p.name))]
    return [p for _, p in sorted(found)]


def write_checkpoint(outdir: str | Path, step: int, meta: dict[str, Any], arrays: dict[str, np.ndarray],
                     keep: int = KEEP) -> Path:
    """Write ``Checkpoint_<step>.npz`` atomically into ``outdir/restart`` and delete all but the newest
    ``keep``; return its path."""
    path = checkpoint_dir(outdir) / f"Checkpoint_{int(step):09d}.npz"
    arrays = {k: np.asarray(v) for k, v in arrays.items()}
    for k, v in arrays.items():
        if v.dtype == object:
            raise TypeError(f"checkpoint array {k!r} has dtype object")
    head = dict(meta, format=FORMAT, digests={k: _digest(v) for k, v in arrays.items()})
    blob = np.frombuffer(json.dumps(head, allow_nan=True).encode(), dtype=np.uint8)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **{_META: blob}, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
    for old in list_checkpoints(outdir)[:-keep] if keep > 0 else []:
        old.unlink(missing_ok=True)
    return path


def read_checkpoint(path: str | Path) -> Checkpoint:
    """Read and verify one checkpoint file.

    Raises:
        CheckpointError: the file is missing, not a checkpoint, truncated or corrupt (naming the file).
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            names = list(z.files)
            if _META not in names:
                raise CheckpointError("not a sphlink checkpoint (no header)", file=str(path))
            meta = json.loads(bytes(z[_META]).decode())
            arrays = {k: z[k] for k in names if k != _META}
    except CheckpointError:
        raise
    except FileNotFoundError:
        raise CheckpointError("checkpoint file not found", file=str(path)) from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, KeyError, json.JSONDecodeError,
            UnicodeDecodeError) as exc:
        raise CheckpointError(f"unreadable checkpoint (truncated or corrupt): {exc}", file=str(path)) from None
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint format {meta.get('format')!r}, this sphlink reads format {FORMAT}",
                              file=str(path))
    digests = meta.get("digests", {})
    if set(digests) != set(arrays):
        raise CheckpointError("corrupt checkpoint: its arrays do not match its header", file=str(path))
    for k, v in arrays.items():
        if _digest(v) != digests[k]:
            raise CheckpointError(f"corrupt checkpoint: array {k!r} fails its checksum", file=str(path))
    return Checkpoint(meta=meta, arrays=arrays, path=path)


def newest_checkpoint(outdir: str | Path) -> Checkpoint:
    """The newest checkpoint of ``outdir`` that reads back whole; the reasons newer ones were skipped are in
    its ``warnings``.

    Raises:
        CheckpointError: the folder has no checkpoint, or none that can be read.
    """
    files = list_checkpoints(outdir)
    if not files:
        raise CheckpointError("no checkpoint to restart from (a run writes them in restart/ at its end, on "
                              "Ctrl-C or SIGTERM, and every --checkpoint-every)", file=str(checkpoint_dir(outdir)))
    skipped: list[str] = []
    for path in reversed(files):
        try:
            ck = read_checkpoint(path)
        except CheckpointError as exc:
            skipped.append(str(exc))
            continue
        ck.warnings = [f"{w}; restarting from the previous checkpoint {ck.path.name}" for w in skipped]
        return ck
    raise CheckpointError("no usable checkpoint: " + "; ".join(skipped), file=str(checkpoint_dir(outdir)))
