"""The crane as an FMI 2.0 co-simulation FMU (pythonfmu), for fmpy, OpenModelica,
OSP, Simulink and other FMI hosts (docs/fmu.md).

* :func:`export_fmu` (``cranedyn fmu export``): write the FMU of a scenario;
* ``variables.py``: its inputs, outputs and parameters (units, descriptions);
* ``slave.py``: :class:`CraneCore`, the ClosedLoop behind the FMI calls;
* ``entry.py``: the script pythonfmu packs and its binary loads;
* ``xml.py``: units and initial unknowns added to pythonfmu's modelDescription.xml.
"""

from __future__ import annotations

from .export import export_fmu
from .slave import CraneCore, FMUInputError, rigid_drive_power
from .variables import INPUTS, OUTPUTS, PARAMETERS

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "PARAMETERS",
    "CraneCore",
    "FMUInputError",
    "export_fmu",
    "rigid_drive_power",
]
