"""The campaign: a validated campaign file, its cases, and running them into a folder.

::

    from cranedyn.campaign import Campaign

    result = Campaign.from_file("my-campaign.toml").run("out", workers=2)   # LocalCluster
    result = Campaign.builtin("baselines").run("out", client=client)        # any Client
    result.table            # the tidy case table (pandas), also out/cases.parquet

The folder: ``campaign.toml`` (the campaign as given), ``cases/<id>/`` (each case's
results and case.json), ``cases.parquet``, ``campaign.nc``, ``campaign.json``
(docs/campaigns.md).
"""

from __future__ import annotations

import datetime
import os
import pathlib
import platform
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..io.folders import check_writable, make_output_folder
from ..io.lock import FolderLocked, RunLock
from .builtin import builtin_campaign_names, builtin_campaign_text
from .case import CASE_FILE, RERUN_STATUSES, read_record
from .design import Case, code_version, load_campaign_file, parse_campaign, plan_cases
from .errors import CampaignError
from .execute import Progress, run_dask, run_serial
from .schema import CampaignFile
from .tables import records_table, write_tables

__all__ = ["Campaign", "CampaignRefused", "CampaignResult"]


class CampaignRefused(ValueError):
    """The output folder cannot be used (not writable, another campaign writes it)."""


@dataclass
class CampaignResult:
    """What a campaign run left: its status ('completed' or 'interrupted'), the
    records of every case that has one, the tidy table and the files written."""

    status: str
    records: list
    table: Any
    files: dict
    counts: dict = field(default_factory=dict)  # status -> cases; "skipped", "run", "pending"
    info: dict = field(default_factory=dict)  # campaign.json


class Campaign:
    """A campaign (see the module docstring); build it with :meth:`from_file`,
    :meth:`from_text` or :meth:`builtin`."""

    def __init__(self, spec: CampaignFile, base_dir: str | os.PathLike[str] = ".", text: str = ""):
        self.spec = spec
        self.base_dir = pathlib.Path(base_dir).resolve()
        self.text = text
        self._cases: list[Case] | None = None

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Campaign:
        """The campaign of a TOML file (its base scenario file relative to it);
        CampaignError listing every problem, each naming its key."""
        spec, base_dir, text = load_campaign_file(path)
        c = cls(spec, base_dir, text)
        c.cases  # noqa: B018 (the factor and scenario checks: before anything runs)
        return c

    @classmethod
    def from_text(cls, text: str, base_dir: str | os.PathLike[str] = ".") -> Campaign:
        c = cls(parse_campaign(text, base_dir), base_dir, text)
        c.cases  # noqa: B018
        return c

    @classmethod
    def builtin(cls, name: str) -> Campaign:
        """A built-in campaign (:func:`~.builtin.builtin_campaign_names`)."""
        if name not in builtin_campaign_names():
            raise CampaignError(
                f"unknown built-in campaign {name!r}; available: {', '.join(builtin_campaign_names())}"
            )
        return cls.from_text(builtin_campaign_text(name))

    @property
    def name(self) -> str:
        return self.spec.campaign.name

    @property
    def cases(self) -> list[Case]:
        """Every case, in index order (planned once; CampaignError for a bad factor)."""
        if self._cases is None:
            self._cases = plan_cases(self.spec, self.base_dir)[0]
        return self._cases

    @property
    def factor_keys(self) -> dict[str, str]:
        """Factor label -> key."""
        return {f.label: f.key for f in self.spec.factors}

    def _warm_cases(self) -> list[dict]:
        """One case per (kind, plant, structure model): what each worker runs once."""
        seen, out = set(), []
        for c in self.cases:
            if c.scenario is None:
                continue
            k = (c.kind, c.plant, c.scenario["structure"]["model"])
            if k not in seen:
                seen.add(k)
                out.append(c.as_dict())
        return out

    def run(
        self,
        out: str | os.PathLike[str],
        *,
        client: Any = None,
        workers: int | None = None,
        scheduler: str | None = None,
        serial: bool = False,
        progress: bool = True,
        resume: bool = True,
    ) -> CampaignResult:
        """Run the cases that are not done yet into ``out`` and write the tables.

        Where: ``serial`` in this process; else Dask -- ``client``, a Client of
        ``scheduler`` (an address), or a LocalCluster of ``workers`` processes
        (default: the CPU count). ``resume=False`` runs every case again. Ctrl-C
        (KeyboardInterrupt) stops it: the result's status is 'interrupted' and the
        tables hold what finished (then the KeyboardInterrupt is raised again)."""
        outdir = pathlib.Path(out)
        try:
            make_output_folder(outdir, "--out")
            check_writable(outdir, "--out")
        except ValueError as err:
            raise CampaignRefused(str(err)) from None
        lock = RunLock(outdir)
        try:
            lock.acquire()
        except FolderLocked as err:
            raise CampaignRefused(f"--out = {str(outdir)!r}: {err.reason}") from None
        try:
            return self._run_locked(outdir, client, workers, scheduler, serial, progress, resume)
        finally:
            lock.release()

    def _run_locked(
        self,
        out: pathlib.Path,
        client: Any,
        workers: int | None,
        scheduler: str | None,
        serial: bool,
        progress: bool,
        resume: bool,
    ) -> CampaignResult:
        t0 = time.time()
        cases = self.cases
        (out / "cases").mkdir(exist_ok=True)
        if self.text:
            (out / "campaign.toml").write_text(self.text)
        records: dict[int, dict] = {}
        for c in cases:
            rec = read_record(out / "cases" / c.case_id)
            if (
                resume
                and rec is not None
                and rec.get("key") == c.key
                and rec.get("status") not in RERUN_STATUSES
            ):
                records[c.index] = rec
        skipped = len(records)
        todo = [c.as_dict() for c in cases if c.index not in records]
        for t in todo:  # a case that runs again starts from an empty record
            (out / "cases" / t["case"] / CASE_FILE).unlink(missing_ok=True)
        failed0 = sum(1 for r in records.values() if r["status"] != "completed")
        bar = Progress(len(cases), skipped, failed0, self.name, enabled=progress)

        def on_record(record: dict, running: int) -> None:
            records[int(record["index"])] = record
            bar.update(record, running)

        status, where = "completed", {}
        try:
            if not todo:
                where = {"workers": [], "scheduler": "none (nothing to run)"}
            elif serial:
                where = run_serial(todo, out, self._warm_cases(), on_record)
            else:
                where = run_dask(
                    todo,
                    out,
                    self._warm_cases(),
                    on_record,
                    client=client,
                    workers=workers,
                    scheduler=scheduler,
                )
        except KeyboardInterrupt:
            status = "interrupted"
        finally:
            bar.close()
            result = self._finish(out, records, status, where, t0, skipped)
        if status == "interrupted":
            raise CampaignInterrupted(result)
        return result

    def _finish(
        self,
        out: pathlib.Path,
        records: Mapping[int, dict],
        status: str,
        where: Mapping[str, Any],
        t0: float,
        skipped: int,
    ) -> CampaignResult:
        recs = [records[i] for i in sorted(records)]
        table = records_table(recs, list(self.factor_keys))
        counts: dict[str, int] = {}
        for r in recs:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
        n = len(self.cases)
        counts_all = {
            **counts,
            "cases": n,
            "skipped": skipped,
            "run": len(recs) - skipped,
            "pending": n - len(recs),
        }
        info = self.info(status, counts_all, recs, where, t0)
        files = write_tables(out, table, self.factor_keys, info)
        return CampaignResult(status, recs, table, files, counts_all, info)

    def info(
        self,
        status: str,
        counts: Mapping[str, int],
        records: list,
        where: Mapping[str, Any],
        t0: float,
    ) -> dict:
        """campaign.json: what ran, versions, seeds, failures, workers."""
        import dask
        import distributed
        import numpy
        import scipy

        from .. import __version__

        s = self.spec
        return {
            "name": s.campaign.name,
            "description": s.campaign.description,
            "status": status,
            "started": datetime.datetime.fromtimestamp(t0)
            .astimezone()
            .isoformat(timespec="seconds"),
            "finished": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "wall_s": time.time() - t0,
            "seed": s.campaign.seed,
            "code": code_version(),
            "versions": {
                "cranedyn": __version__,
                "python": platform.python_version(),
                "numpy": numpy.__version__,
                "scipy": scipy.__version__,
                "dask": dask.__version__,
                "distributed": distributed.__version__,
            },
            "campaign": s.model_dump(mode="json"),
            "base_scenario": s.base.scenario,
            "design": {
                "type": s.design.type,
                "samples": s.n_samples,
                "replicates": s.design.replicates,
                "paired": s.design.paired,
                "controllers": [c.label for c in s.controller_specs]
                if s.run.kind != "scenario"
                else [],
                "plants": list(s.run.plants) if s.run.kind != "scenario" else [],
                "factors": [
                    {
                        "name": f.label,
                        "key": f.key,
                        "range": f.range,
                        "values": f.values,
                        "levels": f.levels,
                        "distribution": f.distribution,
                    }
                    for f in s.factors
                ],
            },
            "counts": dict(counts),
            "failures": [
                {
                    "case": r["case"],
                    "controller": r["spec"]["controller"],
                    "plant": r["spec"]["plant"],
                    "factors": r["spec"]["factors"],
                    "status": r["status"],
                    "message": r.get("message", ""),
                }
                for r in records
                if r["status"] != "completed"
            ],
            "seeds": {
                r["case"]: {k: str(v) for k, v in r["spec"]["seeds"].items()} for r in records
            },
            "scheduler": where.get("scheduler", ""),
            "workers": list(where.get("workers", [])),
        }


class CampaignInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped the campaign; ``result`` is what it left (tables written)."""

    def __init__(self, result: CampaignResult):
        super().__init__("campaign interrupted")
        self.result = result
