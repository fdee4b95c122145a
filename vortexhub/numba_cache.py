"""numba's on-disk cache, in a folder keyed by the package's numba sources.

numba checks a cached function against the modification time of its own source file only. A
loop that inlines kernels from another module (the pair loops of ``core/vpm/direct.py`` and
``core/vpm/fast/_nearfield.py`` inline ``core/vpm/kernels.py``, ``_approx.py``, ``_single.py``)
is then loaded from the cache after its kernels changed: stale machine code, silently (seen on
2026-12-18: a faster kernel measured as no change). So the cache goes into a folder named by a
hash of every source file under ``core/`` that uses numba, and of numba's version: any change
to any of them starts a fresh cache (one compile, minutes on 2 cores), and switching back finds
the old one. Folders: ``$XDG_CACHE_HOME/vortexhub/numba/<key>`` (``~/.cache`` by default); the
``KEEP`` most recently used are kept. ``NUMBA_CACHE_DIR`` set by the user is left alone.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import shutil
from pathlib import Path

KEEP = 4


def core_folder() -> Path:
    """Folder of ``vortexhub.core`` (the repository's ``core/`` in an editable install)."""
    return Path(importlib.util.find_spec("vortexhub.core").origin).parent


def source_key(core: Path | None = None) -> str:
    """Hash [hex, 16 characters] of the numba-using ``.py`` files under ``core`` (their paths
    relative to it and their bytes) and of the installed numba version."""
    import numba

    core = core_folder() if core is None else Path(core)
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(core.rglob("*.py")):
        data = path.read_bytes()
        if b"numba" in data:
            digest.update(path.relative_to(core).as_posix().encode())
            digest.update(data)
    return digest.hexdigest()[:16]


def cache_base() -> Path:
    """Folder of the keyed caches: ``$XDG_CACHE_HOME/vortexhub/numba``."""
    home = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(home) / "vortexhub" / "numba"


def use_source_keyed_cache() -> Path | None:
    """Point numba's cache at the folder of the current sources; returns it (None where the
    user set ``NUMBA_CACHE_DIR`` or the folder cannot be made: numba's default then stands).

    Must run before the first ``cache=True`` function is defined (``vortexhub/__init__``).
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    import numba

    path = cache_base() / source_key()
    try:
        path.mkdir(parents=True, exist_ok=True)
        os.utime(path)  # most recently used: kept by the pruning
    except OSError:
        return None
    numba.config.CACHE_DIR = str(path)
    _prune(path.parent, KEEP)
    return path


def _prune(base: Path, keep: int) -> None:
    """Remove all but the ``keep`` most recently used key folders under ``base``."""
    try:
        folders = sorted((p for p in base.iterdir() if p.is_dir()),
                         key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    for old in folders[keep:]:
        shutil.rmtree(old, ignore_errors=True)
