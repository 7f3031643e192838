"""Write a cable simulation to NetCDF (via xarray) with units on every variable."""

from __future__ import annotations

import pathlib

import numpy as np
import xarray as xr

from ..cable.model import CableResult


def cable_dataset(result: CableResult, attrs: dict | None = None) -> xr.Dataset:
    """An xarray Dataset of node positions, velocities, tensions and energies."""
    model = result.model
    tension = np.array([model.tension(t, q)[:, 0] for t, q in zip(result.t, result.q)])
    E = result.energies()
    ds = xr.Dataset(
        {
            "position": (
                ("time", "node", "xyz"),
                result.positions,
                {"units": "m", "long_name": "node position"},
            ),
            "velocity": (
                ("time", "node", "xyz"),
                result.velocities,
                {"units": "m s-1", "long_name": "node velocity"},
            ),
            "gradient": (
                ("time", "node", "xyz"),
                model.gradients(result.q),
                {"units": "1", "long_name": "node gradient dr/dp"},
            ),
            "material_coordinate": (
                ("time", "node"),
                result.s,
                {"units": "m", "long_name": "unstretched arc length at the node"},
            ),
            "tension": (
                ("time", "element"),
                tension,
                {"units": "N", "long_name": "axial force EA*eps at element midpoint"},
            ),
            "kinetic_energy": ("time", E["kinetic"], {"units": "J"}),
            "gravity_potential_energy": ("time", E["gravity"], {"units": "J"}),
            "strain_energy": ("time", E["strain"], {"units": "J"}),
        },
        coords={
            "time": ("time", result.t, {"units": "s"}),
            "xyz": ["x", "y", "z"],
        },
        attrs={"software": "cranedyn", **(attrs or {})},
    )
    return ds


def write_cable_netcdf(
    result: CableResult, path: str | pathlib.Path, attrs: dict | None = None
) -> pathlib.Path:
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cable_dataset(result, attrs).to_netcdf(path, engine="h5netcdf")
    return path
