"""`vortexhub fmu-info PATH` is registered and lists a Reference FMU's variables (reference:
the FMU's own modelDescription.xml, Dahlquist: x output, k parameter, default step 0.1 s)."""

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vortexhub.cli import app

REF = Path(os.environ.get("VORTEXHUB_REFERENCE_FMUS",
                          Path(__file__).resolve().parents[3] / "shared" / "reference_fmus"))
DAHLQUIST = REF / "fmi3" / "Dahlquist.fmu"


@pytest.mark.skipif(not DAHLQUIST.is_file(), reason=f"no Reference FMUs at {REF}")
def test_fmu_info_lists_variables():
    result = CliRunner().invoke(app, ["fmu-info", str(DAHLQUIST)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert "default experiment: start 0, stop 10, step 0.1" in lines
    assert any(line.split()[:2] == ["x", "output"] for line in lines)
    assert any(line.split()[:2] == ["k", "parameter"] for line in lines)


def test_fmu_info_of_a_missing_file_exits_2(tmp_path):
    result = CliRunner().invoke(app, ["fmu-info", str(tmp_path / "nope.fmu")])
    assert result.exit_code == 2
