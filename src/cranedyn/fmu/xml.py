"""What pythonfmu 0.7 leaves out of modelDescription.xml: units and the initial unknowns.

* :class:`UnitReal`: a pythonfmu ``Real`` with a ``unit`` attribute (FMI 2.0: the name
  of a ``<Unit>`` of ``<UnitDefinitions>``).
* :func:`complete_model_description`: inserts ``<UnitDefinitions>`` (each unit of
  ``variables.UNITS`` that is used, with its SI base-unit exponents) where the FMI 2.0
  schema puts it (after the ``<CoSimulation>`` element), and
  ``<ModelStructure><InitialUnknowns>`` listing every output with initial="calculated"
  (FMI 2.0 section 2.2.8 requires them; their value is computed at the static start).
"""

from __future__ import annotations

from typing import Any
from xml.etree.ElementTree import Element, SubElement

from pythonfmu.variables import Real

from .variables import UNITS

__all__ = ["UnitReal", "complete_model_description"]


class UnitReal(Real):
    """A Real variable with an SI unit (a key of ``variables.UNITS``)."""

    def __init__(self, name: str, unit: str, **kwargs: Any) -> None:
        if unit not in UNITS:
            raise ValueError(f"unit {unit!r} of {name}: not in variables.UNITS")
        super().__init__(name, **kwargs)
        self.unit = unit

    def to_xml(self) -> Element:
        node: Element = super().to_xml()
        real = node.find("Real")
        if real is not None and self.unit != "1":
            real.set("unit", self.unit)
        return node


def complete_model_description(root: Element) -> Element:
    """Add the unit definitions and the initial unknowns to pythonfmu's description."""
    used = sorted(
        {
            r.get("unit", "")
            for r in root.iter("Real")
            if r.get("unit") is not None and r.get("unit") in UNITS
        }
    )
    if used:
        units = Element("UnitDefinitions")
        for name in used:
            unit = SubElement(units, "Unit", {"name": name})
            SubElement(unit, "BaseUnit", {k: str(v) for k, v in UNITS[name].items()})
        cs = root.find("CoSimulation")
        pos = list(root).index(cs) + 1 if cs is not None else 0
        root.insert(pos, units)
    variables = root.find("ModelVariables")
    structure = root.find("ModelStructure")
    if variables is not None and structure is not None:
        initial = [
            str(i + 1)
            for i, v in enumerate(variables)
            if v.get("causality") == "output" and v.get("initial", "calculated") == "calculated"
        ]
        if initial:
            node = SubElement(structure, "InitialUnknowns")
            for index in initial:
                SubElement(node, "Unknown", {"index": index})
    return root
