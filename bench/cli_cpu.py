"""Process CPU time of short ``cranedyn`` commands (refusals, checks, help), per source tree.

    python bench/cli_cpu.py --tree /tmp/base/src --tree src --repeat 5

Each command runs as a fresh ``python -m cranedyn.cli ...`` subprocess with the tree on
PYTHONPATH; its CPU (user + sys, from ``os.wait4``) is measured, the trees interleaved
in every round, and the fastest of ``--repeat`` rounds printed (the shared machine's
load only ever adds time). The test suite runs ~90 such subprocesses (issue 12).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile


def cpu_of(argv: list[str], tree: str, cwd: str) -> tuple[float, int]:
    """(user + sys CPU [s], exit status) of ``python -m cranedyn.cli *argv`` on ``tree``."""
    env = dict(os.environ, PYTHONPATH=tree)
    proc = subprocess.Popen(
        [sys.executable, "-m", "cranedyn.cli", *argv],
        env=env,
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    _, status, usage = os.wait4(proc.pid, 0)
    return usage.ru_utime + usage.ru_stime, os.waitstatus_to_exitcode(status)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tree", action="append", required=True, help="a src folder (repeatable)")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bad = os.path.join(tmp, "bad.toml")
        with open(bad, "w") as f:
            f.write("foo = 1\n")
        good = os.path.join(tmp, "paper-straight.toml")
        with open(good, "w") as f:
            subprocess.run(
                [sys.executable, "-m", "cranedyn.cli", "scenarios", "show", "paper-straight"],
                env=dict(os.environ, PYTHONPATH=args.tree[-1]),
                stdout=f,
                check=True,
            )
        commands = {
            "run bad.toml": ["run", bad, "--out", os.path.join(tmp, "out")],
            "run paper-straight --out /proc/x": ["run", "paper-straight", "--out", "/proc/x"],
            "scenarios check paper-straight": ["scenarios", "check", "paper-straight"],
            "scenarios check paper-straight.toml": ["scenarios", "check", good],
            "scenarios show paper-straight": ["scenarios", "show", "paper-straight"],
            "run paper-straight --help": ["run", "paper-straight", "--help"],
            "--help": ["--help"],
        }
        best: dict[tuple[str, str], tuple[float, int]] = {}
        for _ in range(args.repeat):
            for name, argv in commands.items():
                for tree in args.tree:
                    cpu, rc = cpu_of(argv, tree, tmp)
                    key = (name, tree)
                    if key not in best or cpu < best[key][0]:
                        best[key] = (cpu, rc)
    width = max(len(n) for n in commands)
    print(f"{'command':{width}s}  " + "  ".join(f"{t[-28:]:>28s}" for t in args.tree))
    for name in commands:
        cells = [f"{best[(name, t)][0]:7.3f} s (exit {best[(name, t)][1]})" for t in args.tree]
        print(f"{name:{width}s}  " + "  ".join(f"{c:>28s}" for c in cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
