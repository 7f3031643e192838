"""Running a campaign's cases: serially in this process, or on Dask distributed (a
LocalCluster on this machine's cores, or any scheduler by address, or a Client).

* Set-up once per worker process: a :class:`~.plugin.CampaignPlugin` (a WorkerPlugin) runs
  :func:`.case.worker_setup` when a worker starts -- the structure memo on, the
  kernels loaded by one control period of each kind of case -- so no case pays it.
* Each case writes its own folder and record (:mod:`.case`); the records come back to
  this process as they finish, in whatever order, and the numbers of a case depend
  only on its spec (seeds included), never on the worker or the order.
* Resuming: a case whose folder holds a record with the same key (the case's full
  scenario, controller, plant, sensors, seeds and the code version) and a final status
  is not run again.
* Ctrl-C (KeyboardInterrupt; the CLI turns SIGTERM into one too): the cases still to
  run are cancelled, the cluster is closed, and the caller writes the tables of what
  finished; cases that were running leave no record and run again on resume.

The workers must see the output folder at the same path (a shared file system for a
remote cluster): each writes its cases' folders there.
"""

from __future__ import annotations

import contextlib
import logging
import math
import os
import pathlib
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any

from .case import run_case, worker_setup

__all__ = ["Progress", "run_dask", "run_serial"]

Record = dict[str, Any]


class Progress:
    """The progress bar over cases (tqdm on stderr): done, failed, running, ETA."""

    def __init__(self, total: int, done: int, failed: int, desc: str, enabled: bool = True):
        self.failed, self.running = failed, 0
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(
                total=total,
                initial=done,
                desc=desc,
                unit="case",
                file=sys.stderr,
                dynamic_ncols=True,
                bar_format="{desc}: {n}/{total} done |{bar}|{postfix} [{elapsed}<{remaining}]",
            )
            self._post()

    def _post(self) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(f"failed {self.failed}, running {self.running}", refresh=True)

    def update(self, record: Mapping[str, Any] | None, running: int) -> None:
        self.running = running
        if record is not None:
            if record["status"] != "completed":
                self.failed += 1
            if self.bar is not None:
                self.bar.update(1)
        self._post()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_serial(
    cases: Sequence[Mapping[str, Any]],
    out: pathlib.Path,
    warm: Sequence[Mapping[str, Any]],
    on_record: Callable[[Record, int], object],
) -> dict:
    """Run the cases one after another in this process."""
    info = worker_setup(warm)
    for i, case in enumerate(cases):
        on_record(run_case(case, str(out)), 1 if i < len(cases) - 1 else 0)
    return {"workers": [info], "scheduler": "serial (this process)"}


def run_dask(
    cases: Sequence[Mapping[str, Any]],
    out: pathlib.Path,
    warm: Sequence[Mapping[str, Any]],
    on_record: Callable[[Record, int], object],
    *,
    client: Any = None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> dict:
    """Run the cases on Dask: ``client`` if given, else a Client of ``scheduler`` (an
    address), else a LocalCluster of ``workers`` processes (default: the CPU count),
    one thread each (the kernels hold the GIL; processes run cases side by side)."""
    from distributed import Client, LocalCluster, as_completed

    from .plugin import CampaignPlugin

    owned: list[Any] = []
    # the progress bar is the display: distributed's INFO lines (workers starting, the
    # nanny killing its worker at close) are not for the campaign's user
    log = logging.getLogger("distributed")
    level = log.level
    log.setLevel(max(level, logging.WARNING))
    try:
        if client is None:
            if scheduler is not None:
                client = Client(scheduler)
                owned.append(client)
            else:
                n = workers or os.cpu_count() or 1
                cluster = LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # the progress bar is the display, and a case's failure is in its record;
                    # a worker losing the scheduler at close (after Ctrl-C) is no news
                    silence_logs=logging.CRITICAL,
                )
                owned.append(cluster)
                client = Client(cluster)
                owned.insert(0, client)
        client.register_plugin(CampaignPlugin(warm), name=CampaignPlugin.name)
        threads = max(1, sum(client.nthreads().values()))
        futures = [
            client.submit(
                run_case,
                case,
                str(out),
                key=f"cranedyn-case-{case['case']}-{case['key'][:16]}",
                pure=False,
                retries=0,
            )
            for case in cases
        ]
        by_key = {f.key: c for f, c in zip(futures, cases, strict=True)}
        left = len(futures)
        try:
            for fut in _completed(as_completed(futures)):
                left -= 1
                if fut.status == "finished":
                    record = fut.result()
                else:  # the worker died or the task could not run: the case's record
                    record = _error_record(by_key[fut.key], out, fut)
                on_record(record, min(threads, left))
                fut.release()
        except BaseException:
            client.cancel(futures, force=True)
            raise
        workers_info = [
            dict(pid=v.get("pid"), host=v.get("host"), setup_s=v.get("setup_s"), address=a)
            for a, v in client.run(lambda: worker_setup()).items()
        ]
        return {"workers": workers_info, "scheduler": str(client.scheduler.address)}
    finally:
        for o in owned:
            with contextlib.suppress(Exception):  # closing after Ctrl-C: best effort
                o.close()
        log.setLevel(level)


def _completed(ac: Any) -> Iterator[Any]:
    yield from ac


def _error_record(case: Mapping[str, Any], out: pathlib.Path, fut: Any) -> Record:
    """A record for a case whose task failed outside run_case (its worker died)."""
    from .case import CASE_FILE, _write_record

    try:
        exc = fut.exception(timeout=5)
        msg = f"{type(exc).__name__}: {exc}"
    except Exception as err:  # the exception itself could not be fetched
        msg = f"the task failed ({type(err).__name__}: {err})"
    record = {
        "case": case["case"],
        "index": case["index"],
        "key": case["key"],
        "spec": dict(case),
        "worker": {"pid": None, "host": None},
        "worker_setup_s": math.nan,
        "status": "error",
        "message": " ".join(msg.split())[:1000],
        "metrics": {},
        "summary_digest": "",
        "series_digest": "",
        "wall_s": math.nan,
        "finished": time.time(),
    }
    d = out / "cases" / case["case"]
    d.mkdir(parents=True, exist_ok=True)
    if not (d / CASE_FILE).exists():
        _write_record(d, record)
    return record
