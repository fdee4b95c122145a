"""Output paths of plugins: relative to the run folder and never outside it.

A plugin option that names a file or folder the run writes (``plugins.log.config.file``,
``plugins.vtk.config.folder``) is typed :data:`RunPath`: a relative path with no ``..`` part,
not absolute, no ``~``, no drive, no control character, so ``check`` refuses
``file: ../../victim.txt`` or ``folder: /tmp/x`` at its key. A writer also resolves the path
at setup and refuses it if a symbolic link inside the run folder leads out of it
(:func:`resolve_in_run`); the MCAP logger never opens a file that exists already.
"""

from __future__ import annotations

from pathlib import Path, PurePosixPath, PureWindowsPath
from typing import Annotated

from pydantic import AfterValidator

__all__ = ["RunPath", "inside_run_folder", "resolve_in_run"]


def inside_run_folder(value: str) -> str:
    """Return ``value`` if it is a path inside the run folder, else raise ``ValueError``."""
    if not value.strip():
        raise ValueError("expected a path inside the run folder (got an empty name)")
    if any(ord(c) < 32 or c == "\x7f" for c in value):
        raise ValueError(f"expected a path inside the run folder, without control characters "
                         f"(got {value[:60]!r})")
    if (PurePosixPath(value).is_absolute() or PureWindowsPath(value).drive
            or value.startswith(("~", "\\"))):
        raise ValueError(f"must be a path inside the run folder, not an absolute path (got "
                         f"{value[:60]!r}): it is relative to runs/<name>-<UTC stamp>/")
    if ".." in PurePosixPath(value.replace("\\", "/")).parts:
        raise ValueError(f"must stay inside the run folder: '..' is not allowed (got "
                         f"{value[:60]!r})")
    return value


RunPath = Annotated[str, AfterValidator(inside_run_folder)]
"""A file or folder name relative to the run folder, that stays inside it."""


def resolve_in_run(run_dir: str | Path, name: str) -> Path:
    """``run_dir / name``; ``ValueError`` if it resolves outside ``run_dir`` (through a
    symbolic link inside it). The path returned is not resolved: a writer that refuses an
    existing file (``O_EXCL``) then also refuses a link that leads nowhere."""
    root = Path(run_dir).resolve()
    path = Path(run_dir) / inside_run_folder(name)
    target = path.resolve()
    if target != root and not target.is_relative_to(root):
        raise ValueError(f"'{name}' leads outside the run folder {root} (to {target}, through "
                         "a symbolic link)")
    return path
