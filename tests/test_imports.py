"""The package's import graph has no cycle, module-level or function-local.

grimp reads every ``import`` statement of every module, those inside functions
included, so a cycle hidden by a function-local import counts as one. Imports under
``if TYPE_CHECKING:`` are left out: they never run, and they are how two modules name
each other's types in annotations. A strongly connected component of more than one
module is a cycle.
"""

from __future__ import annotations

import grimp
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def _graph() -> grimp.ImportGraph:
    # cache_dir=None: no .grimp_cache folder written into the working directory
    return grimp.build_graph("cranedyn", exclude_type_checking_imports=True, cache_dir=None)


def _cycles(graph: grimp.ImportGraph) -> list[list[str]]:
    """The strongly connected components of more than one module, each sorted."""
    mods = sorted(graph.modules)
    index = {m: i for i, m in enumerate(mods)}
    edges = [
        (index[m], index[d])
        for m in mods
        for d in graph.find_modules_directly_imported_by(m)
        if d in index
    ]
    rows, cols = np.array(edges, int).reshape(-1, 2).T
    a = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(mods), len(mods)))
    _, label = connected_components(a.tocsr(), directed=True, connection="strong")
    groups: dict[int, list[str]] = {}
    for m, k in zip(mods, label):
        groups.setdefault(int(k), []).append(m)
    return sorted(g for g in groups.values() if len(g) > 1)


def test_grimp_sees_function_local_imports():
    """The check below would be blind to the imports that hid the old cycles if grimp
    read only module-level ones: cli.run imports the runner inside its command."""
    g = _graph()
    assert "cranedyn.runner" in g.find_modules_directly_imported_by("cranedyn.cli.run")
    src = (__import__("pathlib").Path(__file__).parents[1] / "src/cranedyn/cli/run.py").read_text()
    assert "\n    from ..runner import" in src and "\nfrom ..runner import" not in src


def test_the_cycle_finder_finds_a_cycle():
    class Fake:
        modules = frozenset({"a", "b", "c"})

        @staticmethod
        def find_modules_directly_imported_by(m):
            return {"a": {"b"}, "b": {"a"}, "c": {"a"}}[m]

    assert _cycles(Fake()) == [["a", "b"]]  # type: ignore[arg-type]


def test_no_import_cycles():
    cycles = _cycles(_graph())
    assert not cycles, "import cycles (strongly connected components):\n" + "\n".join(
        " <-> ".join(c) for c in cycles
    )


def test_rooms_below_cli_never_import_it():
    g = _graph()
    cli = {m for m in g.modules if m == "cranedyn.cli" or m.startswith("cranedyn.cli.")}
    bad = {
        m: sorted(g.find_modules_directly_imported_by(m) & cli)
        for m in g.modules
        if m not in cli and g.find_modules_directly_imported_by(m) & cli
    }
    assert not bad, bad
