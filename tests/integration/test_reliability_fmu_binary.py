"""``vortexhub check`` looks for the FMU's shared library of this platform (issue 18, item 1).

Inputs: copies of reference FMUs (``../shared/reference_fmus/``, or
``$VORTEXHUB_REFERENCE_FMUS``) with this platform's binary removed: FMI 2 BouncingBall with a
``win64`` DLL put in its place, FMI 3 Dahlquist with ``aarch64-darwin`` and
``x86_64-windows`` libraries (both keep their ``sources/``), and FMI 2 Dahlquist with neither
binaries nor sources. Reference (exact): exit 2, one problem line at ``plugins.ball.config``
(``fmu: ...``) naming the missing member (``binaries/linux64/BouncingBall.so``,
``binaries/x86_64-linux/Dahlquist.so``), the platforms the FMU has and, where it ships them,
that its sources could be built; no traceback; the untouched FMU passes the same check.
"""

from __future__ import annotations

import os
import platform
import zipfile
from pathlib import Path
from textwrap import dedent

import pytest
from typer.testing import CliRunner

from vortexhub.cli import app

REF = Path(os.environ.get("VORTEXHUB_REFERENCE_FMUS",
                          Path(__file__).resolve().parents[3] / "shared" / "reference_fmus"))
pytestmark = [
    pytest.mark.skipif(not REF.is_dir(), reason=f"Reference FMUs not found at {REF}"),
    pytest.mark.skipif(platform.system() != "Linux" or platform.machine() != "x86_64",
                       reason="the missing members are named for x86_64 Linux"),
]


def copy_without_binary(src: Path, dst: Path, add: dict[str, bytes],
                        drop: tuple[str, ...] = ("binaries/",)) -> Path:
    """``src`` without its members under ``drop`` and with the members of ``add``."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            if not item.filename.startswith(drop):
                zout.writestr(item, zin.read(item))
        for name, data in add.items():
            zout.writestr(name, data)
    return dst


def check(tmp_path: Path, fmu: Path, output: str) -> tuple[int, str, str]:
    path = tmp_path / "ball.yaml"
    path.write_text(dedent(f"""\
        case: fmu_binary
        run: {{name: fmu_binary, dt: 0.1, steps: 5}}
        plugins:
          ball:
            use: fmu
            config: {{fmu: {fmu.name}, outputs: {{{output}: {{signal: ball/{output}}}}}}}
        """))
    result = CliRunner().invoke(app, ["check", str(path)])
    return result.exit_code, result.stdout, result.stderr


CASES = [
    ("fmi2", "BouncingBall", "h", {"binaries/win64/BouncingBall.dll": b"MZ"}, ("binaries/",),
     "(linux64): binaries/linux64/BouncingBall.so is missing; its platforms: win64 (it ships "
     "sources/: build them for linux64)"),
    ("fmi3", "Dahlquist", "x", {"binaries/aarch64-darwin/Dahlquist.dylib": b"\xcf",
                                "binaries/x86_64-windows/Dahlquist.dll": b"MZ"}, ("binaries/",),
     "(x86_64-linux): binaries/x86_64-linux/Dahlquist.so is missing; its platforms: "
     "aarch64-darwin, x86_64-windows (it ships sources/: build them for x86_64-linux)"),
    ("fmi2", "Dahlquist", "x", {}, ("binaries/", "sources/"),
     "(linux64): binaries/linux64/Dahlquist.so is missing; its platforms: none"),
]


@pytest.mark.parametrize("version, model, output, add, drop, missing", CASES,
                         ids=["fmi2-win64", "fmi3-darwin-windows", "fmi2-nothing"])
def test_check_names_the_missing_platform_binary(tmp_path, version, model, output, add, drop,
                                                 missing):
    src = REF / version / f"{model}.fmu"
    fmu = copy_without_binary(src, tmp_path / src.name, add, drop)
    code, out, err = check(tmp_path, fmu, output)
    assert code == 2, out + err
    assert "Traceback" not in out + err
    lines = err.strip().splitlines()
    assert lines[0] == "1 problem found; nothing was run:"
    assert len(lines) == 2
    assert lines[1].strip() == (
        f"ball.yaml: plugins.ball.config: fmu: {model}.fmu has no binary for this platform "
        f"{missing}")


def test_the_untouched_reference_fmu_passes_check(tmp_path):
    fmu = tmp_path / "BouncingBall.fmu"
    fmu.write_bytes((REF / "fmi2" / "BouncingBall.fmu").read_bytes())
    code, out, err = check(tmp_path, fmu, "h")
    assert code == 0, out + err
    assert out.startswith("OK: ")
