"""The run's frozen heap (``runner._frozen_heap``): the collector's generations are in
its permanent one while a run goes and back after it, however it ends, and a heap the
caller froze is left frozen; the numbers are those of an unfrozen run."""

import contextlib
import gc
import math

import pytest

from cranedyn import runner
from cranedyn.scenario import load_scenario_text

from .test_run_endings import SLOW


def _run(tmp_path, **kw):
    seen: list[int] = []
    res = runner.run_scenario(
        load_scenario_text(SLOW),
        tmp_path,
        t_stop=0.2,
        handle_signals=False,
        progress=lambda p: seen.append(gc.get_freeze_count()),
        **kw,
    )
    return res, seen


def test_frozen_during_the_run_and_thawed_after(tmp_path):
    assert gc.get_freeze_count() == 0
    res, seen = _run(tmp_path)
    assert res.status == "completed"
    assert seen and min(seen) > 0  # the heap before the run: thousands of objects
    assert gc.get_freeze_count() == 0


def test_same_numbers_without_the_freeze(tmp_path, monkeypatch):
    frozen, _ = _run(tmp_path / "a")
    monkeypatch.setattr(runner, "_frozen_heap", contextlib.nullcontext)
    plain, seen = _run(tmp_path / "b")
    assert set(seen) == {0}
    for k in ("rmse_m", "max_path_error_m", "peak_rope_tension_N", "rmse_closest_m"):
        a, b = frozen.summary[k], plain.summary[k]
        assert (math.isnan(a) and math.isnan(b)) or a == b, k


def test_a_callers_frozen_heap_stays_frozen(tmp_path, monkeypatch):
    # the run neither freezes nor thaws a heap the caller froze (the freeze count itself
    # is no witness: frozen objects that are freed leave the permanent generation, so it
    # can fall by a few during the run, as it did on CI: 613057 -> 613055)
    calls: list[str] = []
    for name in ("freeze", "unfreeze"):
        real = getattr(gc, name)
        monkeypatch.setattr(gc, name, lambda real=real, name=name: (calls.append(name), real())[1])
    gc.freeze()
    calls.clear()
    try:
        res, seen = _run(tmp_path)
        assert res.status == "completed"
        assert calls == []  # the run left the caller's frozen heap alone
        assert seen and min(seen) > 0 and gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()


def test_thawed_when_the_run_raises(tmp_path, monkeypatch):
    def boom(*a, **k):
        raise RuntimeError("injected")

    monkeypatch.setattr(runner, "_run_started", boom)
    with pytest.raises(RuntimeError, match="injected"):
        runner.run_scenario(load_scenario_text(SLOW), tmp_path, t_stop=0.2, handle_signals=False)
    assert gc.get_freeze_count() == 0
