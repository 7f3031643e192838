"""Memory per communication step of the FMU's ClosedLoop, with and without its history.

    PYTHONPATH=src python bench/fmu_memory.py [N_STEPS]

The rigid model of paper-straight (the physics allocates nothing that lasts), 200 steps
to warm up, then tracemalloc over N_STEPS (default 3000) steps of 0.1 s.
"""

from __future__ import annotations

import gc
import sys
import tracemalloc

from cranedyn.control.loop import ClosedLoop


def bytes_per_step(keep_history: bool, n: int) -> float:
    """Allocated memory still held after n steps, per step [B]."""
    loop = ClosedLoop.from_scenario(
        "paper-straight",
        model="rigid",
        overrides={"structure.model": "rigid"},
        keep_history=keep_history,
    )
    loop.reset()

    def step(k: int) -> None:
        loop.step({"trolley_speed": 0.3 if (k // 5) % 2 else -0.3}, until=0.1 * (k + 1))

    for k in range(200):
        step(k)
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for k in range(200, 200 + n):
        step(k)
    gc.collect()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    return sum(s.size_diff for s in after.compare_to(before, "filename")) / n


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    for keep in (True, False):
        print(f"keep_history={keep}: {bytes_per_step(keep, n):.1f} B per step over {n} steps")
