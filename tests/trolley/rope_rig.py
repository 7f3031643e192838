"""The trolley-rope rig (transmission "rope", docs/trolley.md §9): the cart-pendulum rig
of ``rig.py`` with its drum coupled to the trolley by the two runs of a pretensioned
trolley rope instead of a wheel: the drum at s_D = 0 (the jib root's side), the head
sheave at s_H = 40 m, EA = 4 MN (a ~10 mm steel rope), pretension 5 kN."""

from __future__ import annotations

from cranedyn.system.trolley_drive import TrolleyDrive, TrolleyRope

from . import rig

EA, S_D, S_H, T0 = 4.0e6, 0.0, 40.0, 5.0e3


def rope(damping: float = 0.0, EA_: float = EA, T0_: float = T0) -> TrolleyRope:
    return TrolleyRope(EA_, S_D, S_H, T0_, damping)


def drive(times, speeds, kp, ki, rolling=0.0, fault_time=None, rolling_speed=0.05,
          damping=0.0, **kw) -> TrolleyDrive:  # fmt: skip
    d = rig.drive(times, speeds, kp, ki, rolling, fault_time, rolling_speed)
    return TrolleyDrive(d.motor, d.rolling, d.rolling_speed, rope(damping, **kw))
