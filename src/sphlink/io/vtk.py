"""VTK files for ParaView: particles as ``.vtu`` (meshio), surfaces as ``.vtp``, time series as ``.pvd``.

All files are written atomically (:mod:`sphlink.io.atomic`).
"""

from __future__ import annotations

import base64
from collections.abc import Mapping, Sequence
from pathlib import Path

import meshio
import numpy as np

from sphlink.io.atomic import atomic_path, write_text_atomic

__all__ = ["write_particles_vtu", "write_surface_vtp", "write_pvd"]


def write_particles_vtu(path: str | Path, pos: np.ndarray, fields: Mapping[str, np.ndarray]) -> None:
    """Particles as VTK_VERTEX cells with point data ``fields`` (scalars or 3-vectors)."""
    n = len(pos)
    cells = [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))]
    point_data = {k: np.ascontiguousarray(v) for k, v in fields.items()}
    mesh = meshio.Mesh(np.asarray(pos, dtype=np.float64), cells, point_data=point_data)
    with atomic_path(path) as tmp:
        meshio.write(str(tmp), mesh, file_format="vtu", binary=True, compression=None)


def _b64(arr: np.ndarray) -> str:
    raw = np.ascontiguousarray(arr).tobytes()
    header = np.array([len(raw)], dtype=np.uint32).tobytes()
    return base64.b64encode(header + raw).decode("ascii")


def write_surface_vtp(path: str | Path, verts: np.ndarray, tris: np.ndarray,
                      cell_data: Mapping[str, np.ndarray] | None = None) -> None:
    """A triangle surface as VTK PolyData XML (``.vtp``), binary-inline (base64)."""
    verts = np.asarray(verts, dtype=np.float64).reshape(-1, 3)
    tris = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
    offsets = np.arange(1, len(tris) + 1, dtype=np.int64) * 3
    cd = ""
    for name, vals in (cell_data or {}).items():
        vals = np.asarray(vals)
        typ = "Int32" if np.issubdtype(vals.dtype, np.integer) else "Float64"
        arr = vals.astype(np.int32 if typ == "Int32" else np.float64)
        cd += f'<DataArray type="{typ}" Name="{name}" format="binary">{_b64(arr)}</DataArray>'
    text = (
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt32">\n<PolyData>\n'
        f'<Piece NumberOfPoints="{len(verts)}" NumberOfPolys="{len(tris)}">\n'
        f'<Points><DataArray type="Float64" NumberOfComponents="3" format="binary">{_b64(verts)}'
        "</DataArray></Points>\n"
        f'<Polys><DataArray type="Int64" Name="connectivity" format="binary">{_b64(tris.ravel())}</DataArray>'
        f'<DataArray type="Int64" Name="offsets" format="binary">{_b64(offsets)}</DataArray></Polys>\n'
        f"<CellData>{cd}</CellData>\n"
        "</Piece>\n</PolyData>\n</VTKFile>\n"
    )
    write_text_atomic(path, text)


def write_pvd(path: str | Path, entries: Sequence[tuple[float, str]]) -> None:
    """A ParaView collection: ``entries`` = (time [s], file name relative to the .pvd)."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "<Collection>"]
    for t, f in entries:
        lines.append(f'<DataSet timestep="{t:.9g}" group="" part="0" file="{f}"/>')
    lines += ["</Collection>", "</VTKFile>", ""]
    write_text_atomic(path, "\n".join(lines))
