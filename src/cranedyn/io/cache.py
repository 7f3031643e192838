"""The on-disk caches: expensive deterministic results, and Numba's compiled kernels.

An entry is keyed on its parameters *and on the source code that computes it*: the
digest of every ``.py`` file of the packages named by the caller. An edit to
``structure/`` therefore invalidates the cached modes, where a key on parameters and
``__version__`` alone would serve old modes after the edit.

The folder is ``$CRANEDYN_CACHE`` (default ``~/.cache/cranedyn``); the test suite
points it at a fresh temporary folder (tests/conftest.py).

Numba's own cache (``cache=True``) is keyed on the file of each kernel alone: a kernel
that calls or inlines a kernel of another file keeps its stale machine code after that
other file changes. ``numba_cache_dir`` therefore names a folder per digest of every
source file that uses Numba, so any kernel edit starts from an empty cache.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import shutil
import time
from collections.abc import Iterable
from functools import cache

_PACKAGE_ROOT = pathlib.Path(__file__).resolve().parent.parent


def cache_dir() -> pathlib.Path:
    """The cache folder: ``$CRANEDYN_CACHE``, else ``~/.cache/cranedyn``."""
    return pathlib.Path(
        os.environ.get("CRANEDYN_CACHE", pathlib.Path.home() / ".cache" / "cranedyn")
    )


@cache
def code_digest(packages: tuple[str, ...]) -> str:
    """SHA-256 of the source of the named subpackages of cranedyn (e.g. ``("structure",)``).

    The files are hashed in sorted order with their relative names, so a rename counts
    as a change too. Computed once per process (the code does not change under a
    running interpreter).
    """
    h = hashlib.sha256()
    for pkg in packages:
        root = _PACKAGE_ROOT / pkg
        files = sorted(root.rglob("*.py")) if root.is_dir() else [root.with_suffix(".py")]
        for f in files:
            h.update(str(f.relative_to(_PACKAGE_ROOT)).encode())
            h.update(f.read_bytes())
    return h.hexdigest()


_NUMBA_DIR_MAX_AGE = 14 * 86400.0  # [s] an unused kernel cache older than this is removed


def numba_cache_dir() -> pathlib.Path:
    """``<cache>/numba-<digest>``: Numba's cache folder for the current kernel sources.

    Other ``numba-*`` folders untouched for two weeks are removed (best effort); by age,
    not by count, so that checkouts of different code used side by side (branches,
    worktrees) never delete a cache another process is using.
    """
    h = hashlib.sha256()
    for f in sorted(_PACKAGE_ROOT.rglob("*.py")):
        src = f.read_bytes()
        if b"numba" in src:
            h.update(str(f.relative_to(_PACKAGE_ROOT)).encode())
            h.update(src)
    path = cache_dir() / f"numba-{h.hexdigest()[:16]}"
    try:
        now = time.time()
        if path.is_dir():
            os.utime(path)  # in use: its age counts from now
        for p in cache_dir().glob("numba-*"):
            if p != path and p.is_dir() and now - p.stat().st_mtime > _NUMBA_DIR_MAX_AGE:
                shutil.rmtree(p, ignore_errors=True)
    except OSError:
        pass  # an unreadable cache folder only costs compile time
    return path


def entry_path(prefix: str, key: dict, code: Iterable[str], suffix: str = ".npz") -> pathlib.Path:
    """The cache file for ``key`` (JSON-able parameters) computed by the packages ``code``."""
    full = {"params": key, "code": code_digest(tuple(code))}
    digest = hashlib.sha256(json.dumps(full, sort_keys=True, default=str).encode()).hexdigest()
    return cache_dir() / f"{prefix}-{digest[:20]}{suffix}"
