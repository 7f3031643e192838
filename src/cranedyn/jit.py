"""Numba compile settings of cranedyn's kernels, in one place.

Every kernel module takes ``njit`` from here (``from ..jit import njit``); importing this
module installs the one compile-time setting below, so it is in force before any kernel
compiles. It changes how long compiling takes, never what a kernel computes.

**Callees at a low LLVM optimisation level.** Numba compiles a kernel that another kernel
calls as a library of its own: its LLVM module is optimised (``NUMBA_OPT``, default 3) and
turned into machine code. The caller's compilation then links that module into its own
and optimises the whole at the caller's level, inlining the callee. What runs when the
caller runs is therefore the caller's optimisation of the callee's code; the callee's own
optimisation served only its standalone machine code, which runs only if Python calls the
callee directly. So a compilation nested inside another compilation (a callee of a
kernel being compiled, or one of numba's own overloads such as ``np.empty``'s, which are
compiled the same way) runs at ``CALLEE_OPT`` and the outermost one at the full level.

A kernel first compiled as a callee and called from Python later runs its low-level
machine code then (the disk cache keeps that version too): the kernels called from Python
in a time step are compiled first from Python, and ``bench/cold_start.py`` with
``bench/paper_rtf.py --builtin`` and ``bench/rope_pendulum.py`` measure both the compile
time and the warm speed (docs/performance.md, "cold start (helper cold)").

``CRANEDYN_CALLEE_OPT`` (an integer 0-3, read at import) overrides ``CALLEE_OPT``;
3 compiles callees as numba does by default.
"""

from __future__ import annotations

import os

from numba import config, njit
from numba.core import event

__all__ = ["CALLEE_OPT", "njit"]

CALLEE_OPT = 0  # LLVM optimisation level of a nested compilation (0-3)


def _callee_opt() -> int:
    raw = os.environ.get("CRANEDYN_CALLEE_OPT")
    if raw is None:
        return CALLEE_OPT
    if raw not in ("0", "1", "2", "3"):
        raise ValueError(f"CRANEDYN_CALLEE_OPT = {raw!r}: must be 0, 1, 2 or 3")
    return int(raw)


class _NestedOpt(event.Listener):
    """Sets numba's optimisation level for the compilations nested in another one.

    numba reads ``config.OPT`` when it builds each library's pass managers (at the end
    of that library's compilation), so the level in force while a compilation runs is
    the level its own library gets; the outer level is restored when a nested
    compilation ends, before the caller's library is optimised."""

    def __init__(self, level: int) -> None:
        self.level = level
        self.saved: list[object] = []

    def on_start(self, ev: event.Event) -> None:
        self.saved.append(config.OPT)
        if len(self.saved) > 1 and self.level < int(config.OPT):
            config.OPT = config._OptLevel(self.level)

    def on_end(self, ev: event.Event) -> None:
        config.OPT = self.saved.pop()


_LEVEL = _callee_opt()
if int(config.OPT) > _LEVEL:
    event.register("numba:compile", _NestedOpt(_LEVEL))
