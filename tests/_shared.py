"""Expensive test set-up computed once per test run and shared by the xdist workers.

A session- or module-scoped fixture is evaluated once *per process*: under
``pytest -n 2`` each worker that runs one of its tests evaluates it again (the full
T8063's 100 modes, a short paper-straight run: 5-15 s of CPU each). ``shared_value``
and ``shared_folder`` keep the result in ``$CRANEDYN_TEST_CACHE`` (tests/conftest.py:
a fresh folder per test run, made by the first process and inherited by the workers,
removed at the end), behind an ``fcntl`` lock: the first process to ask computes it,
any other waits for it and reads it. Nothing is shared between test runs, so the
value always comes from the code under test.

Use them inside a fixture, with a name that says what the value is (it is the file
name); the fixture's scope still decides how often the process reads it. Where the
lock is not available (no ``fcntl``: Windows), each process computes its own.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import pickle
import shutil
from collections.abc import Callable, Iterator
from typing import TypeVar

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no sharing, each process computes
    fcntl = None  # type: ignore[assignment]

T = TypeVar("T")


def _root() -> pathlib.Path:
    root = pathlib.Path(os.environ["CRANEDYN_TEST_CACHE"]) / "shared-setup"
    root.mkdir(exist_ok=True)
    return root


@contextlib.contextmanager
def _locked(name: str) -> Iterator[pathlib.Path]:
    root = _root()
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        yield root


def shared_value(name: str, make: Callable[[], T]) -> T:
    """``make()``, computed by the first process of this test run that asks and read back
    (pickle) by the others. ``name`` names the value: one name, one computation."""
    if fcntl is None:
        return make()
    with _locked(name) as root:
        path = root / f"{name}.pickle"
        if path.exists():
            with open(path, "rb") as f:
                return pickle.load(f)
        value = make()
        tmp = path.with_suffix(".tmp")
        with open(tmp, "wb") as f:
            pickle.dump(value, f, protocol=pickle.HIGHEST_PROTOCOL)
        tmp.replace(path)
        return value


def shared_folder(
    name: str, make: Callable[[pathlib.Path], None], dest: pathlib.Path
) -> pathlib.Path:
    """A folder that ``make(folder)`` fills (a run's results), made once per test run and
    copied to ``dest`` (which must not exist) for each process that asks: the tests may
    then write beside the results (figures, exports) without seeing another process's
    files. Returns ``dest``."""
    if fcntl is None:
        dest.mkdir(parents=True)
        make(dest)
        return dest
    with _locked(name) as root:
        done = root / name
        if not done.is_dir():
            tmp = root / f"{name}.tmp"
            shutil.rmtree(tmp, ignore_errors=True)
            tmp.mkdir()
            make(tmp)
            tmp.rename(done)
    shutil.copytree(done, dest)
    return dest
