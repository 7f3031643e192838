"""Physical constants used across cranedyn, each defined once (SI units)."""

G = 9.81
"""Gravitational acceleration [m/s^2]: the value of the paper's Tables 1 and 2 (Yu & Li 2025),
used by every default so that the built-in scenarios reproduce the paper's loads."""

GRAVITY_VECTOR = (0.0, 0.0, -G)
"""Gravity as a vector in the global frame (z up) [m/s^2]."""
