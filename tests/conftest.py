"""Suite-wide isolation: the tests never read or write the user's structure cache.

The first process of a test run (the xdist controller, or the only process) makes an
empty ``$CRANEDYN_CACHE``; its workers inherit the environment and share it (an entry
is written to a temporary name and renamed, so concurrent writers are safe). A cached
structure can therefore only come from this run's code, and ~/.cache is left alone.

Numba's compiled kernels are the exception, on purpose: they stay in the user's cache
folder, which io/cache.py keys on the source of every Numba file, so a test run can
only load machine code compiled from the code under test — and a second run does not
pay the compilation again.

Under xdist the workers share that Numba cache, and each worker compiles a kernel one at
a time with the others (``_one_compiler_per_kernel``): two workers whose first tests
need the same kernels used to compile them side by side, the same machine code twice
(measured on an empty cache: 9-19 s of the suite's CPU, docs/performance.md "Session of
2026-12-18 (b): suite helper"); the second now waits and loads what the first wrote.
"""

import contextlib
import hashlib
import os
import pathlib
import shutil
import tempfile
import time

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: workers compile side by side
    fcntl = None  # type: ignore[assignment]

_OWNER = "CRANEDYN_TEST_CACHE" not in os.environ
if _OWNER:
    from cranedyn.io.cache import numba_cache_dir

    os.environ.setdefault("NUMBA_CACHE_DIR", str(numba_cache_dir()))
    os.environ["CRANEDYN_TEST_CACHE"] = tempfile.mkdtemp(prefix="cranedyn-test-cache-")
os.environ["CRANEDYN_CACHE"] = os.environ["CRANEDYN_TEST_CACHE"]

# longest wait for another worker's compile of one kernel [s]; past it, compile anyway
_COMPILE_WAIT = 300.0


def _one_compiler_per_kernel() -> None:
    """Wrap numba's ``Dispatcher.compile`` (called only when a kernel meets argument types
    it has no machine code for) in a per-kernel ``flock`` shared by this run's processes.
    Inside, numba first looks in its on-disk cache, so a worker that waited loads the
    kernel the other one just compiled and wrote. Kernels without ``cache=True`` are
    left alone (nothing to load). A kernel's callees are compiled inside its lock, each
    under its own: locks are taken down the call graph, which has no cycle, and a wait
    is bounded by ``_COMPILE_WAIT`` whatever happens."""
    from numba.core import caching, dispatcher

    compile_ = dispatcher.Dispatcher.compile
    root = pathlib.Path(os.environ["CRANEDYN_TEST_CACHE"]) / "numba-compile-locks"
    root.mkdir(exist_ok=True)
    held: set[str] = set()  # this process's locks: a kernel compiled inside its own

    def compile(self, sig):
        fn = self.py_func
        key = hashlib.sha1(f"{fn.__module__}.{fn.__qualname__}".encode()).hexdigest()[:24]
        if key in held or isinstance(self._cache, caching.NullCache):
            return compile_(self, sig)
        with open(root / key, "w") as lock:
            deadline = time.monotonic() + _COMPILE_WAIT
            while True:
                try:
                    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() > deadline:
                        break
                    time.sleep(0.02)
            held.add(key)
            try:
                return compile_(self, sig)
            finally:
                held.discard(key)  # the lock goes with the file's close

    dispatcher.Dispatcher.compile = compile


def pytest_configure(config):
    if fcntl is not None and os.environ.get("PYTEST_XDIST_WORKER"):
        with contextlib.suppress(ImportError, AttributeError):
            _one_compiler_per_kernel()


def pytest_unconfigure(config):
    if _OWNER:
        shutil.rmtree(os.environ["CRANEDYN_TEST_CACHE"], ignore_errors=True)
