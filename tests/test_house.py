"""House rules that a reader cannot check at a glance: the public API is annotated.

A public function is one a user can reach without a leading underscore: a
module-level function, or a method of a public class, in a module whose dotted name
has no part starting with ``_``, defined in cranedyn itself (not re-exported from a
dependency). Numba dispatchers are skipped (their signatures come from the call).
"""

import importlib
import inspect
import pkgutil

import cranedyn


def _modules():
    for info in pkgutil.walk_packages(cranedyn.__path__, "cranedyn."):
        if any(part.startswith("_") for part in info.name.split(".")[1:]):
            continue
        yield importlib.import_module(info.name)


def _public_functions():
    for mod in _modules():
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{mod.__name__}.{name}", obj
            elif inspect.isclass(obj):
                for mname, meth in vars(obj).items():
                    if mname.startswith("_") and mname != "__init__":
                        continue
                    if isinstance(meth, (staticmethod, classmethod)):
                        meth = meth.__func__
                    elif isinstance(meth, property):
                        meth = meth.fget
                    if inspect.isfunction(meth) and meth.__module__ == mod.__name__:
                        yield f"{mod.__name__}.{name}.{mname}", meth


def _missing(fun):
    sig = inspect.signature(fun)
    out = [
        p.name
        for p in sig.parameters.values()
        if p.annotation is inspect.Parameter.empty
        and p.name not in ("self", "cls")
        and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]
    if sig.return_annotation is inspect.Signature.empty and fun.__name__ != "__init__":
        out.append("return")
    return out


def test_public_api_is_annotated():
    gaps = {name: m for name, f in _public_functions() if (m := _missing(f))}
    listing = "\n".join(f"{k}: {', '.join(v)}" for k, v in sorted(gaps.items()))
    assert not gaps, f"{len(gaps)} public functions lack annotations:\n{listing}"
