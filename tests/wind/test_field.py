"""Mean profile, gusts and the assembled wind field against their closed forms."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from cranedyn.wind import (
    MeanProfile,
    OperatingGust,
    SpeedTable,
    TurbulenceSpec,
    WindField,
    height_grid,
    iec_gust_amplitude,
    synthesize,
)


def test_power_and_log_profiles():
    p = MeanProfile(12.0, z_ref=10.0, kind="power", alpha=0.14)
    assert p.speed_at(40.0) == pytest.approx(12.0 * 4.0**0.14, rel=1e-14)
    lg = MeanProfile(12.0, z_ref=10.0, kind="log", z0=0.3)
    assert lg.speed_at(40.0) == pytest.approx(12.0 * np.log(40 / 0.3) / np.log(10 / 0.3), rel=1e-14)
    for prof in (p, lg):  # the derivative against central differences (h = 1e-4 m)
        z = np.array([3.0, 25.0, 70.0])
        _, dp = prof.shape(z)
        fd = (prof.shape(z + 1e-4)[0] - prof.shape(z - 1e-4)[0]) / 2e-4
        np.testing.assert_allclose(dp, fd, rtol=1e-7)
        assert prof.speed_at(0.0) == prof.speed_at(prof.z_min)  # held below z_min
    with pytest.raises(ValueError, match="profile kind"):
        MeanProfile(10.0, kind="cubic")


def test_operating_gust_shape():
    g = OperatingGust(amplitude=6.0, start=2.0)
    assert g.delta(1.9) == 0.0 and g.delta(2.0 + 10.5) == 0.0
    assert g.delta(2.0 + 10.5 / 2) == pytest.approx(0.74 * 6.0, rel=1e-14)
    t = np.linspace(2.0, 12.5, 20001)
    d = np.array([g.delta(x) for x in t])
    # the dip before the rise: the maximum of 0.37 sin(3x) 2 sin^2(x), x = pi tau / T in
    # (0, pi/3) (1 - cos 2x = 2 sin^2 x), by a bounded scalar search
    x = minimize_scalar(
        lambda x: -np.sin(3 * x) * 2 * np.sin(x) ** 2,
        bounds=(0, np.pi / 3),
        method="bounded",
        options={"xatol": 1e-12},
    )
    assert d.min() == pytest.approx(0.37 * 6.0 * x.fun, rel=1e-6)
    assert iec_gust_amplitude(2.0, 0.0, 42.0) == pytest.approx(6.6)
    assert iec_gust_amplitude(2.0, 0.0, 42.0, v_e1=15.0, v_hub=12.0) == pytest.approx(1.35 * 3.0)


def test_speed_table_from_csv(tmp_path):
    f = tmp_path / "gust.csv"
    f.write_text("t,U\n0,5\n10,15\n20,5\n")
    tab = SpeedTable.from_csv(f)
    assert tab.speed_at(5.0) == pytest.approx(10.0)
    assert tab.speed_at(-1.0) == 5.0 and tab.speed_at(99.0) == 5.0
    bad = tmp_path / "bad.csv"
    bad.write_text("time,U\n0,5\n")
    with pytest.raises(ValueError, match="'t'"):
        SpeedTable.from_csv(bad)
    with pytest.raises(ValueError, match="increase"):
        SpeedTable((0.0, 0.0), (1.0, 2.0))


def test_field_direction_profile_gust_and_table():
    prof = MeanProfile(10.0, z_ref=10.0, alpha=0.2)
    beta = np.deg2rad(30.0)
    w = WindField(prof, direction=beta, gust=OperatingGust(4.0, start=0.0))
    pts = np.array([[5.0, -3.0, 10.0], [0.0, 0.0, 40.0]])
    t = 10.5 / 2
    V, dV = w.velocity(t, pts)
    e = np.array([np.cos(beta), np.sin(beta), 0.0])
    np.testing.assert_allclose(V[0], (10.0 + 0.74 * 4.0) * e, rtol=1e-14)
    np.testing.assert_allclose(V[1], (10.0 * 4.0**0.2 + 0.74 * 4.0) * e, rtol=1e-14)
    np.testing.assert_allclose(dV[1], 10.0 * 0.2 * 4.0**0.2 / 40.0 * e, rtol=1e-14)
    # in the frame turned by theta the wind blows along beta - theta
    np.testing.assert_allclose(w.frame(beta)[0], [1.0, 0.0, 0.0], atol=1e-15)
    wt = WindField(prof, table=SpeedTable((0.0, 10.0), (0.0, 20.0)))
    assert wt.velocity(5.0, [[0, 0, 10.0]])[0][0, 0] == pytest.approx(10.0)


def test_turbulent_field_gradient_matches_differences():
    z = height_grid(1.0, 40.0, 2.5)
    box = synthesize(TurbulenceSpec(0.15, 28.0, seed=4, dt=0.5), 12.0, 10.0, z)
    w = WindField(MeanProfile(12.0), direction=0.3, turbulence=box)
    pts = np.array([[0.0, 0.0, 7.3], [1.0, 2.0, 22.2], [0.0, 0.0, 33.9]])  # off grid nodes
    V, dV = w.velocity(3.3, pts)
    h = 1e-5
    Vp, _ = w.velocity(3.3, pts + [0, 0, h])
    Vm, _ = w.velocity(3.3, pts - [0, 0, h])
    np.testing.assert_allclose(dV, (Vp - Vm) / (2 * h), rtol=1e-6, atol=1e-8)
    # the series is periodic in T and linear between samples
    Vt, _ = w.velocity(3.3 + box.period, pts)
    np.testing.assert_allclose(Vt, V, rtol=1e-12)
