"""structure/__init__.py loads its submodules on first use (PEP 562): the names exist in
three lists there (the TYPE_CHECKING imports for the type checker, the name -> module
table for the run time, __all__). They must agree, and each name must be the object its
submodule defines."""

import ast
import importlib
import pathlib

import cranedyn.structure as structure


def _type_checking_imports() -> dict[str, str]:
    tree = ast.parse(pathlib.Path(structure.__file__).read_text())
    out: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom) and imp.level == 1
                out.update({a.name: str(imp.module) for a in imp.names})
    return out


def test_the_three_name_lists_agree_and_resolve_to_their_submodules_objects():
    where = structure._WHERE
    assert _type_checking_imports() == where
    assert sorted(structure.__all__) == sorted(where)
    for name, module in where.items():
        sub = importlib.import_module(f"cranedyn.structure.{module}")
        assert getattr(structure, name) is getattr(sub, name)
