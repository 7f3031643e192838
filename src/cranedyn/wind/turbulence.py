"""Turbulent wind on a vertical line of heights, synthesised by pyconturb (docs/wind.md).

pyconturb (Rinker, DTU) draws, per frequency f_j = j/T, uniformly random phases and
correlates them across points by the Cholesky factor of the coherence matrix (the
Veers / Sandia method), with Fourier magnitudes sqrt(S(f_j) df / 2) scaled so that each
point's variance over the resolved band [1/T, 1/(2 dt)] is exactly sigma_k^2. The series
is periodic in T. cranedyn passes its own spectra (``spectra.psd``: one U, Lambda_1 and
sigma for all heights, as IEC 61400-1 prescribes) and pyconturb's "iec3d" coherence
(``spectra.coherence``).

The grid is one vertical line (y = 0) of heights z_min, z_min + dz, ..., >= z_max: the
mast, the hanging rope and the hook are close to one vertical line across the wind; the
lateral separation of points along a slewed jib (up to its radius) is not resolved, so
all points at one height see the same turbulence (a limitation, docs/wind.md). Between
grid heights and samples the field is interpolated linearly.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .spectra import SPECTRA, coherence_length, psd, sigma_ratios

MIN_PERIOD = 600.0  # s: the shortest synthesised period (IEC's 10-minute sigma)


@dataclass(frozen=True)
class TurbulenceSpec:
    """Turbulence settings: intensity I = sigma_u / U_ref [-]; spectrum "kaimal" or
    "von_karman"; Lambda_1 = length_scale [m] (IEC: ``spectra.iec_length_scale`` of the
    reference height); seed (reproducible); sample step dt [s] (Nyquist 1/(2 dt)), grid
    spacing dz [m]."""

    intensity: float
    length_scale: float
    spectrum: str = "kaimal"
    seed: int = 0
    dt: float = 0.1
    dz: float = 2.5

    def __post_init__(self) -> None:
        if self.spectrum not in SPECTRA:
            raise ValueError(f"spectrum must be one of {SPECTRA}, got {self.spectrum!r}")
        if not 0.0 <= self.intensity <= 1.0:
            raise ValueError(f"turbulence intensity must be in [0, 1], got {self.intensity}")
        for name in ("length_scale", "dt", "dz"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class TurbulenceBox:
    """Velocity fluctuations [m/s] (nt, nz, 3): components (u along the mean wind,
    v lateral to its left, w up) at times t (nt,) [s] and heights z (nz,) [m],
    periodic in T = nt dt."""

    t: np.ndarray
    z: np.ndarray
    uvw: np.ndarray

    @property
    def period(self) -> float:
        """T [s]."""
        return float(self.t[1] - self.t[0]) * self.t.size

    def sample(self, t: float, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Fluctuations (n, 3) [m/s] at time t [s] and heights z (n,) [m], and their
        height derivative (n, 3) [1/s] (linear interpolation: piecewise constant
        derivative, 0 outside the grid where the field is held)."""
        dt = float(self.t[1] - self.t[0])
        tau = (t / dt) % self.t.size
        i0 = int(np.floor(tau))
        a = tau - i0
        i1 = (i0 + 1) % self.t.size
        slab = (1.0 - a) * self.uvw[i0] + a * self.uvw[i1]  # (nz, 3)
        z = np.asarray(z, dtype=float)
        zg = self.z
        dz = float(zg[1] - zg[0]) if zg.size > 1 else 1.0
        x = np.clip((z - zg[0]) / dz, 0.0, max(zg.size - 1, 0))
        j = np.minimum(np.floor(x).astype(int), max(zg.size - 2, 0))
        b = (x - j)[:, None]
        if zg.size == 1:
            return np.repeat(slab[:1], z.size, axis=0), np.zeros((z.size, 3))
        val = (1.0 - b) * slab[j] + b * slab[j + 1]
        inside = ((z > zg[0]) & (z < zg[-1]))[:, None]
        der = np.where(inside, (slab[j + 1] - slab[j]) / dz, 0.0)
        return val, der


def height_grid(z_min: float, z_max: float, dz: float) -> np.ndarray:
    """Heights z_min, z_min + dz, ... up to the first >= z_max [m]."""
    n = max(int(np.ceil((z_max - z_min) / dz - 1e-9)), 1) + 1
    return z_min + dz * np.arange(n)


def synthesize(spec: TurbulenceSpec, U: float, duration: float, z: np.ndarray) -> TurbulenceBox:
    """Generate the fluctuations of ``spec`` for mean speed U [m/s] (at the reference
    height; it sets sigma_u = I U and the spectra's time scales) over at least
    ``duration`` [s] (and ``MIN_PERIOD``) at heights z [m] (one vertical line), with pyconturb.

    Reproducible: the same spec, U, duration and z give the same box. pyconturb seeds
    numpy's global generator; its state is restored afterwards.
    """
    import pandas as pd
    from pyconturb import gen_turb

    # IEC's sigma is the standard deviation over 10 minutes, and pyconturb scales each
    # point's series to sigma over the resolved band [1/T, 1/(2 dt)]: a shorter T would
    # put the variance of the unresolved slow band (55 % of Kaimal's u for T = 60 s at
    # L_u/U = 23 s) into the resolved frequencies. So T >= 600 s; a run uses its start.
    nt = int(np.ceil(max(duration, MIN_PERIOD) / spec.dt))
    nt += nt % 2  # even: the Nyquist term is real
    nt = max(nt, 4)
    T = nt * spec.dt
    z = np.asarray(z, dtype=float)
    nz = z.size
    sig_u = spec.intensity * U
    if sig_u == 0.0 or U == 0.0:
        return TurbulenceBox(np.arange(nt) * spec.dt, z, np.zeros((nt, nz, 3)))
    comps = np.tile([0, 1, 2], nz)
    spat = pd.DataFrame(
        np.vstack([comps, np.zeros(3 * nz), np.zeros(3 * nz), np.repeat(z, 3)]),
        index=["k", "x", "y", "z"],
        columns=[f"{'uvw'[k]}_p{i}" for i in range(nz) for k in range(3)],
    )
    ratios = np.asarray(sigma_ratios(spec.spectrum))

    def spec_func(f, spat_df, **_kw):
        k = spat_df.loc["k"].values.astype(int)
        return np.column_stack(
            [psd(spec.spectrum, int(kk), f, 1.0, U, spec.length_scale) for kk in k]
        )

    def sig_func(spat_df, **_kw):
        return sig_u * ratios[spat_df.loc["k"].values.astype(int)]

    def wsp_func(spat_df, **_kw):
        return np.zeros(spat_df.shape[1])

    state = np.random.get_state()
    try:
        with warnings.catch_warnings():
            # pyconturb's pandas calls (inplace=True) warn under pandas >= 3; harmless
            warnings.simplefilter("ignore")
            box = gen_turb(
                spat,
                T=T,
                nt=nt,
                coh_model="iec3d",
                wsp_func=wsp_func,
                sig_func=sig_func,
                spec_func=spec_func,
                seed=int(spec.seed),
                u_ref=U,
                l_c=coherence_length(0, spec.length_scale),
                nf_chunk=64,
            )
    finally:
        np.random.set_state(state)
    uvw = np.asarray(box.values, dtype=float).reshape(nt, nz, 3)
    return TurbulenceBox(np.arange(nt) * spec.dt, z, uvw)
