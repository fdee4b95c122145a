"""Fixtures shared by several test folders."""

import pytest

from vortexhub.plugins.fmu import build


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
