"""numba's cache folder keyed by the numba sources (``vortexhub/numba_cache.py``).

Reference: the rule as stated there: a change to any numba-using source under ``core/`` (or
to numba's version) changes the key, a change elsewhere does not; ``NUMBA_CACHE_DIR`` given by
the user is left alone; the process that imported vortexhub caches into the current key.
"""

import shutil

import numba

from vortexhub import numba_cache


def _tree(tmp_path):
    core = tmp_path / "core"
    (core / "vpm").mkdir(parents=True)
    (core / "vpm" / "loops.py").write_text("from numba import njit\n\n@njit\ndef f(x):\n"
                                           "    return x\n")
    (core / "config.py").write_text("A = 1\n")
    return core


def test_key_follows_the_numba_sources_only(tmp_path):
    core = _tree(tmp_path)
    key = numba_cache.source_key(core)
    (core / "config.py").write_text("A = 2\n")  # no numba in it
    assert numba_cache.source_key(core) == key
    (core / "vpm" / "loops.py").write_text("from numba import njit\n\n@njit\ndef f(x):\n"
                                           "    return 2 * x\n")
    changed = numba_cache.source_key(core)
    assert changed != key and len(changed) == 16
    shutil.copytree(core, tmp_path / "copy" / "core")  # the same sources elsewhere: same key
    assert numba_cache.source_key(tmp_path / "copy" / "core") == changed


def test_this_process_caches_under_the_current_key():
    if numba_cache.os.environ.get("NUMBA_CACHE_DIR"):
        return  # the user's folder stands (checked below)
    assert numba.config.CACHE_DIR.endswith(numba_cache.source_key())


def test_user_folder_and_pruning(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert numba_cache.use_source_keyed_cache() is None
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    before = numba.config.CACHE_DIR
    try:
        base = numba_cache.cache_base()
        for k in range(numba_cache.KEEP + 2):
            (base / f"old{k}").mkdir(parents=True)
        path = numba_cache.use_source_keyed_cache()
        assert path is not None and path.parent == base and path.is_dir()
        assert numba.config.CACHE_DIR == str(path)
        kept = [p for p in base.iterdir() if p.is_dir()]
        assert len(kept) == numba_cache.KEEP and path in kept
    finally:
        numba.config.CACHE_DIR = before
