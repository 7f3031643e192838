"""cranedyn: flexible multibody dynamics of tower cranes (SI units throughout)."""

import os as _os

__version__ = "0.1.0"

# Numba reads its configuration when it is first imported: point its cache at a folder
# keyed on the kernels' source (io/cache.py says why) before any kernel module loads.
# A user's own NUMBA_CACHE_DIR wins.
if "NUMBA_CACHE_DIR" not in _os.environ:
    from .io.cache import numba_cache_dir as _numba_cache_dir

    _os.environ["NUMBA_CACHE_DIR"] = str(_numba_cache_dir())
