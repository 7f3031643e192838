"""Closed forms of the turbulence model: IEC 61400-1 Kaimal and von Karman spectra and the
IEC exponential coherence (docs/wind.md). The synthesis (``turbulence.py``) takes its
spectra from here, and the tests check the generated series against the same formulas.

Kaimal (IEC 61400-1 Ed. 3, Annex B), one-sided, for component k = u, v, w:

    S_k(f) = 4 sigma_k^2 (L_k / U) / (1 + 6 f L_k / U)^(5/3),
    L_u, L_v, L_w = 8.1, 2.7, 0.66 Lambda_1,   sigma_v = 0.8 sigma_u, sigma_w = 0.5 sigma_u

von Karman (isotropic, IEC 61400-1 Ed. 2 Annex B), L = 3.5 Lambda_1, sigma_v = sigma_w = sigma_u:

    S_u(f) = 4 sigma^2 (L/U) / (1 + 70.8 (f L/U)^2)^(5/6)
    S_v(f) = S_w(f) = 4 sigma^2 (L/U) (1 + 755.2 (f L/U)^2) / (1 + 283.2 (f L/U)^2)^(11/6)

Coherence of one component at two points a distance r apart across the mean wind:

    coh(r, f) = exp(-12 sqrt((f r / U)^2 + (0.12 r / L_c)^2)),   L_c = 8.1 Lambda_1 (u)

(the "iec3d" extension of pyconturb scales L_c with L_k / L_u for v and w).
Lambda_1 = 0.7 z_hub for z_hub < 60 m, else 42 m (``iec_length_scale``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

SPECTRA = ("kaimal", "von_karman")
KAIMAL_LENGTHS = (8.1, 2.7, 0.66)  # L_k / Lambda_1, k = u, v, w
KAIMAL_SIGMA = (1.0, 0.8, 0.5)  # sigma_k / sigma_u
VON_KARMAN_LENGTH = 3.5  # L / Lambda_1
COHERENCE_LENGTH = 8.1  # L_c / Lambda_1 (u)


def iec_length_scale(z_hub: float) -> float:
    """IEC 61400-1 turbulence scale parameter Lambda_1 [m] at height z_hub [m]."""
    return 0.7 * z_hub if z_hub < 60.0 else 42.0


def sigma_ratios(spectrum: str) -> tuple[float, float, float]:
    """sigma_k / sigma_u for k = u, v, w."""
    return KAIMAL_SIGMA if spectrum == "kaimal" else (1.0, 1.0, 1.0)


def psd(spectrum: str, k: int, f: ArrayLike, sigma_u: float, U: float, lam: float) -> np.ndarray:
    """One-sided PSD S_k(f) [m^2/s] of component k (0 = u along the mean wind, 1 = v
    lateral, 2 = w vertical) at frequencies f [Hz]; sigma_u [m/s], mean speed U [m/s],
    Lambda_1 = lam [m]. Integrates to sigma_k^2 over f in [0, inf)."""
    f = np.asarray(f, dtype=float)
    sig = sigma_u * sigma_ratios(spectrum)[k]
    if spectrum == "kaimal":
        tau = KAIMAL_LENGTHS[k] * lam / U
        return 4.0 * sig**2 * tau / (1.0 + 6.0 * f * tau) ** (5.0 / 3.0)
    if spectrum != "von_karman":
        raise ValueError(f"spectrum must be one of {SPECTRA}, got {spectrum!r}")
    tau = VON_KARMAN_LENGTH * lam / U
    if k == 0:
        return 4.0 * sig**2 * tau / (1.0 + 70.8 * (f * tau) ** 2) ** (5.0 / 6.0)
    x = f * tau
    return 4.0 * sig**2 * tau * (1.0 + 755.2 * x**2) / (1.0 + 283.2 * x**2) ** (11.0 / 6.0)


def coherence_length(k: int, lam: float) -> float:
    """L_c [m] of component k (IEC for u; pyconturb's iec3d scaling for v, w)."""
    return COHERENCE_LENGTH * lam * KAIMAL_LENGTHS[k] / KAIMAL_LENGTHS[0]


def coherence(r: ArrayLike, f: ArrayLike, U: float, lc: float) -> np.ndarray:
    """IEC coherence exp(-12 sqrt((f r/U)^2 + (0.12 r/L_c)^2)) [-]; r [m], f [Hz]."""
    r = np.asarray(r, dtype=float)
    f = np.asarray(f, dtype=float)
    return np.exp(-12.0 * np.abs(r) * np.sqrt((f / U) ** 2 + (0.12 / lc) ** 2))
