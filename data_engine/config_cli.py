"""argparse options derived from a config dataclass, so a CLI does not re-list every field by hand.

Each init field with a plain type becomes ``--field-name`` (or ``metadata["cli"]``), with the
field's type, ``metadata["help"]``, ``metadata["choices"]`` and its default shown in the help;
``Literal[...]`` fields take one of their values, ``tuple[X, ...]`` (or ``| None``) fields take one or more values (each
also split at ``metadata["sep"]`` when given: ``--net-arch 256,256``), ``bool`` fields are flags
(``--name`` when the default is False, ``--name/--no-name`` otherwise). Nested configs and
fields marked ``metadata["cli"] = None`` are left out. Options not given on the command line are
absent from the namespace (``argparse.SUPPRESS``), so :func:`config_from_args` applies only what
the user typed on top of a base config (e.g. the ``--tiny`` preset keeps its own sizes).
"""

from __future__ import annotations

import argparse
import dataclasses
import types
import typing
from collections.abc import Collection
from typing import Any

from data_engine.config_io import config_from_dict

_SCALARS = (int, float, str)


def option(default: Any = dataclasses.MISSING, help: str = "", **metadata: Any) -> Any:
    """A dataclass field with CLI metadata: ``towns: tuple[str, ...] = option(("town03",), "towns", cli="--town")``."""
    return dataclasses.field(default=default, metadata={"help": help, **metadata})


def _scalar(hint: Any) -> type | None:
    """The scalar type a command-line value is parsed as (``str | None`` -> ``str``), or None if none fits."""
    if typing.get_origin(hint) is typing.Literal:
        kinds = {type(a) for a in typing.get_args(hint)}
        return kinds.pop() if len(kinds) == 1 and kinds <= set(_SCALARS) else None
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(hint) if a is not type(None)]
        return options[0] if len(options) == 1 and options[0] in _SCALARS else None
    return hint if hint in _SCALARS else None


def _optional(hint: Any) -> Any:
    """``X | None`` -> ``X`` (a ``tuple[str, ...] | None`` field takes values like a tuple one); else ``hint``."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(hint) if a is not type(None)]
        if len(options) == 1:
            return options[0]
    return hint


def cli_fields(cls: type) -> list[tuple[dataclasses.Field, str, Any]]:
    """(field, option string, type hint) of every field of ``cls`` that has a command-line option."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        flag = f.metadata.get("cli", "--" + f.name.replace("_", "-"))
        if not f.init or flag is None or (isinstance(hints[f.name], type) and dataclasses.is_dataclass(hints[f.name])):
            continue
        out.append((f, flag, hints[f.name]))
    return out


class _Split:
    """argparse ``type`` of a ``sep``-separated list: ``"256,256"`` -> ``[256, 256]`` (named in argparse's errors)."""

    def __init__(self, kind: type, sep: str) -> None:
        self.kind, self.sep, self.__name__ = kind, sep, f"{sep!r}-separated {kind.__name__}"

    def __call__(self, text: str) -> list[Any]:
        return [self.kind(part) for part in text.split(self.sep)]


class _OrNone:
    """argparse ``type`` of an optional scalar whose default is not None: ``"none"`` -> None, else ``kind(text)``."""

    def __init__(self, kind: type) -> None:
        self.kind, self.__name__ = kind, f"{kind.__name__} or 'none'"

    def __call__(self, text: str) -> Any:
        return None if text.lower() == "none" else self.kind(text)


class _Flatten(argparse.Action):
    """Joins the lists of several ``_Split`` values: ``--net-arch 256,256`` == ``--net-arch 256 256``."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        setattr(namespace, self.dest, [v for chunk in values for v in chunk])


def add_config_arguments(parser: argparse.ArgumentParser, cls: type, exclude: Collection[str] = (),
                         dest_prefix: str = "") -> None:
    """Add one option per command-line field of the dataclass ``cls`` (see the module docstring).

    ``dest_prefix`` keeps the namespace entries of two configs apart when both have a field of the same
    name (e.g. ``"env."``: ``EnvConfig.seed`` as ``--env-seed`` next to ``TrainConfig.seed`` as ``--seed``);
    pass the same prefix to :func:`config_from_args`.
    """
    for f, flag, hint in cli_fields(cls):
        if f.name in exclude:
            continue
        default = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
        required = default is dataclasses.MISSING
        text = f.metadata.get("help", "")
        kwargs: dict[str, Any] = {"dest": dest_prefix + f.name, "default": argparse.SUPPRESS}
        if hint is not bool and typing.get_origin(hint) is not typing.Literal:  # a Literal's usage lists its values
            kwargs["metavar"] = flag.lstrip("-").upper().replace("-", "_")
        if hint is bool:
            kwargs["action"] = "store_true" if default is False else argparse.BooleanOptionalAction
        elif typing.get_origin(_optional(hint)) is tuple and _scalar(typing.get_args(_optional(hint))[0]) is not None:
            kwargs |= {"nargs": "+", "type": _scalar(typing.get_args(_optional(hint))[0])}
            if "sep" in f.metadata:
                kwargs |= {"type": _Split(kwargs["type"], f.metadata["sep"]), "action": _Flatten}
            joiner = f.metadata.get("sep", " ")
            if not required and default is not None:
                default = joiner.join(str(v) for v in default) or "none"
        elif _scalar(hint) is not None:
            kwargs["type"] = _scalar(hint)
            if _optional(hint) is not hint and default is not None:  # an X | None field: "none" gives None
                kwargs["type"] = _OrNone(kwargs["type"])
        else:
            raise TypeError(f"{cls.__name__}.{f.name}: no command-line form for type {hint}; mark it cli=None")
        if "choices" in f.metadata:
            kwargs["choices"] = f.metadata["choices"]
        elif typing.get_origin(hint) is typing.Literal:
            kwargs["choices"] = typing.get_args(hint)
        if required:
            kwargs["required"] = True
        elif hint is not bool:
            text = f"{text} (default: {default})" if text else f"default: {default}"
        parser.add_argument(flag, help=text or None, **kwargs)


def config_from_args[T](cls: type[T], args: argparse.Namespace, base: T | None = None, dest_prefix: str = "") -> T:
    """``base`` (or the defaults) with the options given on the command line applied; ValueError names a bad field."""
    given = {f.name: getattr(args, dest_prefix + f.name) for f, _, _ in cli_fields(cls)
             if hasattr(args, dest_prefix + f.name)}
    values = (dataclasses.asdict(base) if base is not None else {}) | given  # type: ignore[call-overload]
    return config_from_dict(cls, values, where="command line")


def apply_overrides[T](config: T, pairs: Collection[str], where: str) -> T:
    """``config`` with ``KEY=VALUE`` overrides applied (VALUE parsed as JSON, else taken as a string):
    ``apply_overrides(ExpertConfig(), ["offset_rate=0.4", "offset_range=[0.3,1.0]"], "--expert")``.

    For nested configs that have no options of their own; ValueError names the bad pair or field.
    """
    import json

    values: dict[str, Any] = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not key:
            raise ValueError(f"{where}: expected KEY=VALUE, got {pair!r}")
        try:
            values[key.strip()] = json.loads(text)
        except json.JSONDecodeError:
            values[key.strip()] = text
    return config_from_dict(type(config), dataclasses.asdict(config) | values, where=where)  # type: ignore[call-overload]
