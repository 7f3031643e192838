"""The controllers a campaign names: type + keyword parameters -> a fresh controller."""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from typing import Any

from ..control import InputShaper, LQRSwayDamping, OpenLoop, PDSwayDamping, Smoother
from ..control.controllers import Controller

__all__ = ["controller_params", "make_controller"]

# type -> (class, the positional presets the type stands for)
_TYPES: dict[str, tuple[type[Controller], dict[str, Any]]] = {
    "open-loop": (OpenLoop, {}),
    "zv": (InputShaper, {"kind": "ZV"}),
    "zvd": (InputShaper, {"kind": "ZVD"}),
    "smoother": (Smoother, {"kind": "moving_average"}),
    "lowpass": (Smoother, {"kind": "lowpass"}),
    "pd": (PDSwayDamping, {}),
    "lqr": (LQRSwayDamping, {}),
}
# constructor arguments a campaign cannot set (objects, or what the type fixes)
_NOT_PARAMS = {"self", "base", "kind"}


def controller_params(type_: str) -> tuple[str, ...]:
    """The keyword parameters a campaign may set on a controller type."""
    cls, _ = _TYPES[type_]
    sig = inspect.signature(cls.__init__)
    return tuple(
        n
        for n, p in sig.parameters.items()
        if n not in _NOT_PARAMS and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    )


def make_controller(type_: str, params: Mapping[str, Any] | None = None) -> Controller:
    """A fresh controller of ``type_`` (a campaign's controller type) with ``params``.

    ValueError naming the parameter for one the type does not take (and whatever the
    controller's constructor says of a bad value)."""
    if type_ not in _TYPES:
        raise ValueError(f"unknown controller type {type_!r}; allowed: {', '.join(_TYPES)}")
    cls, preset = _TYPES[type_]
    params = dict(params or {})
    allowed = controller_params(type_)
    bad = [k for k in params if k not in allowed]
    if bad:
        raise ValueError(
            f"controller {type_!r}: unknown parameter(s) {bad}; allowed: "
            f"{', '.join(allowed) or 'none'}"
        )
    # a list in TOML is a tuple argument (the LQR weights q)
    kw = {k: tuple(v) if isinstance(v, list) else v for k, v in params.items()}
    return cls(**preset, **kw)
