"""Thin writers of VTK XML files for ParaView, over pyevtk.

>>> write_points("out/particles_000010", xyz, {"sigma": s, "gamma": g})     # doctest: +SKIP
PosixPath('out/particles_000010.vtu')
>>> write_segments("out/lines_000010", seg, cell_data={"gamma": gam})       # doctest: +SKIP
>>> pvd = PvdCollection("out/particles.pvd"); pvd.add("out/particles_000010.vtu", 0.02)
...                                                                         # doctest: +SKIP

Every writer takes a path without extension (pyevtk adds ``.vtu``) and returns the file
written. Data arrays are by name: shape ``(n,)`` for scalars, ``(n, 3)`` for vectors (written
as 3-component arrays). pyevtk cannot write an empty data set, so zero points or zero cells
give a valid empty ``.vtu`` written here, with the same array names (vtk reads it; meshio 5.3
reads no mesh without cells, so the ``vtk`` plugin writes no empty particle file). Nothing
here knows the bus; coordinates are written as given.

Field data (``time`` [s], ``tick``) goes where VTK's own writers put it, in the data set
element before its ``Piece``: pyevtk writes it inside the ``Piece``, where meshio refuses it
(``Unknown tag 'FieldData'``), so :func:`_standard_header` moves it. A ``note`` (the frame and
units, say) is written as an XML comment after the declaration; readers skip it.

Lines and polylines go through ``pyevtk.hl.unstructuredGridToVTK`` with explicit VTK_LINE /
VTK_POLY_LINE cells rather than pyevtk's ``linesToVTK``/``polyLinesToVTK``, which (pyevtk
1.6) write a float ``NumberOfCells`` and a cell-type array of the wrong length.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

__all__ = ["PvdCollection", "write_points", "write_polylines", "write_quads", "write_segments"]

VTK_LINE = 3
VTK_POLY_LINE = 4
VTK_QUAD = 9


def _c(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _data(arrays: Mapping[str, np.ndarray] | None, n: int, what: str) -> dict | None:
    """pyevtk's form: scalars as contiguous 1-D arrays, vectors as 3-tuples of them."""
    if not arrays:
        return None
    out = {}
    for name, a in arrays.items():
        a = np.asarray(a, dtype=np.float64)
        if a.shape == (n,):
            out[name] = _c(a)
        elif a.shape == (n, 3):
            out[name] = (_c(a[:, 0]), _c(a[:, 1]), _c(a[:, 2]))
        else:
            raise ValueError(f"{what} array {name!r}: expected shape ({n},) or ({n}, 3), "
                             f"got {a.shape}")
    return out


def _field(field_data: Mapping[str, float] | None) -> dict | None:
    if not field_data:
        return None
    return {k: np.atleast_1d(np.asarray(v, dtype=np.float64)) for k, v in field_data.items()}


def _prepare(path) -> str:
    path = Path(path)
    if path.suffix == ".vtu":
        path = path.with_suffix("")
    path.parent.mkdir(parents=True, exist_ok=True)
    return str(path)


def _comment(note: str | None) -> str:
    return "" if not note else "<!-- " + note.replace("--", "- -") + " -->\n"


_FIELD = re.compile(rb"<FieldData>.*?</FieldData>\s*", re.S)


def _standard_header(out: Path, note: str | None) -> Path:
    """Move pyevtk's ``FieldData`` before the ``Piece`` and add the note (header text only).

    Appended-data offsets count from the start of the appended block, so moving XML in the
    header before it leaves them valid.
    """
    raw = out.read_bytes()
    cut = raw.find(b"<AppendedData")
    head, tail = (raw, b"") if cut < 0 else (raw[:cut], raw[cut:])
    field = _FIELD.search(head)
    if field is not None:
        head = head[:field.start()] + head[field.end():]
        grid = head.index(b"<UnstructuredGrid>") + len(b"<UnstructuredGrid>")
        head = head[:grid] + b"\n" + field.group(0).rstrip() + head[grid:]
    if note:
        decl = head.index(b"?>") + 2
        head = head[:decl] + b"\n" + _comment(note).rstrip().encode() + head[decl:]
    out.write_bytes(head + tail)
    return out


def _empty_vtu(path: str, point_data=None, cell_data=None, field_data=None,
               note: str | None = None) -> Path:
    """A valid, empty unstructured grid with the given array names (ASCII XML)."""

    def arrays(tag, data):
        if not data:
            return ""
        rows = "".join(
            f'<DataArray type="Float64" Name="{k}" NumberOfComponents="'
            f'{3 if np.ndim(v) == 2 else 1}" format="ascii"> </DataArray>' for k, v in data.items())
        return f"<{tag}>{rows}</{tag}>"

    fields = "".join(
        f'<DataArray type="Float64" Name="{k}" NumberOfTuples="{v.size}" format="ascii">'
        f'{" ".join(map(repr, v.tolist()))}</DataArray>'
        for k, v in (_field(field_data) or {}).items())
    text = (
        '<?xml version="1.0"?>\n' + _comment(note) +
        '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt64">\n<UnstructuredGrid>\n'
        + (f"<FieldData>{fields}</FieldData>\n" if fields else "") +
        '<Piece NumberOfPoints="0" NumberOfCells="0">\n'
        '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">'
        " </DataArray></Points>\n"  # a blank, not nothing: meshio reads the text
        '<Cells><DataArray type="Int64" Name="connectivity" format="ascii"> </DataArray>'
        '<DataArray type="Int64" Name="offsets" format="ascii"> </DataArray>'
        '<DataArray type="UInt8" Name="types" format="ascii"> </DataArray></Cells>\n'
        f"{arrays('PointData', point_data)}{arrays('CellData', cell_data)}\n"
        "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")
    out = Path(path + ".vtu")
    out.write_text(text)
    return out


def _check_xyz(points, what: str) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{what}: expected shape (n, 3), got {p.shape}")
    return p


def write_points(path, points, point_data=None, field_data=None, note=None) -> Path:
    """A point cloud (one vertex cell per point), ``pyevtk.hl.pointsToVTK``.

    Parameters
    ----------
    path : str or Path
        Output path without extension.
    points : array_like, shape (n, 3)
        Coordinates [m].
    point_data : dict, optional
        Name -> array of shape (n,) or (n, 3).
    field_data : dict, optional
        Name -> scalar attached to the whole data set (e.g. ``time``).
    note : str, optional
        Written as an XML comment (the frame and units of the arrays).
    """
    from pyevtk.hl import pointsToVTK

    p = _check_xyz(points, "points")
    path = _prepare(path)
    data = _data(point_data, len(p), "point")
    if len(p) == 0:
        return _empty_vtu(path, point_data=point_data, field_data=field_data, note=note)
    return _standard_header(Path(pointsToVTK(path, _c(p[:, 0]), _c(p[:, 1]), _c(p[:, 2]),
                                             data=data, fieldData=_field(field_data))), note)


def write_segments(path, segments, cell_data=None, field_data=None, note=None) -> Path:
    """Independent line segments, one VTK_LINE cell per segment.

    Parameters
    ----------
    segments : array_like, shape (m, 2, 3)
        Segment end points [m].
    cell_data : dict, optional
        Name -> array of shape (m,) or (m, 3).
    """
    s = np.asarray(segments, dtype=np.float64)
    if s.ndim != 3 or s.shape[1:] != (2, 3):
        raise ValueError(f"segments: expected shape (m, 2, 3), got {s.shape}")
    path = _prepare(path)
    cells = _data(cell_data, len(s), "cell")
    if len(s) == 0:
        return _empty_vtu(path, cell_data=cell_data, field_data=field_data, note=note)
    m = len(s)
    return _cells(path, s.reshape(-1, 3), np.arange(2 * m, dtype=np.int64),
                  2 * np.arange(1, m + 1, dtype=np.int64), np.full(m, VTK_LINE, np.uint8),
                  cells, None, field_data, note)


def write_polylines(path, points, points_per_line, cell_data=None, point_data=None,
                    field_data=None, note=None) -> Path:
    """Polylines through consecutive points, one VTK_POLY_LINE cell per line.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        All vertices, line after line [m].
    points_per_line : array_like of int, shape (m,)
        Vertices of each polyline (sums to n).
    """
    p = _check_xyz(points, "points")
    ppl = np.ascontiguousarray(points_per_line, dtype=np.int64)
    if ppl.sum() != len(p):
        raise ValueError(f"points_per_line sums to {ppl.sum()}, but there are {len(p)} points")
    path = _prepare(path)
    cells = _data(cell_data, len(ppl), "cell")
    pts = _data(point_data, len(p), "point")
    if len(ppl) == 0:
        return _empty_vtu(path, point_data=point_data, cell_data=cell_data,
                          field_data=field_data, note=note)
    if np.any(ppl < 2):
        raise ValueError("points_per_line: every polyline needs at least 2 points")
    return _cells(path, p, np.arange(len(p), dtype=np.int64), np.cumsum(ppl),
                  np.full(len(ppl), VTK_POLY_LINE, np.uint8), cells, pts, field_data, note)


def write_quads(path, vertices, quads, cell_data=None, point_data=None, field_data=None,
                note=None) -> Path:
    """Quadrilateral cells (panels), ``pyevtk.hl.unstructuredGridToVTK`` with VTK_QUAD.

    Parameters
    ----------
    vertices : array_like, shape (n, 3)
        [m].
    quads : array_like of int, shape (m, 4)
        Vertex indices of each quad, counter-clockwise seen from the normal.
    """
    v = _check_xyz(vertices, "vertices")
    q = np.asarray(quads, dtype=np.int64)
    if q.ndim != 2 or q.shape[1] != 4:
        raise ValueError(f"quads: expected shape (m, 4), got {q.shape}")
    if q.size and (q.min() < 0 or q.max() >= len(v)):
        raise ValueError(f"quads: vertex indices must be in [0, {len(v)})")
    path = _prepare(path)
    cells = _data(cell_data, len(q), "cell")
    pts = _data(point_data, len(v), "point")
    if len(q) == 0 or len(v) == 0:
        return _empty_vtu(path, point_data=point_data, cell_data=cell_data,
                          field_data=field_data, note=note)
    offsets = np.arange(1, len(q) + 1, dtype=np.int64) * 4
    types = np.full(len(q), VTK_QUAD, dtype=np.uint8)
    return _cells(path, v, np.ascontiguousarray(q.ravel()), offsets, types, cells, pts,
                  field_data, note)


def _cells(path, points, connectivity, offsets, types, cells, pts, field_data, note) -> Path:
    from pyevtk.hl import unstructuredGridToVTK

    return _standard_header(Path(unstructuredGridToVTK(
        path, _c(points[:, 0]), _c(points[:, 1]), _c(points[:, 2]), connectivity, offsets,
        types, cellData=cells, pointData=pts, fieldData=_field(field_data))), note)


class PvdCollection:
    """A ParaView time series (``.pvd``), rewritten whole on every :meth:`add`.

    Rewriting keeps the file valid at every moment, so a run that stops early (or is still
    running) leaves a collection ParaView can open; pyevtk's ``VtkGroup`` writes it.

    Parameters
    ----------
    path : str or Path
        The ``.pvd`` file.
    """

    def __init__(self, path):
        self.path = Path(path).with_suffix(".pvd")
        self.entries: list[tuple[str, float, int, str]] = []

    def add(self, file, t_s: float, part: int = 0, name: str = "") -> None:
        """Register ``file`` at simulation time ``t_s`` [s] and rewrite the collection."""
        self.entries.append((str(file), float(t_s), int(part), name))
        self.save()

    def save(self) -> Path:
        """Write the collection (relative file names)."""
        from pyevtk.vtk import VtkGroup

        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_name(self.path.stem + ".tmp")
        group = VtkGroup(str(tmp))  # writes tmp.pvd next to the data files
        for file, t, part, name in self.entries:
            group.addFile(file, sim_time=t, part=str(part), name=name)
        group.save()
        os.replace(str(tmp) + ".pvd", self.path)
        return self.path
