"""``crane._slew_forces`` (the slewing frame's K_x eta + C_x eta' + f_x, four rows at a
time) gives the numbers of the one-row loop, bit for bit: each row's sums run over the
columns in the same order (the reference below is that loop in Python floats)."""

import numpy as np
import pytest

from cranedyn.system.crane import _slew_forces


def _one_row_at_a_time(Gy, G, P, fx, w, eta, etad, out):
    wd, wdd = float(w[0]), float(w[1])
    w2 = wd * wd
    for i in range(fx.shape[0]):
        ky = kp = cg = 0.0
        for j in range(fx.shape[0]):
            ky += float(Gy[i, j]) * float(eta[j])
            kp += float(P[i, j]) * float(eta[j])
            cg += float(G[i, j]) * float(etad[j])
        out[i] += float(fx[i]) + wdd * ky - w2 * kp + wd * cg


@pytest.mark.parametrize("n", [0, 1, 4, 7, 13, 40])
def test_slew_forces_equal_the_one_row_loop(n):
    rng = np.random.default_rng(n)
    Gy, G, P = (rng.standard_normal((n, n)) for _ in range(3))
    fx, eta, etad, base = (rng.standard_normal(n) for _ in range(4))
    w = np.array([0.0838, -0.021])  # 0.8 rpm and an angular acceleration [rad/s, rad/s^2]
    out = base.copy()
    ref = base.copy()
    _slew_forces(Gy, G, P, fx, w, eta, etad, out)
    _one_row_at_a_time(Gy, G, P, fx, w, eta, etad, ref)
    assert np.array_equal(out, ref)
