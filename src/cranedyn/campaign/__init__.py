"""Campaigns: thousands of runs of one scenario family, on this machine's cores or a
Dask cluster (docs/campaigns.md).

A campaign file (TOML) names a base scenario and factors (any scenario key, sensor
noise and delay, controller parameters) sampled by a design (grid, Latin hypercube,
Monte Carlo; paired over controllers and plants), and :class:`Campaign` runs every case
into its own folder and writes the tidy table, an xarray Dataset and campaign.json.

Modules: :mod:`.schema` (the file's keys), :mod:`.design` (checks, sampling, seeds,
cases), :mod:`.case` (one case on a worker), :mod:`.execute` (serial / Dask),
:mod:`.tables` (the outputs), :mod:`.campaign` (the API), :mod:`.report` (figures).
"""

from .builtin import builtin_campaign_names, builtin_campaign_text
from .campaign import Campaign, CampaignInterrupted, CampaignRefused, CampaignResult
from .design import Case, load_campaign_file, parse_campaign, plan_cases
from .errors import CampaignError
from .schema import CampaignFile

__all__ = [
    "Campaign",
    "CampaignError",
    "CampaignFile",
    "CampaignInterrupted",
    "CampaignRefused",
    "CampaignResult",
    "Case",
    "builtin_campaign_names",
    "builtin_campaign_text",
    "load_campaign_file",
    "parse_campaign",
    "plan_cases",
]
