"""What a motion law is: the protocols the crane, the runner and the validator rely on.

A **motion law** drives one coordinate of the crane in time: the trolley position
``x_T(t)`` along the jib [m] or the free rope length ``L(t)`` [m].  Called with a time
``t`` [s] it returns the value, its rate and its acceleration ``(x, xd, xdd)`` (SI: m,
m/s, m/s^2).  That is all the crane model asks of a drive (:class:`MotionLaw`), so a
feedback-controlled drive whose future is not known yet (``control.drives.SpeedDrive``)
is one as well.

A **planned law** (:class:`PlannedLaw`) is known over its whole time range before the
run starts: the profiles (``motion.profiles``), tables (``motion.tables``) and the drive
laws of a payload path (``motion.paths.drives_from_path``).  It also gives

* ``sample(t_array) -> (x, xd, xdd)``: the vectorised form (three arrays shaped like ``t``);
* ``t_start`` / ``t_end`` [s]: the law holds its start state before ``t_start`` and stops
  changing after ``t_end`` (``inf`` for a law that never stops);
* ``accel_phases``: the durations [s] of its acceleration phases (the maximal intervals
  with an acceleration of one sign), for the time-step rule ``dt <= phase / 20``;
* ``breakpoints``: the times [s] where the law changes its form (phase boundaries, table
  knots), which the scenario checks sample exactly;
* ``min_knot_spacing``: the shortest interval [s] between the knots of a table the law
  interpolates (``inf`` for a closed-form law), for the rule ``dt <= knot spacing``.

Both are :class:`typing.Protocol` classes: a law satisfies them by its shape, no base
class needed (``SampledLaw`` in ``motion.profiles`` is a convenient one), and mypy checks
it where a law is passed.  Both are ``runtime_checkable`` (``isinstance`` checks that the
members exist, not their signatures).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["LawSamples", "MotionLaw", "PlannedLaw", "motion_end"]

#: ``(x, xd, xdd)`` at an array of times: three float arrays shaped like the times
LawSamples = tuple[np.ndarray, np.ndarray, np.ndarray]


@runtime_checkable
class MotionLaw(Protocol):
    """A drive law: ``law(t) -> (x, xd, xdd)`` at the time ``t`` [s] (SI units)."""

    def __call__(self, t: float, /) -> tuple[float, float, float]: ...


@runtime_checkable
class PlannedLaw(MotionLaw, Protocol):
    """A motion law known ahead over its whole time range (see the module docstring)."""

    @property
    def t_start(self) -> float: ...

    @property
    def t_end(self) -> float: ...

    @property
    def accel_phases(self) -> list[float]: ...

    @property
    def breakpoints(self) -> list[float]: ...

    @property
    def min_knot_spacing(self) -> float: ...

    def sample(self, t: ArrayLike, /) -> LawSamples: ...


def motion_end(laws: Iterable[MotionLaw], default: float) -> float:
    """When the motion ends [s]: the latest finite ``t_end`` of the planned laws (a law
    that never stops, or one not planned ahead, has none), or ``default`` if none stops."""
    finite = [law.t_end for law in laws if isinstance(law, PlannedLaw) and math.isfinite(law.t_end)]
    return max(finite) if finite else float(default)
