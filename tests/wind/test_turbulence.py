"""Generated turbulence against the closed forms of ``cranedyn.wind.spectra``.

Statistical tolerances (derived for these sample lengths): pyconturb gives every Fourier
coefficient X_j of a point a sum of phasors with uniform random phases and fixed
magnitudes, so E|X_j|^2 is the target and var|X_j|^2 <= (E|X_j|^2)^2 (the limit of many
phasors, the exponential distribution; E|X|^4 = 2 (sum c^2)^2 - sum c^4). An average of M
independent coefficients therefore has a relative standard deviation <= 1/sqrt(M); the
tests allow 4 of them (a fixed seed: the check is deterministic, and a correct generator
fails it with probability < 1e-4 per band).
"""

import itertools

import numpy as np
import pytest
from scipy.integrate import quad

from cranedyn.wind import TurbulenceSpec, coherence, psd, synthesize
from cranedyn.wind.spectra import coherence_length, sigma_ratios

U, I, LAM = 15.0, 0.15, 42.0
Z = np.array([20.0, 25.0, 35.0])
SEEDS = (1, 2, 3)
DT = 0.25


@pytest.fixture(scope="module")
def boxes():
    return [synthesize(TurbulenceSpec(I, LAM, seed=s, dt=DT), U, 600.0, Z) for s in SEEDS]


@pytest.mark.parametrize("spectrum", ["kaimal", "von_karman"])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_spectra_integrate_to_the_variance(spectrum, k):
    # Kaimal's integral is exactly sigma_k^2; von Karman's constant 70.8 is rounded
    # (the exact value makes the u integral 1): its integral is 1 - 1.3e-4 for u.
    sig = 2.0 * sigma_ratios(spectrum)[k]
    val, _ = quad(lambda f: psd(spectrum, k, f, 2.0, U, LAM), 0, np.inf, limit=400)
    tol = 1e-9 if spectrum == "kaimal" else 5e-4
    assert val / sig**2 == pytest.approx(1.0, abs=tol)


def test_reproducible_with_the_seed():
    a = synthesize(TurbulenceSpec(I, LAM, seed=7, dt=0.5), U, 10.0, Z)
    b = synthesize(TurbulenceSpec(I, LAM, seed=7, dt=0.5), U, 10.0, Z)
    c = synthesize(TurbulenceSpec(I, LAM, seed=8, dt=0.5), U, 10.0, Z)
    assert np.array_equal(a.uvw, b.uvw)
    assert not np.allclose(a.uvw, c.uvw)
    assert a.period == pytest.approx(600.0)  # the 10-minute minimum period


def _fft(box):
    nt = box.t.size
    return np.fft.rfft(box.uvw, axis=0) / nt  # (nf, nz, 3)


def test_variance(boxes):
    # The sample variance of each point is sum_j 2 |X_j|^2 (zero mean); pyconturb scales
    # its magnitudes so that its expectation is sigma_k^2, and its standard deviation is
    # <= sqrt(sum 4 a_j^4) / sigma^2 with a_j^2 = S(f_j) df / 2 (the bound above).
    nt = boxes[0].t.size
    f = np.arange(nt // 2 + 1) / (nt * DT)
    df = f[1]
    for k in range(3):
        S = psd("kaimal", k, f[1:], 1.0, U, LAM)
        a2 = S * df / 2 / (S.sum() * df)  # normalised to unit variance
        rel_sd = np.sqrt(np.sum(4 * a2**2))
        sig2 = (I * U * sigma_ratios("kaimal")[k]) ** 2
        var = np.array([b.uvw[:, :, k].var(axis=0) for b in boxes])  # (seeds, nz)
        # points at different heights are correlated: test each one
        for v in var.mean(axis=0):
            assert v / sig2 == pytest.approx(1.0, abs=4 * rel_sd / np.sqrt(len(boxes)))


def test_spectrum(boxes):
    # Band averages of the periodogram 2|X_j|^2/df against the target S(f_j) alpha^2,
    # alpha^2 = sigma^2 / sum_j S(f_j) df: the variance of the 10-minute band [1/T, f_N]
    # is sigma^2 (IEC's definition). alpha^2 - 1 is the closed form's variance outside
    # the band (below 1/T and above the Nyquist frequency), checked separately.
    nt = boxes[0].t.size
    T = nt * DT
    f = np.arange(nt // 2 + 1) / T
    df = 1.0 / T
    X = np.array([_fft(b) for b in boxes])  # (seeds, nf, nz, 3)
    edges = np.geomspace(2 * df, 1.0 / (2 * DT), 9)
    for k in range(3):
        S = psd("kaimal", k, f, 1.0, U, LAM)
        inband = S[1:].sum() * df
        outside = (
            1.0 - quad(lambda x: psd("kaimal", k, x, 1.0, U, LAM), 0.5 * df, f[-1] + 0.5 * df)[0]
        )
        # Riemann sum vs integral over the band: the midpoint rule's error, < 1e-3 here
        assert 1.0 / inband == pytest.approx(1.0 / (1.0 - outside), rel=2e-3)
        target = S / inband * (I * U * sigma_ratios("kaimal")[k]) ** 2
        P = 2 * np.abs(X[..., k]) ** 2 / df  # (seeds, nf, nz)
        for lo, hi in itertools.pairwise(edges):
            sel = (f >= lo) & (f < hi)
            M = sel.sum() * len(boxes)
            for iz in range(Z.size):
                est = P[:, sel, iz].mean()
                assert est / target[sel].mean() == pytest.approx(1.0, abs=4 / np.sqrt(M))


def test_coherence(boxes):
    # Co-coherence Re(sum X_a X_b*) / sqrt(sum |X_a|^2 sum |X_b|^2) over a frequency band
    # and the seeds, against the band average of the IEC closed form. For X_a = e^{i p1},
    # X_b = g e^{i p1} + sqrt(1 - g^2) e^{i p2}: Re(X_a X_b*) = g + sqrt(1 - g^2) cos(p1 - p2),
    # of mean g and variance (1 - g^2)/2, so the average of M has a standard deviation
    # sqrt((1 - g^2) / (2 M)); the normalisation by the sample powers adds O(1/M).
    nt = boxes[0].t.size
    f = np.arange(nt // 2 + 1) / (nt * DT)
    X = np.array([_fft(b) for b in boxes])
    edges = np.array([0.005, 0.02, 0.05, 0.1, 0.2])
    for k in range(3):
        lc = coherence_length(k, LAM)
        for a, b in [(0, 1), (1, 2), (0, 2)]:
            r = Z[b] - Z[a]
            for lo, hi in itertools.pairwise(edges):
                sel = (f >= lo) & (f < hi)
                Xa, Xb = X[:, sel, a, k], X[:, sel, b, k]
                M = Xa.size
                est = np.real(np.sum(Xa * np.conj(Xb))) / np.sqrt(
                    np.sum(np.abs(Xa) ** 2) * np.sum(np.abs(Xb) ** 2)
                )
                g = coherence(r, f[sel], U, lc)
                # weight the target like the estimator (by the band's power per frequency)
                w = np.abs(Xa) ** 2
                gt = float(np.sum(w * g[None, :]) / np.sum(w))
                tol = 4 * np.sqrt((1 - gt**2) / (2 * M)) + 2.0 / M
                assert est == pytest.approx(gt, abs=tol), (k, a, b, lo)
