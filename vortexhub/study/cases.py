"""A study's cases: the design expanded into parameter values, ids and ``--set`` overrides.

- ``grid``: the product of every parameter's values, the first parameter varying slowest
  (``itertools.product`` order);
- ``zip``: the i-th value of every parameter together (lists of one length);
- ``lhs``: ``samples`` points of a Latin hypercube over the parameters' ``bounds``,
  ``scipy.stats.qmc.LatinHypercube(d, seed=seed)`` scaled by ``qmc.scale`` (the same points
  for the same seed, whatever the machine).

Each point is run ``repeats`` times. A case's id is its folder name, made from its values
(``alpha_deg-4.2``, ``J-0.4_rpm-9200``, ``..._r1`` for the repeats after the first), so it does
not change when values are added to a list; where that name would be unusable (a value that is
a list or a string with other characters, over 100 characters, or two cases of one name) it is
``case-<index>-<10 hex digits of the values' hash>``. A case's ``key`` is a hash of everything
that makes its run (the scenario as the study names it, the study's ``set``, the case's
overrides): a finished case is
skipped on a re-run only while its key is unchanged.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
from dataclasses import dataclass, field
from typing import Any

from vortexhub.study.schema import Study

__all__ = ["Case", "case_id", "expand", "override_text", "points"]

_SAFE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$")
MAX_ID = 100


@dataclass(frozen=True)
class Case:
    """One run of a study.

    Attributes
    ----------
    index : int
        Position in the study's expansion (0, 1, ...).
    id : str
        The run folder's name inside the study folder.
    params : dict
        Parameter name -> value.
    repeat : int
        0 for the first run of these values, 1, 2, ... for the repeats.
    overrides : list of str
        ``--set`` overrides of the run: the study's ``set``, then the parameters, then the
        ``repeat_key``.
    key : str
        Hash of the scenario and the overrides (what the run depends on).
    """

    index: int
    id: str
    params: dict[str, Any]
    repeat: int = 0
    overrides: list[str] = field(default_factory=list)
    key: str = ""


def points(study: Study) -> list[dict[str, Any]]:
    """The parameter values of every point of the design (before repeats)."""
    names = list(study.parameters)
    params = [study.parameters[n] for n in names]
    if study.design == "grid":
        combos = itertools.product(*(p.grid_values() for p in params))
        return [dict(zip(names, combo, strict=True)) for combo in combos]
    if study.design == "zip":
        return [dict(zip(names, combo, strict=True))
                for combo in zip(*(p.grid_values() for p in params), strict=True)]
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=len(params), seed=study.seed).random(study.samples)
    lows = [p.bounds[0] for p in params]
    highs = [p.bounds[1] for p in params]
    scaled = qmc.scale(unit, lows, highs)
    return [{n: float(v) for n, v in zip(names, row, strict=True)} for row in scaled]


def _value_text(value: Any) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.10g}"
    if isinstance(value, int | str):
        return str(value)
    return json.dumps(value, separators=(",", ":"))


def _hash(payload: Any, n: int = 10) -> str:
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha1(text.encode()).hexdigest()[:n]


def case_id(params: dict[str, Any], repeat: int = 0) -> str:
    """The readable id ``name-value_name-value[_r<repeat>]``; '' if it cannot be a folder name."""
    text = "_".join(f"{k}-{_value_text(v)}" for k, v in params.items())
    if repeat:
        text += f"_r{repeat}"
    return text if len(text) <= MAX_ID and _SAFE.match(text) else ""


def override_text(key: str, value: Any) -> str:
    """``key=value`` with the value written as JSON (which the override parser reads as YAML)."""
    return f"{key}={json.dumps(value)}"


def expand(study: Study) -> list[Case]:
    """Every case of the study, in order (points, each ``repeats`` times)."""
    found: list[tuple[dict, int]] = [(p, r) for p in points(study) for r in range(study.repeats)]
    ids = [case_id(p, r) for p, r in found]
    taken: dict[str, int] = {}
    for i in ids:
        taken[i] = taken.get(i, 0) + 1
    cases = []
    for index, ((params, repeat), cid) in enumerate(zip(found, ids, strict=True)):
        if not cid or taken[cid] > 1:
            cid = f"case-{index:04d}-{_hash([params, repeat])}"
        overrides = [*study.set,
                     *(override_text(study.parameters[n].key, v) for n, v in params.items())]
        if study.repeat_key:
            overrides.append(override_text(study.repeat_key, repeat))
        key = _hash({"scenario": study.scenario, "overrides": overrides}, 16)
        cases.append(Case(index, cid, dict(params), repeat, overrides, key))
    return cases
