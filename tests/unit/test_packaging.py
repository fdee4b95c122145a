"""The wheel holds the whole package: every module and data file of core/, plugins/, adapters/,
configs/ and vortexhub/, under the one import name ``vortexhub``, with the CLI and the plugin
entry points. Built with ``pip wheel --no-deps`` from a copy of the source tree (about 5 s).
"""

from __future__ import annotations

import configparser
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
TREES = {"core": "vortexhub/core", "plugins": "vortexhub/plugins",
         "adapters": "vortexhub/adapters", "configs": "vortexhub/configs",
         "vortexhub": "vortexhub"}
SKIP_PARTS = {"__pycache__", ".pytest_cache", ".ruff_cache"}
SKIP_SUFFIXES = {".pyc", ".nbi", ".nbc"}


def source_files(folder: Path) -> list[Path]:
    """Files a user of the installed package may need (no caches)."""
    return sorted(p for p in folder.rglob("*") if p.is_file()
                  and not SKIP_PARTS.intersection(p.relative_to(folder).parts)
                  and p.suffix not in SKIP_SUFFIXES)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> zipfile.ZipFile:
    src = tmp_path_factory.mktemp("src")
    for name in ["pyproject.toml", "setup.py", "README.md", *TREES]:
        path = REPO / name
        if path.is_dir():
            shutil.copytree(path, src / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.pyc", "*.nbi", "*.nbc"))
        elif path.exists():
            shutil.copy2(path, src / name)
    out = tmp_path_factory.mktemp("wheel")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", str(src),
                           "-w", str(out)], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    (whl,) = out.glob("vortexhub-*.whl")
    return zipfile.ZipFile(whl)


def test_every_source_and_data_file_is_in_the_wheel(wheel):
    names = set(wheel.namelist())
    missing = []
    for folder, target in TREES.items():
        for path in source_files(REPO / folder):
            rel = path.relative_to(REPO / folder).as_posix()
            if f"{target}/{rel}" not in names:
                missing.append(f"{folder}/{rel}")
    assert not missing, "missing from the wheel (package_data in setup.py?): " + ", ".join(
        missing)


def test_every_subpackage_and_scenario_is_in_the_wheel(wheel):
    names = set(wheel.namelist())
    for folder, target in TREES.items():
        for init in (REPO / folder).rglob("__init__.py"):
            rel = init.relative_to(REPO / folder).as_posix()
            assert f"{target}/{rel}" in names, f"subpackage {folder}/{rel} not packaged"
    for yaml_file in (REPO / "configs").rglob("*.y*ml"):
        rel = yaml_file.relative_to(REPO / "configs").as_posix()
        assert f"vortexhub/configs/{rel}" in names
    tops = {n.split("/")[0] for n in names}
    assert tops == {"vortexhub", next(t for t in tops if t.endswith(".dist-info"))}, tops


def test_wheel_declares_cli_and_plugins(wheel):
    (ep_name,) = [n for n in wheel.namelist() if n.endswith(".dist-info/entry_points.txt")]
    eps = configparser.ConfigParser()
    eps.read_string(wheel.read(ep_name).decode())
    assert eps["console_scripts"]["vortexhub"] == "vortexhub.cli:app"
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    declared = project.get("entry-points", {}).get("vortexhub.plugins", {})
    packaged = dict(eps["vortexhub.plugins"]) if eps.has_section("vortexhub.plugins") else {}
    assert packaged == declared
