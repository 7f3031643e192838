"""Property-based round trip: whatever cranedyn writes as scenario.toml reads back as the
same scenario (``scenario_to_toml`` -> ``load_scenario_text``), plain and with the CSV
tables inlined.  Scenarios are drawn from the schema itself: every key of the plain
sections gets a value from its own declared range (so a new key is covered without
touching this file), names and descriptions from all the characters they allow
(unicode, quotes, backslashes), motion laws and paths of every type.
Equality is exact (floats are written with repr, which round-trips every double)."""

from __future__ import annotations

import math
import pathlib
import tempfile
import tomllib
import typing

import annotated_types as at
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from cranedyn.constants import G
from cranedyn.scenario import ScenarioError, load_scenario_text, loadchart, scenario_to_toml
from cranedyn.scenario import schema as S
from cranedyn.scenario import toml_io as T

# each example validates three times (~10-30 ms); 60 examples keep the test near 5 s
SETTINGS = settings(
    max_examples=60,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
SMALL = settings(max_examples=300, deadline=None, database=None)

# characters of names and descriptions: every printable code point (unicode letters,
# symbols, emoji, quotes, backslashes); descriptions also newlines and tabs
PRINTABLE = st.characters(categories=["L", "M", "N", "P", "S"], include_characters=" ").filter(
    str.isprintable
)  # (the filter: unicode versions)
NAMES = st.text(PRINTABLE, min_size=1, max_size=40)
TEXTS = st.text(st.one_of(PRINTABLE, st.sampled_from("\n\t")), max_size=80)


def _field_strategy(model, name):
    """A strategy for one key from its annotation and declared bounds."""
    f = model.model_fields[name]
    ann = f.annotation
    optional = type(None) in typing.get_args(ann)
    if optional:
        ann = next(a for a in typing.get_args(ann) if a is not type(None))
    if typing.get_origin(ann) is typing.Literal:
        s = st.sampled_from(typing.get_args(ann))
    elif ann is bool:
        s = st.booleans()
    else:
        lo = hi = None
        lo_open = hi_open = False
        for m in f.metadata:
            if isinstance(m, at.Ge):
                lo = m.ge
            elif isinstance(m, at.Gt):
                lo, lo_open = m.gt, True
            elif isinstance(m, at.Le):
                hi = m.le
            elif isinstance(m, at.Lt):
                hi, hi_open = m.lt, True
        if ann is int:
            s = st.integers(
                lo + lo_open if lo is not None else None, hi - hi_open if hi is not None else None
            )
        else:
            assert ann is float, (model.__name__, name, ann)
            s = st.floats(
                lo,
                hi,
                exclude_min=lo_open,
                exclude_max=hi_open,
                allow_nan=False,
                allow_infinity=False,
            )
    return st.one_of(st.none(), s) if optional else s


def _section(model, **override):
    """A dict for a plain section: every key drawn, ``override`` replacing some (or
    removing them when None is given)."""
    fields = {
        n: override[n] if n in override else _field_strategy(model, n) for n in model.model_fields
    }
    fields.update(override)
    return st.fixed_dictionaries({k: v for k, v in fields.items() if v is not None})


@st.composite
def rope_sections(draw):
    d = draw(_section(S.RopeSection))
    # cross rule: split_factor >= merge_factor + 1
    d["split_factor"] = draw(st.floats(max(d["merge_factor"] + 1, math.nextafter(1.0, 2.0)), 3.0))
    return d


@st.composite
def structure_sections(draw):
    d = draw(
        _section(S.StructureSection, track_height=st.floats(loadchart.MIN_ROPE_LENGTH + 3, 200.0))
    )
    # cross rules of the load chart: full-load radius M / Q on the jib, tip load <= Q (drawn
    # independently, 19 of 20 charts broke them and the example was discarded after
    # validating: most of this test's time)
    q = d["chart_max_load"]
    r1 = draw(st.floats(loadchart.JIB_MIN_RADIUS, loadchart.JIB_MAX_RADIUS, exclude_min=True))
    d["chart_rated_moment"] = q * r1
    d["chart_tip_load"] = draw(st.floats(0.0, q, exclude_min=True))
    return d


@st.composite
def solver_sections(draw, dt):
    d = draw(_section(S.SolverSection, dt=st.just(dt)))
    d["beta"] = draw(st.floats((d["gamma"] + 0.5) ** 2 / 4, 1.0))  # unconditional stability
    return d


def _x():  # trolley positions on the jib, away from its ends (spline overshoot)
    return st.floats(loadchart.JIB_MIN_RADIUS + 3, loadchart.JIB_MAX_RADIUS - 3)


def _ropes(h):  # free rope lengths between the shortest rope and the ground
    return st.floats(loadchart.MIN_ROPE_LENGTH + 1, min(loadchart.MAX_ROPE_LENGTH, h) - 1)


@st.composite
def tables(draw, values, n_cols=1):
    n = draw(st.integers(3, 7))
    gaps = draw(st.lists(st.floats(0.5, 20.0), min_size=n - 1, max_size=n - 1))
    t0 = draw(st.floats(0.0, 10.0))
    t = [t0]
    for g in gaps:
        t.append(t[-1] + g)
    cols = [draw(st.lists(v, min_size=n, max_size=n)) for v in values]
    return t, cols


@st.composite
def laws(draw, values, csv_dir, csv_names, label):
    kind = draw(
        st.sampled_from(["constant", "trapezoidal", "jerk_limited", "constant_speed", "table"])
    )
    if kind == "constant":
        return {"type": "constant", "value": draw(values)}
    a, b = draw(values), draw(values)
    if kind in ("trapezoidal", "jerk_limited"):
        d = {
            "type": kind,
            "start": a,
            "end": b,
            "v_max": draw(st.floats(0.05, 2.0)),
            "a_max": draw(st.floats(0.05, 2.0)),
            "t_start": draw(st.floats(0.0, 20.0)),
        }
        if kind == "jerk_limited":
            d["j_max"] = draw(st.floats(0.05, 5.0))
        return d
    if kind == "constant_speed":
        speed = draw(st.floats(0.05, 2.0)) * (1 if b >= a else -1)
        ramp = draw(st.floats(0.2, 5.0))
        assume(abs(b - a) >= abs(speed) * ramp)
        return {
            "type": kind,
            "start": a,
            "speed": speed,
            "ramp": ramp,
            "t_start": draw(st.floats(0.0, 20.0)),
            "distance": abs(b - a),
        }
    t, (x,) = draw(tables([values]))
    d = {"type": "table", "kind": draw(st.sampled_from(["rest", "clamped", "natural"]))}
    if csv_dir is not None and draw(st.booleans()):
        column = draw(st.sampled_from(["x", "length", "pos_m", "Länge"]))
        fname = draw(csv_names) + f"-{label}.csv"
        (csv_dir / fname).write_text(
            f"t,{column}\n" + "".join(f"{ti!r},{xi!r}\n" for ti, xi in zip(t, x)), encoding="utf-8"
        )
        d.update(csv=fname, column=column)
    else:
        d.update(t=t, x=x)
    return d


@st.composite
def paths(draw, h, csv_dir, csv_names):
    kind = draw(st.sampled_from(["straight", "curve", "table"]))
    heights = draw(st.sampled_from(["ground", "track"]))
    # z of the payload: ground heights h - L, or relative to the track: -L
    zs = _ropes(h).map((lambda L: h - L) if heights == "ground" else (lambda L: -L))
    if kind == "table":
        t, (x, z) = draw(tables([_x(), zs]))
        d = {
            "type": "table",
            "heights": heights,
            "kind": draw(st.sampled_from(["rest", "clamped", "natural"])),
        }
        if csv_dir is not None and draw(st.booleans()):
            fname = draw(csv_names) + "-path.csv"
            (csv_dir / fname).write_text(
                "t,x,z\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in zip(t, x, z)),
                encoding="utf-8",
            )
            d["csv"] = fname
        else:
            d.update(t=t, x=x, z=z)
        return d
    d = {
        "type": kind,
        "heights": heights,
        "along": draw(st.sampled_from(["x", "arc"])),
        "v_max": draw(st.floats(0.05, 2.0)),
        "a_max": draw(st.floats(0.05, 2.0)),
        "j_max": draw(st.one_of(st.none(), st.floats(0.05, 5.0))),
        "t_start": draw(st.floats(0.0, 20.0)),
    }
    if d["j_max"] is None:
        del d["j_max"]
    x0, x1 = sorted(draw(st.lists(_x(), min_size=2, max_size=2, unique=True)))
    assume(x1 - x0 > 0.5)
    if kind == "straight":
        d.update(start=[x0, draw(zs)], end=[x1, draw(zs)])
    else:
        n = draw(st.integers(3, 5))
        xs = [x0 + (x1 - x0) * i / (n - 1) for i in range(n)]  # x monotonic (along = x)
        d["points"] = [[xi, draw(zs)] for xi in xs]
    return d


@st.composite
def scenario_texts(draw, csv_dir):
    """(TOML text of a scenario, whether it names CSV files) with every key drawn."""
    # file names with spaces, quotes, backslashes and unicode exercise the string escapes
    csv_names = st.text(
        st.characters(
            categories=["L", "M", "N", "P", "S"], include_characters=" ", exclude_characters="/\\"
        ).filter(str.isprintable),
        min_size=1,
        max_size=12,
    ).map(lambda s: "f" + s)  # never "." / ".." / a leading "-"
    structure = draw(structure_sections())
    h = structure["track_height"]
    if draw(st.booleans()):
        motion = {"path": draw(paths(h, csv_dir, csv_names))}
    else:
        motion = {
            "trolley": draw(laws(_x(), csv_dir, csv_names, "trolley")),
            "hoist": draw(laws(_ropes(h), csv_dir, csv_names, "hoist")),
        }
    # dt small enough for any drawn motion (phases >= ~0.02 s, knots >= 0.5 s apart)
    dt = draw(st.floats(S.DT_MIN, 1e-3))
    t_end = draw(st.floats(60.0, 3600.0))  # most drawn motions end within a minute
    every = draw(st.floats(dt, t_end))
    data = {
        "scenario": {"name": draw(NAMES), "description": draw(TEXTS), "t_end": t_end},
        "structure": structure,
        "rope": draw(rope_sections()),
        "hook": draw(
            _section(
                S.HookSection,
                # the drawn chart's smallest capacity is its tip load (at the jib tip)
                payload_mass=st.floats(0.0, 0.99 * structure["chart_tip_load"] / G),
            )
        ),
        "trolley": draw(_section(S.TrolleySection, initial_position=None)),
        "motion": motion,
        "solver": draw(solver_sections(dt)),
        "output": draw(
            _section(
                S.OutputSection,
                every=st.just(every),
                paraview_every=st.one_of(st.none(), st.floats(every, 10 * every)),
                # [output] points (scenario/outputs.py): a list of point tables
                points=st.lists(
                    st.sampled_from(POINT_TABLES), max_size=3, unique_by=lambda d: d["name"]
                ),
            )
        ),
    }
    for sec in data.values():
        for k in [k for k, v in sec.items() if v is None]:
            del sec[k]
    return _write_plain_toml(data)


POINT_TABLES = [
    {"type": "structure", "name": "p1", "node": 5},
    {"type": "structure", "name": "p2", "node": "jib_tip", "quantity": "velocity"},
    {"type": "structure", "name": "p3", "near": [1.5, 0.0, 30.25], "components": "xz"},
    {"type": "rope", "name": "p4", "s": 12.5, "components": "z"},
    {"type": "rope", "name": "p5", "hook": True, "quantity": "velocity"},
]


def _write_plain_toml(data: dict) -> str:
    """The drawn data as TOML, written independently of scenario_to_toml (tomllib's
    reading of this text is the reference)."""

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return (
                '"'
                + "".join(
                    ch if ch.isprintable() and ch not in '"\\' else f"\\U{ord(ch):08X}" for ch in v
                )
                + '"'
            )
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        return "{" + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + "}"

    lines = []
    for name, sec in data.items():
        lines.append(f"[{name}]")
        lines += [f"{k} = {val(v)}" for k, v in sec.items()]
    return "\n".join(lines) + "\n"


def _inlined(dump: dict, base: pathlib.Path) -> dict:
    """What inline_tables=True must give: every csv reference replaced by its columns."""
    from cranedyn.motion.tables import read_csv_columns

    mo = dump["motion"]
    for key in ("trolley", "hoist"):
        law = mo.get(key)
        if law and law["type"] == "table" and law.get("csv") is not None:
            cols = read_csv_columns(base / law["csv"], ["t", law["column"]])
            mo[key] = {
                **law,
                "csv": None,
                "column": "x",
                "t": tuple(cols["t"].tolist()),
                "x": tuple(cols[law["column"]].tolist()),
            }
    p = mo.get("path")
    if p and p["type"] == "table" and p.get("csv") is not None:
        cols = read_csv_columns(base / p["csv"], ["t", "x", "z"])
        mo["path"] = {**p, "csv": None, **{c: tuple(cols[c].tolist()) for c in "txz"}}
    return dump


@SETTINGS
@given(st.data())
def test_scenario_to_toml_round_trips(data):
    with tempfile.TemporaryDirectory() as tmp:
        base = pathlib.Path(tmp)
        text = data.draw(scenario_texts(base))
        try:
            s = load_scenario_text(text, base)
        except ScenarioError as err:
            # the drawing keeps to the ranges but not every cross rule (a spline that
            # overshoots the jib, a t_end shorter than the motion): such draws are
            # discarded; anything else is a bug in the drawing or the writer
            assume(False)
            raise AssertionError(err) from None  # pragma: no cover
        plain = scenario_to_toml(s)
        assert load_scenario_text(plain, base).model_dump() == s.model_dump()
        inline = scenario_to_toml(s, inline_tables=True)
        elsewhere = base / "elsewhere"  # inlined: needs no CSV file any more
        s2 = load_scenario_text(inline, elsewhere)
        assert s2.model_dump() == _inlined(s.model_dump(), base)
        assert scenario_to_toml(s2) == scenario_to_toml(s2, inline_tables=True)
        assert inline.isascii() or all(ch.isprintable() or ch == "\n" for ch in inline)


@SMALL
@given(st.text(st.characters(codec="utf-8")))
def test_any_string_is_written_as_a_toml_string_that_reads_back(v):
    # every code point a UTF-8 file can hold, control characters, DEL and NUL included
    text = T.toml_string(v)
    assert tomllib.loads(f"a = {text}")["a"] == v
    assert text.isprintable()  # a terminal shows it as it is: no raw control character


@SMALL
@given(st.floats(allow_nan=True, allow_infinity=True))
def test_any_float_is_written_exactly(x):
    y = tomllib.loads(f"a = {T.toml_value(x)}")["a"]
    assert (math.isnan(x) and math.isnan(y)) or (
        y == x and math.copysign(1, y) == math.copysign(1, x)
    )
