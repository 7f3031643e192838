"""Wind: mean profile, IEC turbulence (pyconturb), gusts, the wind field (docs/wind.md)."""

from .field import WindField
from .gust import EOG_PERIOD, OperatingGust, SpeedTable, iec_gust_amplitude
from .profile import MeanProfile
from .spectra import coherence, iec_length_scale, psd
from .turbulence import TurbulenceBox, TurbulenceSpec, height_grid, synthesize

__all__ = [
    "EOG_PERIOD",
    "MeanProfile",
    "OperatingGust",
    "SpeedTable",
    "TurbulenceBox",
    "TurbulenceSpec",
    "WindField",
    "coherence",
    "height_grid",
    "iec_gust_amplitude",
    "iec_length_scale",
    "psd",
    "synthesize",
]
