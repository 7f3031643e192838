"""Suite-wide isolation: the tests never read or write the user's structure cache.

The first process of a test run (the xdist controller, or the only process) makes an
empty ``$CRANEDYN_CACHE``; its workers inherit the environment and share it (an entry
is written to a temporary name and renamed, so concurrent writers are safe). A cached
entry can therefore only come from this run's code (io/cache.py also keys entries on
the code), and the user's ~/.cache is left alone.
"""

import os
import shutil
import tempfile

_OWNER = "CRANEDYN_TEST_CACHE" not in os.environ
if _OWNER:
    os.environ["CRANEDYN_TEST_CACHE"] = tempfile.mkdtemp(prefix="cranedyn-test-cache-")
os.environ["CRANEDYN_CACHE"] = os.environ["CRANEDYN_TEST_CACHE"]


def pytest_unconfigure(config):
    if _OWNER:
        shutil.rmtree(os.environ["CRANEDYN_TEST_CACHE"], ignore_errors=True)
