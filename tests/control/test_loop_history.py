"""``ClosedLoop(keep_history=False)``: bounded memory over any number of steps (what an
FMU stepped without end needs) and the same numbers as the loop that keeps its series.

The check is exact equality: keep_history only drops the past (the series and the
drives' segments before the last period), the arithmetic of each step is the same.
"""

from __future__ import annotations

import pytest

from cranedyn.control.loop import ClosedLoop

RIGID_OV = {"structure.model": "rigid"}


def _lengths(loop):
    plant = loop.plant
    n = [len(loop._truth), len(loop._meas), len(loop._commands)]
    for d in loop.drives:
        drive = getattr(plant, d)
        n += [len(drive.segments), len(drive.command_history)]
    return n


def _command(k):
    # a changing command each period: every period plans new drive segments
    return {
        "trolley_speed": 0.6 if (k // 7) % 2 == 0 else -0.6,
        "hoist_speed": 0.2 if (k // 5) % 2 == 0 else -0.2,
        "slew_speed": 0.05 if (k // 9) % 2 == 0 else -0.05,
    }


@pytest.mark.parametrize(
    ("scenario", "model", "overrides"),
    [
        ("slew-90", "rigid", RIGID_OV),
        ("paper-straight", "flexible", {"structure.model": "rigid", "rope.element_length": 6.0}),
    ],
)
def test_no_history_keeps_memory_bounded_and_results_identical(scenario, model, overrides):
    kept = ClosedLoop.from_scenario(scenario, period=0.2, model=model, overrides=overrides)
    lean = ClosedLoop.from_scenario(
        scenario, period=0.2, model=model, overrides=overrides, keep_history=False
    )
    kept.reset()
    lean.reset()
    sizes = []
    n = 60 if model == "rigid" else 12
    for k in range(n):
        cmd = {key: v for key, v in _command(k).items() if key.split("_")[0] in lean.drives}
        m_kept = kept.step(cmd)
        m_lean = lean.step(cmd)
        assert m_kept == m_lean
        assert kept.truth == lean.truth  # bit for bit
        sizes.append(_lengths(lean))
    # the kept loop grows by one entry per step; the lean one stays bounded (one instant;
    # the drives' segments of the last two periods: a few each)
    assert len(kept._truth) == n + 1
    assert max(sizes[-1][:3]) == 1
    assert max(max(s[3:]) for s in sizes) <= 8
    assert max(sizes[n // 2][3:]) >= 1
    with pytest.raises(RuntimeError, match="keep_history"):
        lean.result()
    assert kept.result().series["t"][-1] == pytest.approx(0.2 * n)


def test_forgotten_law_is_an_error_not_a_silent_extrapolation():
    loop = ClosedLoop.from_scenario(
        "paper-straight", model="rigid", overrides=RIGID_OV, keep_history=False
    )
    loop.reset()
    for _ in range(3):
        loop.step({"trolley_speed": 0.5})
    with pytest.raises(ValueError, match="forgotten"):
        loop.plant.trolley(0.05)
    # the law from the last period's start on is still there
    assert loop.plant.trolley(loop.t)[0] == loop.truth["trolley_position"]
