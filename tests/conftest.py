"""Suite-wide isolation: the tests never read or write the user's structure cache.

The first process of a test run (the xdist controller, or the only process) makes an
empty ``$CRANEDYN_CACHE``; its workers inherit the environment and share it (an entry
is written to a temporary name and renamed, so concurrent writers are safe). A cached
structure can therefore only come from this run's code, and ~/.cache is left alone.

Numba's compiled kernels are the exception, on purpose: they stay in the user's cache
folder, which io/cache.py keys on the source of every Numba file, so a test run can
only load machine code compiled from the code under test — and a second run does not
pay the compilation again.
"""

import os
import shutil
import tempfile

_OWNER = "CRANEDYN_TEST_CACHE" not in os.environ
if _OWNER:
    from cranedyn.io.cache import numba_cache_dir

    os.environ.setdefault("NUMBA_CACHE_DIR", str(numba_cache_dir()))
    os.environ["CRANEDYN_TEST_CACHE"] = tempfile.mkdtemp(prefix="cranedyn-test-cache-")
os.environ["CRANEDYN_CACHE"] = os.environ["CRANEDYN_TEST_CACHE"]


def pytest_unconfigure(config):
    if _OWNER:
        shutil.rmtree(os.environ["CRANEDYN_TEST_CACHE"], ignore_errors=True)
