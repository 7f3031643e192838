"""Linear-elastic isotropic steel (SI units: Pa, kg/m^3)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material.

    E    Young's modulus [Pa]
    nu   Poisson's ratio [-]
    rho  mass density [kg/m^3]
    fy   yield stress [Pa] (used only for utilisation checks)
    """

    name: str = "Q345"
    E: float = 206e9
    nu: float = 0.3
    rho: float = 7850.0
    fy: float = 345e6

    @property
    def G(self) -> float:
        """Shear modulus G = E / (2 (1 + nu)) [Pa]."""
        return self.E / (2.0 * (1.0 + self.nu))

    def allowable(self, safety_factor: float = 1.5) -> float:
        """Allowable stress fy / safety_factor [Pa]."""
        return self.fy / safety_factor


#: Chinese low-alloy structural steel Q345 (GB/T 1591), the paper's material.
Q345 = Material()
