"""Results on disk: NetCDF (xarray, every variable with units), JSON summaries."""
