"""The study's record and tables, rewritten whole and atomically after every case.

``results.json`` is the record a re-run reads: every case's outcome (status, error, figures,
wall times, run folder) with the case's key. ``results.csv`` and ``results.parquet`` are the
table made from it, one row per case of the study, in the study's order:

``case_id``, the parameters, ``repeat`` (with repeats), the figures, ``<figure>_ref`` and
``<figure>_err`` (relative, (model - reference) / reference) where the study names reference
data and a reference row lies at the case's parameter value, ``status`` (``ok``, ``failed`` or
``pending``), ``run_status`` (summary.json's ``OK``/``WARNING``/``TERMINATE``/``FAILED``),
``error``, ``wall_s`` (the case, process start included [s]), ``run_wall_s`` (the run itself
[s]), ``threads`` (numba threads), ``host``, ``run_dir`` and ``case_key``.

Each file is written to ``<name>.tmp`` and renamed over the old one, so a reader (or a study
killed mid-write) only ever sees a whole table. A value that is not a number, a boolean or a
string (a list) is written as JSON text.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vortexhub.study.cases import Case
from vortexhub.study.schema import Study

__all__ = ["RECORD", "TABLE_CSV", "TABLE_PARQUET", "load_record", "table_rows", "write_all"]

RECORD, TABLE_CSV, TABLE_PARQUET = "results.json", "results.csv", "results.parquet"


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def load_record(folder: Path) -> dict[str, dict]:
    """The outcomes of a previous sweep of this study folder (``{}`` if none), by case id."""
    path = folder / RECORD
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}  # unreadable (never a half-written one): every case runs again
    cases = data.get("cases") if isinstance(data, dict) else None
    return {str(k): v for k, v in cases.items() if isinstance(v, dict)} if isinstance(
        cases, dict) else {}


def _figure_names(study: Study, record: dict[str, dict], cases: Sequence[Case]) -> list[str]:
    if study.figures is not None:
        return list(study.figures)
    names: dict[str, None] = {}
    for case in cases:
        for key, value in (record.get(case.id, {}).get("figures") or {}).items():
            if value is None or (isinstance(value, int | float) and not isinstance(value, bool)):
                names[key] = None
    return list(names)


def _ref_at(reference: dict[float, dict[str, float]] | None, x: Any) -> dict[str, float]:
    if not reference or not isinstance(x, int | float) or isinstance(x, bool):
        return {}
    for rx, row in reference.items():
        if math.isclose(rx, float(x), rel_tol=1e-9, abs_tol=1e-9):
            return row
    return {}


def table_rows(study: Study, cases: Sequence[Case], record: dict[str, dict],
               reference: dict[float, dict[str, float]] | None = None) -> list[dict[str, Any]]:
    """One row per case (see the module doc); ``reference`` maps x to ``{figure: value}``."""
    figures = _figure_names(study, record, cases)
    ref_figs = list(study.reference.figures) if study.reference is not None else []
    rows = []
    for case in cases:
        out = record.get(case.id)
        if out is not None and out.get("key") != case.key:
            out = None  # an outcome of other settings: pending again
        got = (out or {}).get("figures") or {}
        row: dict[str, Any] = {"case_id": case.id, **case.params}
        if study.repeats > 1:
            row["repeat"] = case.repeat
        for name in figures:
            row[name] = got.get(name)
        if study.reference is not None:
            ref = _ref_at(reference, case.params.get(study.reference.parameter))
            for name in ref_figs:
                value, rv = got.get(name), ref.get(name)
                row[f"{name}_ref"] = rv
                row[f"{name}_err"] = (value / rv - 1.0 if isinstance(value, int | float)
                                      and rv not in (None, 0.0) else None)
        row.update({
            "status": (out or {}).get("status", "pending"),
            "run_status": (out or {}).get("run_status", ""),
            "error": (out or {}).get("error", ""),
            "wall_s": (out or {}).get("wall_s"),
            "run_wall_s": (out or {}).get("run_wall_s"),
            "threads": (out or {}).get("threads"),
            "host": (out or {}).get("host", ""),
            "run_dir": (out or {}).get("run_dir", ""),
            "case_key": case.key,
        })
        rows.append(row)
    return rows


def _cell(value: Any) -> Any:
    if value is None or isinstance(value, bool | int | float | str):
        return "" if value is None else value
    return json.dumps(value, separators=(",", ":"))


def _csv_bytes(rows: list[dict]) -> bytes:
    buf = io.StringIO(newline="")
    if rows:
        writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _cell(v) for k, v in row.items()})
    return buf.getvalue().encode("utf-8")


def _column(values: list[Any]):
    import pyarrow as pa

    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(values, type=pa.bool_())
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.array(values, type=pa.int64())
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pa.array([None if v is None else float(v) for v in values], type=pa.float64())
    return pa.array([None if v is None else (v if isinstance(v, str) else
                                             json.dumps(v, separators=(",", ":")))
                     for v in values], type=pa.string())


def _parquet_bytes(rows: list[dict]) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = list(rows[0]) if rows else ["case_id"]
    table = pa.table({n: _column([r.get(n) for r in rows]) for n in names})
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return sink.getvalue().to_pybytes()


def write_all(folder: Path, study: Study, cases: Sequence[Case], record: dict[str, dict],
              reference: dict[float, dict[str, float]] | None = None) -> list[dict[str, Any]]:
    """Write ``results.json``, ``results.csv`` and ``results.parquet``; return the rows."""
    payload = {"study": study.folder_name, "file": str(study.path or ""),
               "scenario": study.scenario, "cases": record}
    _atomic_write(folder / RECORD, (json.dumps(payload, indent=1, allow_nan=False,
                                               default=str) + "\n").encode("utf-8"))
    rows = table_rows(study, cases, record, reference)
    _atomic_write(folder / TABLE_CSV, _csv_bytes(rows))
    _atomic_write(folder / TABLE_PARQUET, _parquet_bytes(rows))
    return rows
