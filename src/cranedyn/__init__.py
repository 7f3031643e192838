"""cranedyn: flexible multibody dynamics of tower cranes (SI units throughout)."""

__version__ = "0.1.0"
