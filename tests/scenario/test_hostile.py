"""Hostile scenario files: whatever the bytes, a scenario is refused with a
ScenarioError whose messages name the key (exit status 2 and no traceback from the
CLI), or it runs.  The corpus is generated here (in tmp_path): undecodable bytes,
deep nesting, huge and special files (as the scenario and as a CSV table), control
characters, every key with a wrong type and out of its range, tiny time steps, and
tables that are not tables (whose contents must never be quoted)."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tomllib
import tracemalloc
import typing

import annotated_types as at
import numpy as np
import pytest

from cranedyn.motion.tables import MAX_TABLE_BYTES, MAX_TABLE_ROWS
from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario, load_scenario_text
from cranedyn.scenario import schema as S
from cranedyn.scenario import toml_io as T

STRAIGHT = builtin_toml("paper-straight")
BASE = tomllib.loads(STRAIGHT)
CMD = [sys.executable, "-m", "cranedyn.cli"]

# laws style with a CSV hoist table (the table's path is the thing under test)
LAWS = {
    "scenario": {"name": "laws", "t_end": 40.0},
    "structure": {"model": "rigid"},
    "motion": {
        "trolley": {
            "type": "jerk_limited",
            "start": 14.0,
            "end": 34.0,
            "v_max": 1.0,
            "a_max": 0.5,
            "j_max": 0.5,
        },
        "hoist": {"type": "table", "csv": "hoist.csv"},
    },
}
HOIST_CSV = "t,x\n0,60\n10,55\n20,50\n30,50\n"


def toml(data: dict) -> str:
    """A scenario dict as TOML (sections of scalars and inline tables)."""
    out = []
    for name, sec in data.items():
        out.append(f"[{name}]")
        out += [f"{k} = {T.toml_value(v)}" for k, v in sec.items()]
    return "\n".join(out) + "\n"


def with_(data: dict, key: str, value) -> dict:
    """A deep copy of ``data`` with ``section.key`` (dotted) set to ``value``."""
    import copy

    d = copy.deepcopy(data)
    *path, last = key.split(".")
    node = d
    for p in path:
        node = node.setdefault(p, {})
    node[last] = value
    return d


def errors_of(text=None, path=None, base_dir="."):
    """The messages of the ScenarioError (and nothing else may be raised)."""
    with pytest.raises(ScenarioError) as ei:
        if path is not None:
            load_scenario(path)
        else:
            load_scenario_text(text, base_dir)
    return ei.value.errors


def refused(needle_key: str, *needles, text=None, path=None, base_dir="."):
    errs = errors_of(text, path, base_dir)
    assert any(e.startswith(needle_key) for e in errs), (needle_key, errs)
    joined = "\n".join(errs)
    for n in needles:
        assert n in joined, (n, errs)
    return joined


def laws_with_csv(tmp_path, csv: str) -> str:
    return toml(with_(LAWS, "motion.hoist.csv", csv))


# --- bytes and encodings ---------------------------------------------------------------
def test_not_utf8_names_the_byte(tmp_path):
    f = tmp_path / "s.toml"
    f.write_bytes(b"\xff\xfe\x00junk")
    refused("scenario file", "not UTF-8 text (byte 0)", path=f)
    good = STRAIGHT.encode()
    f.write_bytes(good[:100] + b"\xc3\x28" + good[100:])  # an invalid 2-byte sequence
    refused("scenario file", "not UTF-8 text (byte 100)", path=f)


def test_binary_junk_and_raw_control_characters(tmp_path):
    rng = np.random.default_rng(11)
    f = tmp_path / "junk.toml"
    for _ in range(5):
        f.write_bytes(rng.integers(0, 256, 4096, dtype=np.uint8).tobytes())
        errors_of(path=f)  # refused (as not UTF-8 or a TOML error), no traceback
    for ch in ("\x00", "\x1b", "\x7f", "\r"):
        errs = errors_of(STRAIGHT.replace("[rope]", f"[rope]{ch}"))
        assert errs[0].startswith("TOML syntax error") and "line" in errs[0], errs


def test_bom_and_crlf_are_read(tmp_path):
    f = tmp_path / "s.toml"
    f.write_bytes(b"\xef\xbb\xbf" + STRAIGHT.encode())
    assert load_scenario(f).scenario.name == "paper-straight"
    f.write_bytes(STRAIGHT.replace("\n", "\r\n").encode())
    assert load_scenario(f).scenario.name == "paper-straight"
    f.write_bytes(b"")
    refused("scenario", "missing required key", path=f)


# --- size and special files ----------------------------------------------------------
def test_huge_file_refused_before_reading(tmp_path):
    f = tmp_path / "huge.toml"
    with open(f, "wb") as fh:  # sparse: no 17 MiB written to the disk
        fh.truncate(T.MAX_SCENARIO_BYTES + 1)
    refused("scenario file", "larger than", f"at most {T.MAX_SCENARIO_BYTES} bytes", path=f)
    refused("scenario file", "characters; allowed: at most", text="#" * (T.MAX_SCENARIO_BYTES + 1))


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_special_files_as_the_scenario(tmp_path):
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)  # no writer: reading it would block for ever
    refused("scenario file", "is a FIFO", "regular file", path=fifo)
    refused("scenario file", "is a directory", path=tmp_path)
    if os.path.exists("/dev/zero"):
        refused("scenario file", "is a character device", path="/dev/zero")
    refused("cannot read scenario file", "No such file", path=tmp_path / "none.toml")


# --- nesting ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text, key",
    [
        ("a = " + "{b = " * 2000 + "1" + "}" * 2000, "line 1"),
        ("a = " + "[" * 3000 + "]" * 3000, "line 1"),
        ("\n" * 4 + "a = " + "[" * (T.MAX_NESTING + 1) + "]" * (T.MAX_NESTING + 1), "a.0.0.0"),
        ("a = " + "[" * 100 + "]" * 100, "a.0.0.0"),  # parsed, then refused by key
        ("x." * 3000 + "y = 1", "x.x.x"),
        ("[" + "x." * 3000 + "y]", "x.x.x"),
        ("[[" + "x." * 3000 + "y]]", "x.x.x"),
    ],
)
def test_deep_nesting_is_refused_by_line_or_key(text, key):
    joined = refused(key, "nested more than", f"at most {T.MAX_NESTING}", text=text)
    assert len(joined) < 500  # the key path is cut short, not 3000 deep


def test_arrays_longer_than_a_table_are_refused_by_key():
    # validation reports every bad element: 2.8e6 of them took 175 s and 4 GB; the
    # length limit keeps the worst case to MAX_TABLE_ROWS-long arrays
    text = toml(
        with_(LAWS, "motion.hoist", {"type": "table", "t": [""] * (MAX_TABLE_ROWS + 1), "x": [1.0]})
    )
    refused("motion.hoist.t", f"at most {MAX_TABLE_ROWS}", text=text)
    many = {f"k{i}": [0.0] * MAX_TABLE_ROWS for i in range(5)}
    refused("scenario file", "values in all", text=toml({"junk": many}))


def test_brackets_in_strings_and_comments_are_not_nesting():
    deep = "[{" * 50
    text = STRAIGHT.replace(
        'description = "', f'# {deep}\ndescription = "{deep} \\" {deep}'
    ).replace("[rope]", f"[rope]\n# '''{deep}\"\"\"")
    s = load_scenario_text(
        text.replace('curvature = "paper"', f"curvature = 'paper' # {deep}"), "."
    )
    assert s.scenario.description.startswith(deep)
    for q in ('"""', "'''"):
        ml = STRAIGHT.replace(
            'description = "Payload', f'description = {q}{deep}\n{q}\nx_unused = "Payload'
        )
        refused("scenario.x_unused", "unknown key", text=ml)  # parsed through, then the real error


def test_huge_integer_names_its_line():
    text = STRAIGHT.replace("n_modes = 100", "n_modes = " + "9" * 5000)
    line = STRAIGHT[: STRAIGHT.index("n_modes")].count("\n") + 1
    refused(f"line {line}", "number", text=text)


# --- every key: wrong type and out of range --------------------------------------------
SECTIONS = {
    "scenario": S.ScenarioSection,
    "structure": S.StructureSection,
    "rope": S.RopeSection,
    "hook": S.HookSection,
    "trolley": S.TrolleySection,
    "solver": S.SolverSection,
    "output": S.OutputSection,
}


def _bad_values(model, name):
    """(value, why) pairs that the key must refuse: a wrong type and each side of its
    declared range, inf and nan."""
    f = model.model_fields[name]
    ann = f.annotation
    args = [a for a in typing.get_args(ann) if a is not type(None)]
    ann = args[0] if type(None) in typing.get_args(ann) else ann
    if typing.get_origin(ann) is typing.Literal or ann is str:
        return [(1.5, "type"), ([], "type")] + (
            [("no-such-choice", "choice")] if typing.get_origin(ann) is typing.Literal else []
        )
    if ann is bool:
        return [("yes", "type"), (1, "type")]
    out = [("1.0", "type"), (True, "type"), (float("inf"), "finite"), (float("nan"), "finite")]
    if ann is int:
        out = [("1", "type"), (1.5, "type")]
    for m in f.metadata:
        if isinstance(m, (at.Ge, at.Gt)):
            lo = m.ge if isinstance(m, at.Ge) else m.gt
            out.append(
                (
                    lo - 1
                    if ann is int
                    else (lo if isinstance(m, at.Gt) else math.nextafter(lo, -math.inf)),
                    "range",
                )
            )
        if isinstance(m, (at.Le, at.Lt)):
            hi = m.le if isinstance(m, at.Le) else m.lt
            out.append(
                (
                    hi + 1
                    if ann is int
                    else (hi if isinstance(m, at.Lt) else math.nextafter(hi, math.inf)),
                    "range",
                )
            )
    return out


CASES = [
    (sec, name, v, why)
    for sec, model in SECTIONS.items()
    for name in model.model_fields
    for v, why in _bad_values(model, name)
]


def test_every_key_refuses_a_wrong_type_and_its_range_ends():
    assert len(CASES) > 150
    missed = []
    for sec, name, value, _why in CASES:
        try:
            load_scenario_text(toml(with_(BASE, f"{sec}.{name}", value)))
        except ScenarioError as err:
            if not any(e.startswith(f"{sec}.{name}") for e in err.errors):
                missed.append((sec, name, value, err.errors))
        else:
            missed.append((sec, name, value, "accepted"))
    assert not missed, missed[:5]


def test_unknown_keys_and_sections_are_named():
    refused("rope.radiuss", "unknown key", text=toml(with_(BASE, "rope.radiuss", 1.0)))
    refused("ropes", "unknown key", text=toml(with_(BASE, "ropes.radius", 1.0)))
    many = with_(BASE, "rope.x0", 1)
    for i in range(200):
        many["rope"][f"x{i}"] = "v" * 10_000
    err = ScenarioError(errors_of(toml(many)))
    assert "more problems" in str(err) and len(str(err)) < 20_000  # counted, not listed


@pytest.mark.parametrize(
    "key, value",
    [
        ("motion.path.v_max", -1.0),
        ("motion.path.start", "a"),
        ("motion.path.start", [1.0]),
        ("motion.path.end", [float("nan"), 1.0]),
        ("motion.path.type", "spiral"),
        ("motion.path.along", 3),
        ("motion.path.points", [[1.0, 2.0]]),
    ],
)
def test_motion_keys(key, value):
    refused("motion.path", text=toml(with_(BASE, key, value)))


# --- strings ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "name",
    [
        "a\x00b",
        "a\x1b[2Jb",
        "two\nlines",
        "tab\there",
        "del\x7f",
        "rtl\u202eoverride",
        "x" * (S.MAX_NAME_CHARS + 1),
        "",
        "nbsp\u00a0",
    ],
)
def test_names_are_printable(name):
    joined = refused("scenario.name", text=toml(with_(BASE, "scenario.name", name)))
    assert "\x1b" not in joined and "\x00" not in joined  # shown escaped


def test_printable_unicode_names_and_multiline_descriptions_load():
    name = 'Kran "Süd" \\ 起重机 🏗'
    s = load_scenario_text(
        toml(
            with_(with_(BASE, "scenario.name", name), "scenario.description", "line 1\nline 2\tend")
        )
    )
    assert s.scenario.name == name and "\n" in s.scenario.description
    refused(
        "scenario.description", "U+001B", text=toml(with_(BASE, "scenario.description", "a\x1bb"))
    )


@pytest.mark.parametrize(
    "key, value",
    [
        ("motion.hoist.csv", "a\x00b.csv"),
        ("motion.hoist.column", "x\x01"),
        ("motion.hoist.column", ""),
    ],
)
def test_csv_strings(tmp_path, key, value):
    refused(key, text=toml(with_(LAWS, key, value)), base_dir=tmp_path)


# --- CSV tables --------------------------------------------------------------------------
@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_special_files_as_a_table(tmp_path):
    os.mkfifo(tmp_path / "fifo.csv")
    (tmp_path / "dir.csv").mkdir()
    for csv, kind in [
        ("fifo.csv", "is a FIFO"),
        ("dir.csv", "is a directory"),
        ("/dev/zero", "is a character device"),
    ]:
        if csv.startswith("/") and not os.path.exists(csv):
            continue
        refused(
            "motion.hoist",
            kind,
            "regular file",
            text=laws_with_csv(tmp_path, csv),
            base_dir=tmp_path,
        )
    with open(tmp_path / "huge.csv", "wb") as fh:
        fh.truncate(MAX_TABLE_BYTES + 1)
    refused(
        "motion.hoist", "larger than", text=laws_with_csv(tmp_path, "huge.csv"), base_dir=tmp_path
    )


def test_a_file_that_is_not_a_table_is_never_quoted(tmp_path):
    secrets = {
        "key.pem": "-----BEGIN PRIVATE KEY-----\nMIIEvQIBADANBgkqhkiG9w0BAQEFAASC\n",
        "passwd": "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/usr/sbin\n",
        "long.csv": "secret-" + ",".join(["token"] * 100) + "\n1,2\n",
        "ctl.csv": "t,x\x1b]0;pwned\x07\n0,1\n",
        "bin.csv": "t,x\n0,1\n\x00\x01\x02secret\n",
    }
    files = dict(secrets)
    if os.path.isfile("/etc/passwd") and os.access("/etc/passwd", os.R_OK):
        with open("/etc/passwd", encoding="utf-8", errors="replace") as fh:
            files["/etc/passwd"] = fh.read()
    for fname, content in files.items():
        if not fname.startswith("/"):
            (tmp_path / fname).write_text(content, encoding="utf-8")
        joined = refused(
            "motion.hoist",
            "not a CSV table",
            text=laws_with_csv(tmp_path, fname),
            base_dir=tmp_path,
        )
        for line in content.splitlines()[:3]:
            for word in line.replace(",", " ").replace(":", " ").split():
                if len(word) >= 6 and word not in joined.split("'")[1]:  # (not the path)
                    assert word not in joined, (fname, word, joined)
    (tmp_path / "bad.csv").write_bytes(b"t,x\n0,60\n\xff\xfe,1\n")
    refused(
        "motion.hoist",
        "not UTF-8 text (byte 9)",
        text=laws_with_csv(tmp_path, "bad.csv"),
        base_dir=tmp_path,
    )


def test_a_table_with_a_wrong_header_says_what_it_must_be(tmp_path):
    (tmp_path / "hoist.csv").write_text("t,length\n0,60\n10,55\n20,50\n")
    refused(
        "motion.hoist",
        "missing column",
        "'t,length'",
        "header line 't,x'",
        text=toml(LAWS),
        base_dir=tmp_path,
    )


def test_table_rows_cells_and_fields(tmp_path):
    f = tmp_path / "hoist.csv"
    f.write_text("t,x\n" + "".join(f"{i},60\n" for i in range(MAX_TABLE_ROWS + 1)))
    refused("motion.hoist", f"at most {MAX_TABLE_ROWS}", text=toml(LAWS), base_dir=tmp_path)
    f.write_text("t,x\n0,60\n1,6O\n2,50\n")
    refused("motion.hoist", "'6O' is not a number", text=toml(LAWS), base_dir=tmp_path)
    f.write_text("t,x\n0,60\n1," + "9" * 100 + "x\n2,50\n")
    joined = refused("motion.hoist", "101-character value", text=toml(LAWS), base_dir=tmp_path)
    assert "9" * 30 not in joined
    f.write_text('t,x\n0,60\n1,"' + "a" * 200_000 + '"\n2,50\n')  # over csv's field limit
    refused("motion.hoist", "not a CSV table", text=toml(LAWS), base_dir=tmp_path)
    f.write_bytes(b"\xef\xbb\xbf" + HOIST_CSV.replace("\n", "\r\n").encode())  # BOM, CRLF
    assert load_scenario_text(toml(LAWS), tmp_path).motion.hoist.csv == "hoist.csv"


# --- time step and memory ----------------------------------------------------------------
@pytest.mark.parametrize("dt", [5e-324, 1e-7, 0.0, -0.01, float("inf"), float("nan")])
def test_tiny_or_bad_dt(dt):
    refused("solver.dt", text=toml(with_(BASE, "solver.dt", dt)))


def test_defaults_are_named_as_defaults():
    d = with_(BASE, "solver.dt", 0.06)
    del d["output"]["every"]
    refused("output.every", "the default", "set [output] every", text=toml(d))
    # S-curve ramps of 2*0.1 + 0.1 s: dt <= 0.3 s / 20 = 0.015 s, the default is too big
    fast = with_(with_(BASE, "motion.path.a_max", 5.0), "motion.path.j_max", 50.0)
    del fast["solver"]["dt"]
    del fast["output"]["every"]
    refused("solver.dt", "0.05 s (the default", "set [solver] dt", text=toml(fast))
    assert S.SolverSection().dt == 0.05 == BASE["solver"]["dt"]  # the built-ins' step


def test_check_memory_does_not_grow_with_t_end_over_dt():
    # dt = DT_MIN over an hour is 3.6e8 steps: validation samples at most 20001 times
    # (8 B each, a few arrays), so its peak stays at a few MB whatever t_end/dt
    d = with_(with_(BASE, "solver.dt", S.DT_MIN), "scenario.t_end", 3600.0)
    d = with_(d, "output.every", S.DT_MIN)
    tracemalloc.start()
    try:
        load_scenario_text(toml(d))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 30e6, peak  # a per-step list would be >= 3.6e8 * 8 B = 2.9 GB


def test_simulate_allocates_nothing_per_step_up_front():
    from cranedyn.integrate import generalized_alpha, simulate
    from cranedyn.integrate.dynamics import State

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integrate"))
    from test_schemes import Oscillator

    class Stop(Exception):
        pass

    def peak_until_stopped(t_end):
        calls = []

        def on_output(system, state):
            calls.append(state.t)
            if len(calls) > 3:
                raise Stop

        omega = 2 * np.pi
        s0 = State(
            0.0, np.array([1.0]), np.array([0.0]), np.array([-(omega**2)]), np.array([-(omega**2)])
        )
        tracemalloc.start()
        try:
            with pytest.raises(Stop):
                simulate(
                    Oscillator(omega),
                    s0,
                    t_end,
                    1e-5,
                    generalized_alpha(0.8),
                    on_output=on_output,
                    keep_outputs=False,
                )
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert len(calls) == 4 and calls[-1] == pytest.approx(3e-5)
        return peak

    peak_until_stopped(1e-3)  # first call: imports and caches
    short, long = peak_until_stopped(1e-3), peak_until_stopped(100.0)
    # 1e7 steps of 1e-5 s: a list of their times was 1e7 * 32 B = 320 MB; the three
    # steps taken are the same in both runs, so the peaks must agree to within noise
    assert long - short < 1e6, (short, long)


# --- the command line: exit 2, the key named, never a traceback ---------------------------
def cranedyn(*args, cwd=None, timeout=120):
    return subprocess.run([*CMD, *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


class TestCommandLine:
    """Run as a unit of their own under ``pytest -n 2 --dist loadscope`` (a class is a
    scope): a module of 50 tests is handed out first, and as its module these
    subprocesses ran at the start of the suite and compiled the crane kernels in parallel
    with the other worker's first tests compiling the same ones (measured: 19 s of CPU
    compiled twice, docs/performance.md "Session of 2026-12-18 (b): suite helper")."""

    def test_cli_refuses_hostile_files_with_exit_2(self, tmp_path):
        (tmp_path / "bin.toml").write_bytes(b"\x00\xff" * 100)
        (tmp_path / "deep.toml").write_text("a = " + "[" * 3000 + "]" * 3000)
        (tmp_path / "zero.toml").write_text(laws_with_csv(tmp_path, "/dev/zero"))
        files = {
            "bin.toml": "not UTF-8 text (byte 1)",
            "deep.toml": "nested more than",
            "zero.toml": "motion.hoist: CSV file '/dev/zero': is a character device",
        }
        if hasattr(os, "mkfifo"):
            os.mkfifo(tmp_path / "fifo.toml")
            files["fifo.toml"] = "is a FIFO"
        runs = [("scenarios", "check", str(tmp_path / f)) for f in files]
        runs.append(("run", str(tmp_path / "bin.toml"), "--out", str(tmp_path / "out")))
        needles = list(files.values()) + [files["bin.toml"]]
        for args, needle in zip(runs, needles):
            r = cranedyn(*args, cwd=tmp_path)
            assert r.returncode == 2, (args, r.stderr)
            assert needle in r.stderr, (args, r.stderr)
            assert "Traceback" not in r.stderr, r.stderr

    def test_cli_short_run_at_the_smallest_dt_has_bounded_memory(self, tmp_path):
        # an hour at dt = DT_MIN with an output every step: 3.6e8 steps and outputs; a run
        # cut to 5 steps must not allocate anything per step or output up front
        d = with_(with_(BASE, "solver.dt", S.DT_MIN), "scenario.t_end", 3600.0)
        d = with_(with_(d, "output.every", S.DT_MIN), "structure.model", "rigid")
        d = with_(with_(d, "rope.element_length", 6.0), "scenario.name", 'Kran "Süd" \\ 起重机')
        (tmp_path / "tiny.toml").write_text(toml(d), encoding="utf-8")
        code = (
            "import resource, sys; from cranedyn.cli import main; rc = main(sys.argv[1:]); "
            "print('maxrss_kB', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss); "
            "sys.exit(rc)"
        )
        r = subprocess.run(
            [
                sys.executable,
                "-c",
                code,
                "run",
                "tiny.toml",
                "--t-end",
                "5e-5",
                "--out",
                "out",
                "--quiet",
                "--no-plots",
            ],
            capture_output=True,
            text=True,
            cwd=tmp_path,
            timeout=600,
        )
        assert r.returncode == 0, r.stderr
        assert "Traceback" not in r.stderr
        rss = int(r.stdout.split("maxrss_kB")[1].split()[0]) * 1024
        # imports (numpy, scipy, numba, netCDF) take a few hundred MB; one float per step or
        # output of the hour would add 2.9 GB
        assert rss < 1.5e9, rss
        back = load_scenario(tmp_path / "out" / "scenario.toml")  # written, read back
        assert back.model_dump() == load_scenario(tmp_path / "tiny.toml").model_dump()
