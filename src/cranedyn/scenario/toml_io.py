"""Scenario files as TOML: reading (with the input limits) and writing.

* :func:`load_scenario` / :func:`load_scenario_text`: a file / text -> a valid
  :class:`~.schema.Scenario` (parse here, then :func:`~.validate.validate_scenario`);
  every failure, whatever the text, is one :class:`~.errors.ScenarioError`.
* :func:`scenario_to_toml`: the complete TOML of a scenario (every key written out),
  optionally with its CSV tables inlined; it reads back as the same scenario.

Input limits (docs/scenarios.md "Limits"): the file size covers the largest tables
inlined into a written scenario.toml (``motion.tables.MAX_TABLE_ROWS`` rows), and keeps
the time to refuse the worst junk (tomllib and pydantic on millions of tiny arrays) to
tens of seconds.
"""

from __future__ import annotations

import math
import os
import pathlib
import re
import tomllib
from typing import Any

from ..motion.paths3d import COORDINATES
from ..motion.tables import MAX_TABLE_ROWS, read_csv_columns, read_text_file
from .errors import ScenarioError
from .schema import Scenario
from .validate import validate_scenario

__all__ = [
    "MAX_NESTING",
    "MAX_SCENARIO_BYTES",
    "load_scenario",
    "load_scenario_text",
    "scenario_to_toml",
    "toml_string",
    "toml_value",
]

MAX_SCENARIO_BYTES = 8 * 2**20  # hand-written files are a few kB; 4 inlined columns of
# MAX_TABLE_ROWS values (<= 26 B each) are 5.2 MB
MAX_NESTING = 8  # arrays/tables inside each other (the schema needs 4)


_NEST_TOKEN = re.compile(r'"""|\'\'\'|["\'#\[\]{}]')
_STRING_END = {
    '"': re.compile(r'(?:[^"\\\n]|\\.)*"'),
    "'": re.compile(r"[^'\n]*'"),
    '"""': re.compile(r'(?:[^\\]|\\.)*?"""(?:"{0,2})', re.S),
    "'''": re.compile(r".*?'''(?:'{0,2})", re.S),
}


def _nesting_line(text: str, limit: int) -> int | None:
    """The line where arrays / inline tables first nest deeper than ``limit`` (a scan of
    the brackets outside strings and comments); None if they never do."""
    depth, i, n = 0, 0, len(text)
    while i < n:
        m = _NEST_TOKEN.search(text, i)
        if m is None:
            return None
        tok, j = m.group(), m.end()
        if tok == "#":
            k = text.find("\n", j)
            i = n if k < 0 else k + 1
        elif tok in _STRING_END:
            e = _STRING_END[tok].match(text, j)
            if e is None:
                return None  # unterminated string: the parser reports it
            i = e.end()
        elif tok in "[{":
            depth += 1
            if depth > limit:
                return text.count("\n", 0, m.start()) + 1
            i = j
        else:
            depth = max(depth - 1, 0)
            i = j
    return None


def _shape_problem(data: dict[str, Any]) -> str | None:
    """What is wrong with the shape of the parsed data, found without recursion: a value
    nested deeper than MAX_NESTING (dotted keys and [a.b.c] headers nest without
    brackets), an array longer than a table may be, or more values in all than a
    scenario can hold (so that validation, which reports every bad element, stays
    bounded in time and memory); None if nothing is."""
    max_values = 4 * MAX_TABLE_ROWS + 10_000  # four inline table columns and the rest
    stack: list[tuple[Any, tuple[Any, ...], int]] = [(data, (), 0)]
    n_values = 0
    while stack:
        v, keys, d = stack.pop()
        shown = ".".join(str(k) for k in keys[: MAX_NESTING + 1])
        if d > MAX_NESTING:
            return (
                f"{shown}...: keys nested more than {MAX_NESTING} deep; allowed: at "
                f"most {MAX_NESTING} levels (a scenario needs 4)"
            )
        n_values += len(v)
        if isinstance(v, list) and len(v) > MAX_TABLE_ROWS:
            return (
                f"{shown}: an array of {len(v)} values; allowed: at most "
                f"{MAX_TABLE_ROWS} (the longest table)"
            )
        if n_values > max_values:
            return (
                f"scenario file: more than {max_values} values in all; allowed: at "
                f"most {max_values} (four table columns of {MAX_TABLE_ROWS})"
            )
        items = v.items() if isinstance(v, dict) else enumerate(v)
        for k, c in items:
            if isinstance(c, (dict, list)):
                stack.append((c, keys + (k,), d + 1))
    return None


def _parse_toml(text: str, source: str | None) -> dict[str, Any]:
    """tomllib.loads with every failure as a ScenarioError (no traceback ever)."""
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"scenario file: {len(text)} characters; allowed: at most "
            f"{MAX_SCENARIO_BYTES} ({MAX_SCENARIO_BYTES // 2**20} MiB)",
            source,
        )
    text = text.removeprefix("\ufeff")  # a byte-order mark (some Windows editors write one)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"TOML syntax error: {err}", source) from None
    except (RecursionError, MemoryError):
        # tomllib recurses once per level of arrays / inline tables (a few hundred deep
        # exhaust the stack; Python unwinds it cleanly): say where it happened
        line = _nesting_line(text, MAX_NESTING)
        where = f"line {line}" if line is not None else "scenario file"
        raise ScenarioError(
            f"{where}: arrays or inline tables nested more than "
            f"{MAX_NESTING} deep; allowed: at most {MAX_NESTING} levels (a "
            f"scenario needs 4)",
            source,
        ) from None
    except ValueError as err:  # an integer of more than sys.get_int_max_str_digits()
        m = re.search(r"\d{1000,}", text)
        where = f"line {text.count(chr(10), 0, m.start()) + 1}" if m else "scenario file"
        raise ScenarioError(
            f"{where}: a number the TOML parser cannot read ({err}); "
            f"allowed: numbers of fewer than 1000 digits",
            source,
        ) from None
    problem = _shape_problem(data)
    if problem is not None:
        raise ScenarioError(problem, source)
    return data


def load_scenario_text(
    text: str, base_dir: str | os.PathLike[str] = ".", source: str | None = None
) -> Scenario:
    """Parse and validate a scenario from TOML text; CSV paths are relative to
    ``base_dir``.  Raises :class:`ScenarioError` (for any text whatsoever)."""
    return validate_scenario(_parse_toml(text, source), base_dir=base_dir, source=source)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Load and validate a scenario TOML file (CSV paths relative to its folder).

    Only a regular file of at most ``MAX_SCENARIO_BYTES`` bytes of UTF-8 text is read
    (a directory, FIFO, device or socket is refused before reading)."""
    path = pathlib.Path(path)
    where = f"scenario file {str(path)!r}"
    text = read_text_file(
        path,
        MAX_SCENARIO_BYTES,
        where,
        error=lambda msg: ScenarioError(msg, str(path)),
        unreadable="cannot read {where}: {reason}",
    )
    return load_scenario_text(text, base_dir=path.resolve().parent, source=str(path))


# --- TOML writer ------------------------------------------------------------------------
_TOML_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def toml_string(v: str) -> str:
    """A TOML basic string that reads back as ``v``: quotes, backslashes and the short
    escapes written as such, every other non-printable character (control characters,
    DEL, C1, format and separator characters) as \\uXXXX / \\UXXXXXXXX, so the text is
    printable whatever the string; printable unicode is kept as it is."""
    if v.isprintable() and '"' not in v and "\\" not in v:
        return '"' + v + '"'
    out = []
    for ch in v:
        if ch in _TOML_ESCAPES:
            out.append(_TOML_ESCAPES[ch])
        elif ch.isprintable():
            out.append(ch)
        elif 0xD800 <= ord(ch) <= 0xDFFF:
            raise ValueError(f"cannot write the lone surrogate U+{ord(ch):04X} to TOML")
        elif ord(ch) <= 0xFFFF:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(f"\\U{ord(ch):08X}")
    return '"' + "".join(out) + '"'


def toml_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        if "type" in v:
            v = {"type": v["type"], **{k: x for k, x in v.items() if k != "type"}}
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _inline_table_data(spec: dict[str, Any], scenario: Scenario, cols: list[str]) -> dict[str, Any]:
    csv = spec.pop("csv")
    column = spec.pop("column", "x")
    names = ["t", column] if cols == ["t", "x"] else cols
    data = read_csv_columns(scenario.file_path(csv), names)
    spec["t"] = [float(v) for v in data["t"]]
    if cols == ["t", "x"]:
        spec["x"] = [float(v) for v in data[column]]
    else:
        for c in cols[1:]:
            spec[c] = [float(v) for v in data[c]]
    return spec


def scenario_to_toml(scenario: Scenario, *, inline_tables: bool = False) -> str:
    """The complete TOML of ``scenario`` (every key, defaults written out).

    ``inline_tables=True`` replaces CSV file references by inline ``t``/``x``(/``z``)
    arrays, so the text is self-contained (e.g. stored next to the results)."""
    d = scenario.model_dump(mode="python", exclude_none=True)
    if inline_tables:
        mo = d["motion"]
        for key in ("trolley", "hoist"):
            if key in mo and mo[key].get("type") == "table" and "csv" in mo[key]:
                mo[key] = _inline_table_data(dict(mo[key]), scenario, ["t", "x"])
        if "path" in mo and mo["path"].get("type") == "table" and "csv" in mo["path"]:
            mo["path"] = _inline_table_data(dict(mo["path"]), scenario, ["t", "x", "z"])
        # slewing (issue 13): a slew table (t, x = theta), the slew drive's commands
        # (t, speed) and a 3D path table (its columns: motion.paths3d.COORDINATES)
        sl = mo.get("slew")
        if sl is not None and "csv" in sl:
            cols = ["t", "speed"] if sl.get("type") == "drive" else ["t", "x"]
            mo["slew"] = _inline_table_data(dict(sl), scenario, cols)
        p3 = mo.get("path3d")
        if p3 is not None and p3.get("type") == "table" and "csv" in p3:
            cols = list(COORDINATES[p3.get("coordinates", "cartesian")])
            mo["path3d"] = _inline_table_data(dict(p3), scenario, cols)
    lines = [
        f"# cranedyn scenario {toml_string(scenario.scenario.name)} (all keys written "
        f"out, SI units)"
    ]
    for section in (
        "scenario",
        "structure",
        "rope",
        "hook",
        "trolley",
        "motion",
        "solver",
        "output",
        *(("wind",) if "wind" in d else ()),  # only with a [wind] table (docs/wind.md)
        *(("site",) if "site" in d else ()),  # only with a [site] table (obstacles)
        *(("payload",) if "payload" in d else ()),  # only with [payload] (docs/payload.md)
        *(("winch",) if "winch" in d else ()),  # only with a [winch] table (docs/winch.md)
        *(("trolley_drive",) if "trolley_drive" in d else ()),  # docs/trolley.md
    ):
        body = d.get(section, {})
        lines.append("")
        lines.append(f"[{section}]")
        for k, v in body.items():
            lines.append(f"{k} = {toml_value(v)}")
    return "\n".join(lines) + "\n"
