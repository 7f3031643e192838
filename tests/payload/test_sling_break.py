"""A sling that breaks and the run that goes on (``payload.sling_break = "drop"``;
``system.payload_loop.SlingBreaker``): the broken sling carries nothing, the payload
falls or swings on the others, the strain energy it held leaves the energy balance as
``sling_break`` work, and the break is reported. (After a break the payload snaps onto
the remaining slings or the unloaded rope recoils: tension-only impacts, which
generalized-alpha's rho < 1 damps numerically, so the energy balance is checked across
the break, not over the violent motion after it.)"""

import dataclasses
import json
import pathlib

import meshio
import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.integrate import generalized_alpha
from cranedyn.io.vtk import export_vtk, read_pvd
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.system.limits import PlausibilityLimits
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling, run_payload
from cranedyn.system.payload_loop import run_with_payload
from cranedyn.system.payload_observables import net_work

from . import rig

M = 2000.0
BODY = RigidBody.box(M, (2.0, 0.6, 0.6))
EA = 5e7
DT, T_END = 0.02, 1.2


def _swing(spec: PayloadSpec):
    """The rig's 5 m rope with its 1 t hook and the payload swinging in the x-z plane."""
    sys_ = rig.system(5.0, 1000.0, spec)
    st = sys_.static_start()
    return sys_, st, rig.swing_state(sys_, st, np.array([0.0, 0.3, 0.0]), [np.zeros(3)])


def _run(spec: PayloadSpec, s0, rho: float = 0.8):
    """run_with_payload of the rig from s0, every step an output: (outputs, breaks), each
    output (t, payload centre (3,), its velocity (3,), sling tensions, work dict, E)."""
    sys_ = rig.system(5.0, 1000.0, spec)
    crane, out, breaks = sys_.crane, [], []

    def on_output(ws, share, work):
        sysn, full = share.system, share.full
        P = sysn.points(full.q, len(sysn.bodies) - 1)
        V = sysn.points(full.v, len(sysn.bodies) - 1)
        e = sysn.energies(full.t, full.q, full.v)["total"]
        out.append((full.t, P.mean(0), V.mean(0), sysn.sling_tensions(full.q), dict(work), e))

    run_with_payload(
        crane.parts, crane.mesh, T_END, DT, generalized_alpha(rho), 1, spec=spec, state=s0,
        limits=PlausibilityLimits(), breaks=breaks, on_output=on_output,
    )  # fmt: skip
    return out, breaks


def _break_load(spec: PayloadSpec, s0) -> tuple[float, np.ndarray, np.ndarray]:
    """A breaking load between the static tension and the free swing's peak (the largest
    sling), and the free swing's time and tension history."""
    sys_, st, _ = _swing(spec)
    free = run_payload(sys_.crane, spec, T_END, DT, generalized_alpha(0.8), state=s0)
    T = free.sling_tension.max(axis=1)
    T_static = float(sys_.sling_tensions(st.q).max())
    assert T.max() > 1.02 * T_static  # the centripetal part m v^2 / l
    return 0.5 * (T_static + float(T.max())), free.t, T


def test_the_only_sling_breaks_and_the_payload_falls_freely():
    # one vertical sling over the centre of mass: after the break nothing but gravity
    # acts on the payload (no drag on the rig), so its centre of mass moves on the
    # parabola x_b + v_b (t - t_b) + g (t - t_b)^2 / 2 from the break state. The bars'
    # forces are internal and the points' masses equal, so the centre's discrete motion
    # is that of a point under constant g, which generalized-alpha integrates exactly
    # once it restarts from consistent accelerations: to Newton's tolerance (1e-6 m of
    # the coordinates) and round-off
    spec0 = PayloadSpec(BODY, (Sling((0.0, 0.0, 0.3), 2.0, EA),))
    _, _, s0 = _swing(spec0)
    brk, t_free, T_free = _break_load(spec0, s0)
    first = int(np.argmax(T_free > brk))
    spec = dataclasses.replace(
        spec0,
        slings=(dataclasses.replace(spec0.slings[0], breaking_load=brk),),
        sling_break="drop",
    )
    out, breaks = _run(spec, s0)
    (b,) = breaks
    assert b.sling == 0 and b.t == pytest.approx(t_free[first], abs=1e-9)
    assert b.tension == pytest.approx(T_free[first], rel=1e-9) and b.tension > brk
    # the energy the sling held, from its tension alone: the tension-only axial law is
    # N = EA eps above the blend strain delta and EA (eps + delta)^2 / (4 delta) within
    # +-delta, so U = L0 EA (eps^2 / 2 + delta^2 / 6) with eps = N / EA (here eps = 4.2e-4:
    # the blend adds 1.9 % to the linear spring's L0 N^2 / (2 EA))
    eps, delta = b.tension / EA, spec.slack_strain
    assert eps > delta
    assert b.released_energy == pytest.approx(2.0 * EA * (eps**2 / 2 + delta**2 / 6), rel=1e-9)
    t = np.array([o[0] for o in out])
    k = int(np.argmin(np.abs(t - b.t)))
    assert t[k] == b.t and out[-1][0] == pytest.approx(T_END)
    assert all(o[3][0] == 0.0 for o in out[k:])  # the broken sling carries nothing
    g = np.array([0.0, 0.0, -rig.G])
    for tk, x, v, *_ in out[k + 1 :]:
        dt = tk - b.t
        np.testing.assert_allclose(x, out[k][1] + out[k][2] * dt + 0.5 * g * dt**2, atol=1e-5)
        np.testing.assert_allclose(v, out[k][2] + g * dt, atol=1e-5)
    assert out[-1][1][2] < out[k][1][2] - 1.0  # it fell (~ g t^2 / 2 over the rest)


def test_one_of_two_slings_breaks_the_other_takes_the_load_and_the_balance_books_the_loss():
    # two slings, the first with a breaking load between the static and the free swing's
    # peak tension: it breaks on the first step where the free swing's tension exceeds
    # that, and the payload swings on from the second. At the break the system's energy
    # drops by the strain energy the sling held (the raw energy jumps by -U), which the
    # work meter books as the loss ``sling_break``: the energy balance E - E(0) - net work
    # does not jump (its step there is an ordinary step's, ~1e-2 J here, against U ~ 3 J)
    slings = (Sling((-0.9, 0.0, 0.3), 2.0, EA), Sling((0.9, 0.0, 0.3), 2.0, EA))
    spec0 = PayloadSpec(BODY, slings)
    _, _, s0 = _swing(spec0)
    sys_, _, _ = _swing(spec0)
    free = run_payload(sys_.crane, spec0, T_END, DT, generalized_alpha(0.8), state=s0)
    T0 = free.sling_tension[:, 0]
    brk = 0.5 * (float(T0[0]) + float(T0.max()))
    first = int(np.argmax(brk < T0))
    spec = dataclasses.replace(
        spec0, slings=(dataclasses.replace(slings[0], breaking_load=brk), slings[1]),
        sling_break="drop",
    )  # fmt: skip
    out, breaks = _run(spec, s0)
    (b,) = breaks
    assert b.sling == 0 and b.t == pytest.approx(free.t[first], abs=1e-9)
    assert b.tension == pytest.approx(T0[first], rel=1e-9)
    assert out[-1][0] == pytest.approx(T_END)  # the run went on
    t = np.array([o[0] for o in out])
    k = int(np.argmin(np.abs(t - b.t)))
    assert t[k] == b.t and all(o[3][0] == 0.0 for o in out[k:])
    assert out[k][3][1] > 0.0  # the second sling holds the payload at the break
    e0 = out[0][5]
    res = np.array([o[5] - e0 - net_work(o[4]) for o in out])
    raw = np.array([o[5] - e0 for o in out])
    assert out[-1][4]["sling_break"] == b.released_energy > 1.0
    steps = np.abs(np.diff(res[: k + 1]))
    assert steps[-1] < 0.02 * b.released_energy and steps.max() < 0.05 * b.released_energy
    assert raw[k] - raw[k - 1] == pytest.approx(-b.released_energy, rel=0.05)


EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"


def _beam_lift(extra_sling0: str, extra_payload: str) -> str:
    text = EXAMPLE.read_text()
    old = "length = 2.0\nhook_point = 0"
    assert old in text and "sling_EA = 5e7" in text
    text = text.replace(old, old + extra_sling0, 1)
    return text.replace("sling_EA = 5e7", "sling_EA = 5e7" + extra_payload, 1)


def test_cranedyn_run_reports_the_break_and_goes_on(tmp_path, capsys):
    # beam-lift: the trolley's start loads sling 1 (index 0) from 19.620 kN at rest to
    # 19.64 kN at ~0.65 s; a breaking load of 19.64 kN breaks it there, and the run goes
    # on to its end with the beam on the other sling (whose tension then swings, to slack
    # as block and beam tip: the dynamics are the unit tests' above)
    sc = tmp_path / "break.toml"
    sc.write_text(_beam_lift("\nbreaking_load = 19640.0", '\nsling_break = "drop"'))
    out = tmp_path / "out"
    rc = main(["run", str(sc), "--out", str(out), "--t-end", "1.0", "--no-plots"])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and s["t_end_reached_s"] == pytest.approx(1.0)
    (b,) = s["sling_breaks"]
    assert b["sling"] == 0 and 0.5 < b["t_s"] < 0.8 and b["tension_N"] > 19640.0
    (w,) = [w for w in s["warnings"] if w["kind"] == "sling-broke"]
    assert w["t_s"] == b["t_s"] and "sling 0 broke at t =" in capsys.readouterr().out
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        t = ds["time"].values
        T1, T2 = ds["sling_1_tension"].values, ds["sling_2_tension"].values
    after = t >= b["t_s"] - 1e-9
    assert after.any() and np.all(T1[after] == 0.0) and np.all(T1[~after] > 19e3)
    assert np.all(np.isfinite(T2)) and T2[after][0] > 0.0  # the other one still holds it
    # the ParaView series draws the broken sling up to its break only
    pvd = export_vtk(out)
    frames = [f for _, part, f in read_pvd(pvd) if part == 2]
    n_lines = [len(meshio.read(pvd.parent / f).cells_dict.get("line", [])) for f in frames]
    assert n_lines == [1 if a else 2 for a in after]


def test_drop_is_refused_on_the_reeved_crane_and_unknown_values_name_the_key():
    with pytest.raises(ScenarioError, match=r"payload\.sling_break: 'drop' with hoist\.reeving"):
        load_scenario_text(
            _beam_lift("", '\nsling_break = "drop"') + '\n[hoist]\nreeving = "2-fall"\n'
        )
    with pytest.raises(ScenarioError, match=r"payload\.sling_break.*'stop' or 'drop'"):
        load_scenario_text(_beam_lift("", '\nsling_break = "snap"'))
