"""Cross-section data of a cable (rope) in SI units."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class CableSection:
    """Section stiffness and mass of a cable.

    EA: axial stiffness [N]; EI: bending stiffness [N m^2]; rhoA: mass per unit
    unstretched length [kg/m]; damping: axial Kelvin-Voigt coefficient D [N s], the
    axial force per unit strain rate (D = EA * tau with tau a retardation time [s]).

    tension_only: a rope cannot push. True (the scenario default, rope.tension_only;
    False here, so the element stays the plain ANCF cable/beam of the verification
    cases, whose stress-free state must carry no force): the axial force is the
    tension-only law N(eps) of ``cable.element.axial_force`` -- EA eps above the strain
    slack_strain = delta [-], zero below -delta, a C1 quadratic blend between -- so the
    rope goes slack in compression; False: the linear law N = EA eps in tension and
    compression (a bar). See docs/cable.md, "Tension-only axial law".
    """

    EA: float
    EI: float
    rhoA: float
    damping: float = 0.0
    tension_only: bool = False
    slack_strain: float = 1e-4

    def __post_init__(self):
        for name, lo in (("EA", 0.0), ("EI", 0.0), ("rhoA", 0.0)):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > lo):
                raise ValueError(f"section.{name} = {v!r}: must be a finite number > {lo}")
        if not (math.isfinite(self.damping) and self.damping >= 0.0):
            raise ValueError(f"section.damping = {self.damping!r}: must be finite and >= 0")
        if not isinstance(self.tension_only, bool):
            raise ValueError(f"section.tension_only = {self.tension_only!r}: must be true or false")
        if not (math.isfinite(self.slack_strain) and 0.0 < self.slack_strain <= 1e-2):
            raise ValueError(
                f"section.slack_strain = {self.slack_strain!r}: must be in (0, 1e-2] [-]"
            )

    @property
    def slack(self) -> float:
        """The element kernels' ``slack`` argument [-]: delta with the tension-only law,
        0 for the linear one."""
        return float(self.slack_strain) if self.tension_only else 0.0

    @classmethod
    def circular(
        cls,
        radius: float,
        E: float,
        rho: float,
        bending_factor: float = 1.0,
        damping_time: float = 0.0,
        tension_only: bool = False,
        slack_strain: float = 1e-4,
    ) -> CableSection:
        """Solid circular section of radius [m], Young's modulus E [Pa], density rho [kg/m^3].

        bending_factor scales I = pi r^4 / 4 (a stranded wire rope bends far more easily
        than a solid bar; 1 = solid). damping_time tau [s] gives D = EA tau;
        tension_only, slack_strain: the axial law (see the class).
        """
        if not (radius > 0 and math.isfinite(radius)):
            raise ValueError(f"radius = {radius!r}: must be > 0 [m]")
        A = math.pi * radius**2
        I = math.pi * radius**4 / 4.0 * bending_factor
        return cls(
            EA=E * A,
            EI=E * I,
            rhoA=rho * A,
            damping=E * A * damping_time,
            tension_only=tension_only,
            slack_strain=slack_strain,
        )
