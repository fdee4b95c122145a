"""Build the shipped test FMUs (PID controller, spring-mass-damper) from their C sources.

The sources live in ``plugins/fmu/sources/`` (package data, so an installed vortexhub can build
them too): ``model.h`` is the interface between a model (``pid.c``, ``smd.c``) and the FMI glue
(``fmi2_glue.c``, ``fmi3_glue.c``), and ``<model>_fmi<N>.xml`` are the ``modelDescription.xml``
templates (``string.Template`` placeholders: identifier, GUID, units).

A build compiles one shared library with the system C compiler (``$CC``, else ``cc``, ``gcc``
or ``clang``) against the FMI headers that fmpy ships (``fmpy/c-code``) and zips it with its
model description in the layout of the standard: ``binaries/linux64/`` (FMI 2) or
``binaries/x86_64-linux/`` (FMI 3) on Linux. Builds are cached by a hash of everything that
goes into them (sources, template, units, compiler), in ``$VORTEXHUB_FMU_CACHE`` or
``~/.cache/vortexhub/fmus``; a finished FMU is moved into place atomically.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from string import Template

SOURCES = Path(__file__).resolve().parent / "sources"
COMMON_SOURCES = ("model.h", "common.c")


class FMUBuildError(RuntimeError):
    """A shipped FMU could not be built (no compiler, compiler error, unknown name)."""


@dataclass(frozen=True)
class ShippedModel:
    """One buildable test FMU.

    Parameters
    ----------
    source : str
        Model C file in ``sources/``.
    template : str
        Template stem: ``sources/<template>_fmi<N>.xml``.
    doc : str
        One line saying what it is.
    units : dict
        Template placeholders for the units of the variables.
    """

    source: str
    template: str
    doc: str
    units: dict[str, str] = field(default_factory=dict)


_TRANSLATIONAL = {"x_unit": "m", "v_unit": "m/s", "a_unit": "m/s2", "f_unit": "N",
                  "m_unit": "kg", "c_unit": "N.s/m", "k_unit": "N/m"}
_TORSIONAL = {"x_unit": "rad", "v_unit": "rad/s", "a_unit": "rad/s2", "f_unit": "N.m",
              "m_unit": "kg.m2", "c_unit": "N.m.s/rad", "k_unit": "N.m/rad"}

SHIPPED: dict[str, ShippedModel] = {
    "pid": ShippedModel("pid.c", "pid", "discrete PID controller, output held one step"),
    "smd": ShippedModel("smd.c", "smd", "1-DOF spring-mass-damper, x [m] driven by F [N]",
                        _TRANSLATIONAL),
    "smd_torsion": ShippedModel("smd.c", "smd", "1-DOF torsional spring-mass-damper, "
                                "twist [rad] driven by a moment [N.m]", _TORSIONAL),
    "quad_position": ShippedModel("quad_position.c", "quad_position", "quadrotor outer loop: "
                                  "position/altitude (NED) to thrust [N] and roll/pitch/yaw "
                                  "set points [rad]"),
    "quad_attitude": ShippedModel("quad_attitude.c", "quad_attitude", "quadrotor inner loop: "
                                  "Euler set points [rad] to body torques [N.m]"),
    "quad_mixer": ShippedModel("quad_mixer.c", "quad_mixer", "quadrotor X mixer: thrust [N] "
                               "and torques [N.m] to four rpm commands (PX4 numbering)"),
    "motor_lag": ShippedModel("motor_lag.c", "motor_lag", "first-order lag on four rotor "
                              "speeds [rpm], exact over the step"),
    "tiltwing_hold": ShippedModel("tiltwing_hold.c", "tiltwing_hold", "tandem tilt-wing "
                                  "altitude and pitch hold: feed-forward rpm and tilt [rpm, rad] "
                                  "plus PID corrections allocated to rotors and wings"),
}


def model_identifier(name: str) -> str:
    """The ``modelIdentifier`` (and library name) of a shipped FMU."""
    return f"vortexhub_{name}"


def platform_folder(fmi_version: int) -> str:
    """Folder under ``binaries/`` for this machine: FMI 2 ``linux64``, FMI 3 ``x86_64-linux``."""
    import fmpy

    return fmpy.platform if fmi_version == 2 else fmpy.platform_tuple


def fmi_headers() -> Path:
    """Folder of the FMI 2 and FMI 3 headers shipped with fmpy."""
    import fmpy

    path = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (path / "fmi2Functions.h").is_file() or not (path / "fmi3Functions.h").is_file():
        raise FMUBuildError(f"the FMI headers are missing from fmpy's folder {path}")
    return path


def find_compiler() -> str:
    """Path of the C compiler: ``$CC``, else the first of cc, gcc, clang on the PATH.

    Raises
    ------
    FMUBuildError
        If none is found (the message says how to fix it).
    """
    candidates = [os.environ["CC"]] if os.environ.get("CC") else ["cc", "gcc", "clang"]
    for cc in candidates:
        found = shutil.which(cc)
        if found:
            return found
    raise FMUBuildError(
        "no C compiler found (looked for " + ", ".join(candidates) + "): the shipped test FMUs "
        "are built from C sources on first use; install gcc or clang, or set CC")


def _check_name(name: str, fmi_version: int) -> ShippedModel:
    if name not in SHIPPED:
        raise FMUBuildError(f"unknown shipped FMU '{name}'; shipped: {', '.join(SHIPPED)}")
    if fmi_version not in (2, 3):
        raise FMUBuildError(f"fmi_version must be 2 or 3 (got {fmi_version})")
    return SHIPPED[name]


def model_description_text(name: str, fmi_version: int) -> str:
    """The ``modelDescription.xml`` of a shipped FMU (no compiler needed).

    Parameters
    ----------
    name : str
        ``pid``, ``smd`` or ``smd_torsion``.
    fmi_version : int
        2 or 3.
    """
    model = _check_name(name, fmi_version)
    template = Template((SOURCES / f"{model.template}_fmi{fmi_version}.xml").read_text())
    digest = _digest(name, fmi_version, compiler="")
    return template.substitute(model_name=name, model_identifier=model_identifier(name),
                               guid="{" + str(uuid.UUID(digest[:32])) + "}", **model.units)


def _digest(name: str, fmi_version: int, compiler: str) -> str:
    model = SHIPPED[name]
    h = hashlib.sha256(f"{name}|{fmi_version}|{sorted(model.units.items())}|{compiler}".encode())
    for fname in (*COMMON_SOURCES, model.source, f"fmi{fmi_version}_glue.c",
                  f"{model.template}_fmi{fmi_version}.xml"):
        h.update((SOURCES / fname).read_bytes())
    return h.hexdigest()


def cache_dir() -> Path:
    """Where built FMUs are kept: ``$VORTEXHUB_FMU_CACHE`` or ``~/.cache/vortexhub/fmus``."""
    env = os.environ.get("VORTEXHUB_FMU_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "vortexhub" / "fmus"


def build_fmu(name: str, fmi_version: int = 2, out_dir: str | Path | None = None) -> Path:
    """Build (or find in the cache) a shipped FMU and return the path of its ``.fmu`` file.

    Parameters
    ----------
    name : str
        ``pid``, ``smd`` or ``smd_torsion``.
    fmi_version : int
        2 or 3.
    out_dir : path, optional
        Folder for the ``.fmu`` (default :func:`cache_dir`).

    Raises
    ------
    FMUBuildError
        Unknown name, no compiler, or a compiler error (with its output).
    """
    model = _check_name(name, fmi_version)
    cc = find_compiler()
    out = Path(out_dir) if out_dir is not None else cache_dir()
    digest = _digest(name, fmi_version, cc)
    target = out / f"{name}_fmi{fmi_version}_{digest[:12]}.fmu"
    if target.is_file():
        return target
    out.mkdir(parents=True, exist_ok=True)
    ident = model_identifier(name)
    with tempfile.TemporaryDirectory(prefix="vortexhub-fmu-") as tmp:
        lib = Path(tmp) / f"{ident}.so"
        cmd = [cc, "-shared", "-fPIC", "-O2", "-std=c99", "-Wall",
               "-Werror=implicit-function-declaration", f"-I{fmi_headers()}", f"-I{SOURCES}",
               "-o", str(lib), str(SOURCES / f"fmi{fmi_version}_glue.c"),
               str(SOURCES / model.source), str(SOURCES / "common.c"), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise FMUBuildError(f"compiling the {name} FMU (FMI {fmi_version}) failed:\n"
                                f"{' '.join(cmd)}\n{proc.stderr.strip()}")
        partial = Path(tmp) / target.name
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("modelDescription.xml", model_description_text(name, fmi_version))
            zf.write(lib, f"binaries/{platform_folder(fmi_version)}/{ident}.so")
        fd, staged = tempfile.mkstemp(dir=out, suffix=".part")
        os.close(fd)
        shutil.copyfile(partial, staged)
        os.replace(staged, target)
    return target


def resolve_fmu(ref: str, fmi_version: int = 2, base_dir: str | Path | None = None) -> Path:
    """A ``.fmu`` path (relative to ``base_dir``) or a shipped name (built on first use)."""
    if ref in SHIPPED:
        return build_fmu(ref, fmi_version)
    path = Path(ref).expanduser()
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    return path
