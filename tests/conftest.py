"""Fixtures shared by several test folders; ``benchmarks/`` on ``sys.path`` for its helpers.

``benchmarks/fmm3d_reference.py`` (the fmm3dpy-based reference evaluator) lives outside the
package so that nothing in ``vortexhub`` imports ``fmm3dpy``; tests import it by module name.
"""

import sys
from pathlib import Path

import pytest

from vortexhub.plugins.fmu import build

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"
if str(BENCHMARKS) not in sys.path:
    sys.path.append(str(BENCHMARKS))


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    """The shipped PID and spring-mass-damper FMUs, FMI 2 and 3, built once per session.

    Skipped with the reason when no C compiler is found. Keys are ``(name, fmi_version)``.
    """
    try:
        build.find_compiler()
    except build.FMUBuildError as exc:
        pytest.skip(f"test FMUs need a C compiler: {exc}")
    out = tmp_path_factory.getbasetemp() / "fmus"
    return {(n, v): build.build_fmu(n, v, out) for n in ("pid", "smd") for v in (2, 3)}


@pytest.fixture(scope="session")
def shipped_fmu(tmp_path_factory):
    """``shipped_fmu(name, fmi_version)``: the path of a shipped FMU, built once per session.

    Skipped with the reason when no C compiler is found.
    """
    try:
        build.find_compiler()
    except build.FMUBuildError as exc:
        pytest.skip(f"test FMUs need a C compiler: {exc}")
    out = tmp_path_factory.getbasetemp() / "shipped_fmus"
    built = {}

    def get(name, fmi_version):
        if (name, fmi_version) not in built:
            built[name, fmi_version] = build.build_fmu(name, fmi_version, out)
        return built[name, fmi_version]

    return get
