"""One signal catalogue (core/signals.py): the design doc prints it, every packaged plugin
declares shared signals exactly as it does, and no module spells a shared signal again.

References: ``vortexhub.core.signals.catalogue_table()`` for docs/design.md §3; the catalogue's
unit, shape, frame and dtype for every plugin of every packaged scenario.
"""

import ast
import re
from pathlib import Path

import pytest

from vortexhub.core.config import load_scenario, packaged_scenarios
from vortexhub.core.signals import CATALOGUE, PATTERNS, catalogue_table
from vortexhub.runner import build_bus

ROOT = Path(__file__).resolve().parents[2]
_PATTERNS = {re.compile("^" + re.escape(p).replace(re.escape("<system>"), "[^/]+")
                        .replace(re.escape("<surface>"), "[^/]+") + "$"): spec
             for p, spec in PATTERNS.items()}


def _declared(name: str):
    """(unit, shape or None for 'n', frame) of a shared signal, or None if not shared."""
    if name in CATALOGUE:
        s = CATALOGUE[name]
        return s.unit, s.shape, s.frame, s.dtype
    for rx, (unit, shape, frame, _doc) in _PATTERNS.items():
        if rx.match(name):
            return unit, shape, frame, "float64"
    return None


def test_design_doc_prints_the_catalogue():
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- catalogue:begin -->\n(.*?)\n<!-- catalogue:end -->", text, re.S)
    assert block, "docs/design.md §3 must hold the catalogue between its markers"
    assert block.group(1).strip() == catalogue_table().strip()


@pytest.mark.parametrize("name", sorted(packaged_scenarios()))
def test_packaged_plugins_declare_shared_signals_as_the_catalogue(name):
    bus = build_bus(load_scenario(name))
    wrong = []
    for plugin, spec in bus.specs.items():
        for sig in [*spec.inputs, *spec.outputs]:
            want = _declared(sig.name)
            if want is None:
                continue
            unit, shape, frame, dtype = want
            shape_ok = len(sig.shape) == len(shape) and all(
                d == "n" or d == got for d, got in zip(shape, sig.shape, strict=True))
            if (sig.unit, sig.frame, sig.dtype) != (unit, frame, dtype) or not shape_ok:
                wrong.append(f"{plugin}: {sig.name} {sig.unit} {sig.shape} {sig.frame} "
                             f"{sig.dtype}, catalogue {unit} {shape} {frame} {dtype}")
    assert wrong == []


def _literal_signal_names(path: Path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id == "Signal" and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)):
            yield node.args[0].value, node.lineno


def test_no_module_spells_a_shared_signal_again():
    """Producers and consumers import the declaration (``shared``); a literal
    ``Signal("aero/force_B", ...)`` outside core/signals.py is a second home."""
    files = [p for p in [*(ROOT / "core").rglob("*.py"), *(ROOT / "plugins").rglob("*.py")]
             if p.name != "signals.py" or p.parent.name != "core"]
    again = [f"{p.relative_to(ROOT)}:{line}: {name}" for p in files
             for name, line in _literal_signal_names(p) if _declared(name) is not None]
    assert again == []
