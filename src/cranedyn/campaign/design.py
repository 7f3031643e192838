"""From a campaign file to its cases: loading, checks against the scenario schema, the
sampling design and the seeds.

Order of the cases (their index): sample, replicate, controller, plant. Seeds come from
``numpy.random.SeedSequence(campaign.seed, spawn_key=(stream, group, sample,
replicate))`` -- a pure function of the campaign's seed and the case's place in the
design, never of the order in which cases run:

* stream 0: the design's unit-hypercube sample (one per group);
* stream 1: the sensors' noise of the case (``ClosedLoop(seed=...)``);
* stream 2: the wind seed (written to the scenario key ``seeds.wind`` names).

``group`` is 0 in a paired design (every controller and plant sees the same sample and
the same noise) and the controller's position otherwise.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import pathlib
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import ValidationError
from scipy.stats import qmc

from .. import __version__
from ..control.loop import closed_loop_refusals
from ..control.sensors import MEASUREMENTS
from ..io.cache import code_digest
from ..scenario import Scenario, ScenarioError, load_any_scenario, validate_scenario
from ..scenario.errors import validation_messages
from .controllers import controller_params, make_controller
from .errors import CampaignError
from .schema import CampaignFile, ControllerSpec, FactorSpec

__all__ = [
    "Case",
    "apply_key",
    "code_version",
    "derive_seed",
    "load_campaign_file",
    "parse_campaign",
    "plan_cases",
]

STREAM_SAMPLING, STREAM_NOISE, STREAM_WIND = 0, 1, 2
MAX_FILE_BYTES = 8 * 2**20

# the packages whose code decides a case's numbers (the CLI and the figures do not)
_RESULT_PACKAGES = tuple(
    sorted(
        p.stem if p.is_file() else p.name
        for p in pathlib.Path(__file__).resolve().parent.parent.iterdir()
        if (p.is_dir() and (p / "__init__.py").exists() and p.name not in ("cli", "viz"))
        or (p.is_file() and p.suffix == ".py")
    )
)


def code_version() -> str:
    """``<version>+<digest>``: cranedyn's version and the SHA-256 (first 16 hex digits)
    of the source of every package that decides a case's numbers (all but cli, viz)."""
    return f"{__version__}+{code_digest(_RESULT_PACKAGES)[:16]}"


def derive_seed(seed: int, *spawn_key: int, bits: int = 63) -> int:
    """A seed in [0, 2**bits) (bits <= 64) from the campaign seed and a place in the
    design; the wind's seed takes 32 bits, the range of the scenario's ``wind.seed``."""
    ss = np.random.SeedSequence(seed, spawn_key=tuple(int(k) for k in spawn_key))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(64 - bits))


# ----------------------------------------------------------------------------- loading
def load_campaign_file(path: str | os.PathLike[str]) -> tuple[CampaignFile, pathlib.Path, str]:
    """(the validated campaign, its folder, its text) of a TOML file; CampaignError."""
    p = pathlib.Path(path)
    try:
        if not p.is_file():
            raise CampaignError(f"{p}: no such campaign file (or not a regular file)")
        if p.stat().st_size > MAX_FILE_BYTES:
            raise CampaignError(f"{p}: {p.stat().st_size} bytes; allowed: at most 8 MiB")
        text = p.read_bytes().decode("utf-8")
    except UnicodeDecodeError as err:
        raise CampaignError(f"{p}: not UTF-8 text ({err.reason} at byte {err.start})") from None
    except OSError as err:
        raise CampaignError(f"{p}: cannot be read ({err.strerror or err})") from None
    return parse_campaign(text, p.parent, source=str(p)), p.parent, text


def parse_campaign(
    text: str, base_dir: str | os.PathLike[str] = ".", source: str | None = None
) -> CampaignFile:
    """The validated campaign of TOML ``text`` (CampaignError listing every problem)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CampaignError(f"not valid TOML: {err}", source) from None
    return validate_campaign(data, source)


def validate_campaign(data: Mapping[str, Any], source: str | None = None) -> CampaignFile:
    """The validated campaign of parsed TOML data (strict: no string taken for a number)."""
    try:
        return CampaignFile.model_validate_json(json.dumps(data, default=str), strict=True)
    except ValidationError as err:
        raise CampaignError(validation_messages(err, CampaignFile), source) from None
    except ScenarioError as err:
        raise CampaignError(err.errors, source) from None


# ----------------------------------------------------------------------------- keys
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[\d+\])?$")


def apply_key(data: dict, key: str, value: Any) -> None:
    """Set the dotted ``key`` (an index in brackets: ``motion.path.start[1]``) in the
    nested dicts/lists ``data``; ValueError naming the part that does not exist."""
    parts = key.split(".")
    if not all(_KEY.match(p) for p in parts):
        raise ValueError(
            f"{key!r}: not a dotted key; allowed: names joined by '.', an index in "
            "brackets (e.g. 'motion.path.start[1]')"
        )
    node: Any = data
    for i, part in enumerate(parts):
        name, _, idx = part.partition("[")
        last = i == len(parts) - 1
        if not isinstance(node, dict):
            raise ValueError(f"{key!r}: {'.'.join(parts[:i])} is not a table")
        if idx:
            seq = node.get(name)
            k = int(idx[:-1])
            if not isinstance(seq, list) or k >= len(seq):
                raise ValueError(
                    f"{key!r}: {'.'.join(parts[: i + 1])} does not exist in the base "
                    f"scenario ({name} = {seq!r})"
                )
            if last:
                seq[k] = value
            else:
                node = seq[k]
        elif last:
            node[name] = value
        else:
            node = node.setdefault(name, {})


# ----------------------------------------------------------------------------- cases
@dataclass(frozen=True)
class Case:
    """One run of a campaign: everything it needs, as plain data (sent to a worker)."""

    index: int
    sample: int
    replicate: int
    kind: str  # "closed-loop" | "scenario"
    controller: str  # label ("" for scenario campaigns)
    controller_type: str
    controller_params: dict
    plant: str  # "flexible" | "rigid" ("" for scenario campaigns)
    factors: dict  # factor label -> value
    scenario: dict | None  # the case's scenario (validated data), None when refused
    base_dir: str
    sensors: dict | None  # measurement -> {"noise": std, "delay": s}; None: all, ideal
    seeds: dict  # stream name -> seed
    period: float  # [s] control period
    t_end: float | str  # [s], "auto" or "scenario"
    code: str  # code_version()
    error: str = ""  # why the case was refused before it ran (a bad sampled value)
    key: str = field(default="")

    @property
    def case_id(self) -> str:
        return f"{self.index:05d}"

    def spec(self) -> dict:
        """What the case's key is made of (everything that decides its numbers)."""
        return {
            "kind": self.kind,
            "scenario": self.scenario,
            "controller_type": self.controller_type,
            "controller_params": self.controller_params,
            "controller": self.controller,
            "plant": self.plant,
            "sensors": self.sensors,
            "seeds": self.seeds,
            "period": self.period,
            "t_end": self.t_end,
            "code": self.code,
        }

    def as_dict(self) -> dict:
        return {
            "index": self.index,
            "case": self.case_id,
            "sample": self.sample,
            "replicate": self.replicate,
            "kind": self.kind,
            "controller": self.controller,
            "controller_type": self.controller_type,
            "controller_params": self.controller_params,
            "plant": self.plant,
            "factors": self.factors,
            "scenario": self.scenario,
            "base_dir": self.base_dir,
            "sensors": self.sensors,
            "seeds": self.seeds,
            "period": self.period,
            "t_end": self.t_end,
            "code": self.code,
            "error": self.error,
            "key": self.key,
        }


def case_key(spec: Mapping[str, Any]) -> str:
    """SHA-256 of a case's spec (canonical JSON): the resume key."""
    blob = json.dumps(spec, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def _unit_samples(c: CampaignFile, group: int) -> np.ndarray:
    """The design's points in the unit hypercube, (n_samples, n_factors)."""
    d, n, k = c.design, c.n_samples, len(c.factors)
    rng = np.random.default_rng(derive_seed(c.campaign.seed, STREAM_SAMPLING, group))
    if k == 0:
        return np.zeros((n, 0))
    if d.type == "lhs":
        return np.asarray(qmc.LatinHypercube(d=k, seed=rng).random(n))
    return rng.random((n, k))


def _value(f: FactorSpec, u: float) -> Any:
    if f.values is not None:
        return f.values[min(int(u * len(f.values)), len(f.values) - 1)]
    assert f.range is not None
    lo, hi = f.range
    if f.distribution == "log-uniform":
        return float(math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))))
    return float(lo + u * (hi - lo))


def _levels(f: FactorSpec) -> list[Any]:
    if f.values is not None:
        return list(f.values)
    assert f.range is not None and f.levels is not None
    lo, hi = f.range
    if f.distribution == "log-uniform":
        return [float(v) for v in np.geomspace(lo, hi, f.levels)]
    return [float(v) for v in np.linspace(lo, hi, f.levels)]


def sample_table(c: CampaignFile, group: int = 0) -> list[dict]:
    """The design's samples: a list of {factor label: value}."""
    if c.design.type == "grid":
        combos = itertools.product(*(_levels(f) for f in c.factors))
        return [dict(zip((f.label for f in c.factors), combo, strict=True)) for combo in combos]
    U = _unit_samples(c, group)
    return [
        {f.label: _value(f, float(u)) for f, u in zip(c.factors, row, strict=True)} for row in U
    ]


def _kind_of(key: str) -> str:
    head = key.split(".", 1)[0]
    return head if head in ("sensors", "controller") else "scenario"


def check_factors(c: CampaignFile, base: Scenario) -> list[str]:
    """The problems of the factors' keys and ranges, each naming the factor: keys that
    do not exist, ranges the scenario (at the range's ends, every other key at its base
    value) or the sensor / controller refuses."""
    errors: list[str] = []
    labels = {s.label: s for s in c.controller_specs}
    base_data = base.model_dump(mode="json", exclude_none=True)
    if c.run.kind == "closed-loop":
        for i, spec in enumerate(c.controller_specs):
            try:
                make_controller(spec.type, spec.params)
            except (TypeError, ValueError) as err:
                errors.append(f"run.controllers[{i}] ({spec.label}).params: {err}")
    for i, f in enumerate(c.factors):
        where = f"factors[{i}] ({f.key})"
        ends = list(f.values) if f.values is not None else list(f.range or ())
        kind = _kind_of(f.key)
        if kind == "sensors":
            parts = f.key.split(".")
            if (
                len(parts) != 3
                or parts[1] not in MEASUREMENTS
                or parts[2] not in ("noise", "delay")
            ):
                errors.append(
                    f"{where}: unknown sensor key; allowed: sensors.<measurement>.noise or "
                    f".delay, measurement one of {', '.join(MEASUREMENTS)}"
                )
                continue
            hi = 60.0 if parts[2] == "delay" else math.inf
            bad = [v for v in ends if not (isinstance(v, (int, float)) and 0 <= v <= hi)]
            if bad:
                errors.append(
                    f"{where}: value(s) {bad} out of range; allowed: "
                    + ("0 .. 60 [s]" if parts[2] == "delay" else ">= 0 [unit of the measurement]")
                )
            if c.run.kind == "scenario":
                errors.append(f"{where}: sensors need run.kind = 'closed-loop'")
        elif kind == "controller":
            parts = f.key.split(".")
            if len(parts) != 3 or parts[1] not in labels:
                errors.append(
                    f"{where}: unknown controller key; allowed: controller.<label>.<param>, "
                    f"label one of {', '.join(labels)}"
                )
                continue
            spec = labels[parts[1]]
            if parts[2] not in controller_params(spec.type):
                errors.append(
                    f"{where}: controller {spec.label!r} ({spec.type}) has no parameter "
                    f"{parts[2]!r}; allowed: {', '.join(controller_params(spec.type)) or 'none'}"
                )
                continue
            for v in ends:
                try:
                    make_controller(spec.type, {**spec.params, parts[2]: v})
                except (TypeError, ValueError) as err:
                    errors.append(f"{where}: at {v!r}: {err}")
        else:
            for v in ends:
                d = json.loads(json.dumps(base_data))
                for k, val in c.base.set.items():
                    apply_key(d, k, val)
                try:
                    apply_key(d, f.key, v)
                    validate_scenario(d, base_dir=base.base_dir)
                except ValueError as err:
                    msgs = err.errors if isinstance(err, ScenarioError) else [str(err)]
                    errors.extend(f"{where}: at {v!r}: {m}" for m in msgs)
                    break
    return errors


def _sensors(c: CampaignFile, sample: Mapping[str, Any]) -> dict | None:
    keys = [f for f in c.factors if _kind_of(f.key) == "sensors"]
    if c.sensors is None and not keys:
        return None
    out = {k: s.model_dump() for k, s in (c.sensors or {}).items()}
    for f in keys:
        _, m, what = f.key.split(".")
        out.setdefault(m, {"noise": 0.0, "delay": 0.0})[what] = float(sample[f.label])
    return out


def plan_cases(
    c: CampaignFile, base_dir: str | os.PathLike[str] = "."
) -> tuple[list[Case], Scenario]:
    """Every case of the campaign, in index order, and the base scenario. CampaignError
    before anything runs for a base scenario or factor that is wrong; a sampled
    combination the scenario refuses makes a case with ``error`` set (it is recorded
    as failed, the others run)."""
    base_dir = pathlib.Path(base_dir).resolve()
    src = c.base.scenario
    try:
        path = base_dir / src
        base = load_any_scenario(src if not path.exists() else path)
    except (ScenarioError, FileNotFoundError, OSError) as err:
        raise CampaignError(f"base.scenario: {' '.join(str(err).split())}") from None
    base_data = base.model_dump(mode="json", exclude_none=True)
    try:
        d = json.loads(json.dumps(base_data))
        for k, v in c.base.set.items():
            apply_key(d, k, v)
        based = validate_scenario(d, base_dir=base.base_dir)
    except ValueError as err:
        msgs = err.errors if isinstance(err, ScenarioError) else [str(err)]
        raise CampaignError([f"base.set: {m}" for m in msgs]) from None
    errors = check_factors(c, base)
    if c.run.kind == "closed-loop":  # what the loop's plants refuse, before any case runs
        for kind in c.run.plants:
            # the flexible plant carries the [payload] bodies (payload_plant.closed_loop)
            refused = closed_loop_refusals(based, payload=kind == "flexible")
            errors.extend(f"run.plants ({kind!r}): base scenario {m}" for m in refused)
    if c.seeds.wind is not None:
        try:
            d2 = json.loads(json.dumps(d))
            apply_key(d2, c.seeds.wind, 1)
            validate_scenario(d2, base_dir=base.base_dir)
        except ValueError as err:
            msgs = err.errors if isinstance(err, ScenarioError) else [str(err)]
            errors.extend(f"seeds.wind ({c.seeds.wind}): {m}" for m in msgs)
    if errors:
        raise CampaignError(errors)

    code = code_version()
    specs: Sequence[ControllerSpec | None]
    plants: Sequence[str]
    if c.run.kind == "scenario":
        specs, plants = [None], [""]
    else:
        specs, plants = c.controller_specs, c.run.plants
    groups = [0] if c.design.paired else list(range(len(specs)))
    tables = {g: sample_table(c, g) for g in groups}
    scen_cache: dict[tuple, tuple[dict | None, str]] = {}
    cases: list[Case] = []
    index = 0
    for i in range(c.n_samples):
        for r in range(c.design.replicates):
            for ci, spec in enumerate(specs):
                g = 0 if c.design.paired else ci
                sample = tables[g][i]
                seeds = {"noise": derive_seed(c.campaign.seed, STREAM_NOISE, g, i, r)}
                if c.seeds.wind is not None:
                    seeds["wind"] = derive_seed(c.campaign.seed, STREAM_WIND, g, i, r, bits=32)
                skey = (g, i, r)
                if skey not in scen_cache:
                    data = json.loads(json.dumps(base_data))
                    try:
                        for k, v in c.base.set.items():
                            apply_key(data, k, v)
                        for f in c.factors:
                            if _kind_of(f.key) == "scenario":
                                apply_key(data, f.key, sample[f.label])
                        if c.seeds.wind is not None:
                            apply_key(data, c.seeds.wind, seeds["wind"])
                        sc = validate_scenario(data, base_dir=base.base_dir)
                        scen_cache[skey] = (sc.model_dump(mode="json", exclude_none=True), "")
                    except ValueError as err:
                        msgs = err.errors if isinstance(err, ScenarioError) else [str(err)]
                        scen_cache[skey] = (None, "refused: " + "; ".join(msgs))
                scen, error = scen_cache[skey]
                params = dict(spec.params) if spec else {}
                if spec is not None:
                    for f in c.factors:
                        parts = f.key.split(".")
                        if _kind_of(f.key) == "controller" and parts[1] == spec.label:
                            params[parts[2]] = sample[f.label]
                for plant in plants:
                    case = Case(
                        index=index,
                        sample=i,
                        replicate=r,
                        kind=c.run.kind,
                        controller=spec.label if spec else "",
                        controller_type=spec.type if spec else "",
                        controller_params=params,
                        plant=plant,
                        factors=dict(sample),
                        scenario=scen,
                        base_dir=str(base.base_dir.resolve()),
                        sensors=_sensors(c, sample) if spec else None,
                        seeds=seeds,
                        period=c.run.period,
                        t_end=c.run.t_end,
                        code=code,
                        error=error,
                    )
                    cases.append(_with_key(case))
                    index += 1
    return cases, base


def _with_key(case: Case) -> Case:
    from dataclasses import replace

    return replace(case, key=case_key(case.spec()))
