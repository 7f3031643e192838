"""Scenario errors: :class:`ScenarioError` and pydantic's errors rewritten as messages.

Every problem with a scenario, whatever found it (the TOML parser, the schema, the motion
checks), reaches the user as one :class:`ScenarioError` with one message per problem,
each naming the key (dotted: ``rope.split_factor``), the value found and what is allowed
(the unit and range that the schema's ``Field`` carries in ``json_schema_extra``).
"""

from __future__ import annotations

import functools
import types
import typing
from collections.abc import Sequence
from typing import Annotated, Any, Union

from pydantic import BaseModel, ValidationError

__all__ = ["ScenarioError", "validation_messages"]

_MAX_SHOWN_ERRORS = 40  # further problems are counted, not listed
_MAX_SHOWN_INPUT = 60  # characters of a bad value quoted in a message


class ScenarioError(ValueError):
    """An invalid scenario; ``errors`` is the list of messages (one per problem)."""

    def __init__(self, errors: list[str] | str, source: str | None = None):
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        self.source = source
        head = f"invalid scenario{f' {source}' if source else ''}"
        shown = self.errors[:_MAX_SHOWN_ERRORS]
        if len(self.errors) > len(shown):
            shown = shown + [f"... and {len(self.errors) - len(shown)} more problems"]
        super().__init__(head + ":\n  - " + "\n  - ".join(shown))


@functools.cache
def _tagged_unions(root: type[BaseModel]) -> tuple[frozenset[str], frozenset[str]]:
    """(keys, tags) of the tagged unions under ``root``: the fields holding one of
    several models told apart by their ``type`` literal (``motion.trolley``, ...) and
    those literals, which pydantic puts into an error's location after the key."""
    keys: set[str] = set()
    tags: set[str] = set()
    todo, seen = [root], set()
    while todo:
        model = todo.pop()
        if model in seen:
            continue
        seen.add(model)
        for name, f in model.model_fields.items():
            ann = f.annotation
            members: list[Any] = []
            for a in typing.get_args(ann) or (ann,):
                if typing.get_origin(a) is Annotated:
                    a = typing.get_args(a)[0]
                members.extend(typing.get_args(a) or (a,))
            models = [m for m in members if isinstance(m, type) and issubclass(m, BaseModel)]
            todo.extend(models)
            literals = [
                t
                for m in models
                if "type" in m.model_fields
                for t in typing.get_args(m.model_fields["type"].annotation)
            ]
            if len(models) > 1 and literals:
                keys.add(name)
                tags.update(literals)
    return frozenset(keys), frozenset(tags)


def _clean_loc(loc: Sequence[Any], root: type[BaseModel]) -> list[Any]:
    """``loc`` as the user wrote it: the union tags after a tagged-union key dropped."""
    keys, tags = _tagged_unions(root)
    out = []
    for i, part in enumerate(loc):
        if isinstance(part, str) and part in tags and i > 0 and loc[i - 1] in keys:
            continue
        out.append(part)
    return out


def _unwrap(ann: Any) -> list[Any]:
    """Strip Optional/Annotated; return a list of candidate types."""
    origin = typing.get_origin(ann)
    if origin is Annotated:
        return _unwrap(typing.get_args(ann)[0])
    if origin is Union or origin is types.UnionType:
        out = []
        for a in typing.get_args(ann):
            if a is not type(None):
                out.extend(_unwrap(a))
        return out
    args = typing.get_args(ann)
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:  # a list of tables
        item = _unwrap(args[0])
        if any(isinstance(c, type) and issubclass(c, BaseModel) for c in item):
            return item
    return [ann]


def _resolve(loc: Sequence[Any], root: type[BaseModel]) -> tuple[Any, Any]:
    """(model class at loc[:-1], FieldInfo of loc[-1]) as far as they can be found."""
    model: Any = root
    field = None
    i = 0
    loc = list(loc)
    while i < len(loc):
        part = loc[i]
        if isinstance(part, int) and field is not None and i > 0:  # an item of a list of tables
            i += 1
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return None, None
        if part not in model.model_fields:
            return model, None
        field = model.model_fields[part]
        if i == len(loc) - 1:
            return model, field
        cands = [
            c for c in _unwrap(field.annotation) if isinstance(c, type) and issubclass(c, BaseModel)
        ]
        if len(cands) > 1 and i + 1 < len(loc):
            tag = loc[i + 1]
            match = [
                c
                for c in cands
                if "type" in c.model_fields
                and tag in typing.get_args(c.model_fields["type"].annotation)
            ]
            if match:
                model = match[0]
                i += 2
                continue
        if not cands:
            return model, field
        model = cands[0]
        i += 1
    return model, field


def _shown(v: object) -> str:
    """repr of a bad value for a message: escaped (safe on a terminal) and short."""
    r = repr(v)
    return r if len(r) <= _MAX_SHOWN_INPUT else r[: _MAX_SHOWN_INPUT - 3] + "..."


def validation_messages(err: ValidationError, root: type[BaseModel]) -> list[str]:
    """One message per problem of ``err`` (raised validating ``root``): the dotted key,
    what is wrong, the value found and what is allowed there."""
    msgs: list[str] = []
    for e in err.errors():
        loc = tuple(e.get("loc", ()))
        clean = _clean_loc(loc, root)
        name = ".".join(str(p) for p in clean) or "scenario file"
        ctx = e.get("ctx") or {}
        inner = ctx.get("error")
        if isinstance(inner, ScenarioError):
            prefix = ".".join(str(p) for p in clean)
            for m in inner.errors:
                head = m.split(":", 1)[0]
                # messages from sections name their own field; from sub-models prefix loc
                if prefix and not head.startswith(prefix.split(".")[0]):
                    m = f"{prefix}: {m}"
                msgs.append(m)
            continue
        typ = e.get("type")
        if typ == "extra_forbidden":
            model, _ = _resolve(loc[:-1] + ("__none__",), root)
            allowed = ", ".join(model.model_fields) if model is not None else "?"
            msgs.append(
                f"{name}: unknown key (value {_shown(e.get('input'))}); allowed keys "
                f"here: {allowed}"
            )
            continue
        if typ == "missing":
            msgs.append(f"{name}: missing required key")
            continue
        if typ == "union_tag_invalid":
            msgs.append(
                f"{name}: unknown type {ctx.get('tag')!r}; allowed: {ctx.get('expected_tags')}"
            )
            continue
        if typ == "union_tag_not_found":
            msgs.append(f"{name}: missing key 'type'; allowed: {ctx.get('expected_tags', '')}")
            continue
        _, field = _resolve(loc, root)
        if typ == "value_error":  # our own checks (strings): the message says what is allowed
            msg = str(e.get("msg", "")).removeprefix("Value error, ")
            msgs.append(f"{name}: {msg} (got {_shown(e.get('input'))})")
            continue
        allowed = ""
        if field is not None and isinstance(field.json_schema_extra, dict):
            a = field.json_schema_extra.get("allowed") or ""
            u = field.json_schema_extra.get("unit") or ""
            allowed = f"; allowed: {a}" if a else ""
            if u and u != "-":
                allowed += f" [{u}]"
        msgs.append(f"{name}: {e.get('msg')} (got {_shown(e.get('input'))}){allowed}")
    return msgs
