"""Config dataclasses <-> plain dicts (the JSON saved next to every output), generically.

Every config in the package is a frozen dataclass whose ``to_dict`` is ``dataclasses.asdict``;
:func:`config_from_dict` is the inverse, driven by the field type hints: nested configs are
rebuilt from their dicts and JSON lists become the tuples the fields declare, so
``cls.from_dict(json.loads(json.dumps(c.to_dict()))) == c``. Unknown keys are an error that names
them (a config from other code must not be half-applied silently); missing keys keep their defaults.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from functools import cache
from typing import Any


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def config_from_dict[T](cls: type[T], data: Mapping[str, Any], where: str | None = None) -> T:
    """An instance of the dataclass ``cls`` from ``data`` (as written by ``to_dict`` / ``asdict``, possibly via JSON).

    ``where`` names the origin in errors (e.g. ``"manifest.json: config"``); ValueError says which key is wrong.
    """
    where = where or cls.__name__
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: expected an object with the fields of {cls.__name__}, got {type(data).__name__}")
    names = [f.name for f in dataclasses.fields(cls) if f.init]
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {unknown} for {cls.__name__} (expected some of {names})")
    hints = _hints(cls)
    values = {name: _convert(hints[name], data[name], f"{where}.{name}") for name in names if name in data}
    try:
        return cls(**values)
    except TypeError as exc:  # a required field is missing
        raise ValueError(f"{where}: {exc}") from exc


def _convert(hint: Any, value: Any, where: str) -> Any:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        if value is None:
            return None
        options = [a for a in typing.get_args(hint) if a is not type(None)]
        for option in options:  # the first option the value has the shape of
            if (dataclasses.is_dataclass(option) and isinstance(value, Mapping)) or (
                    typing.get_origin(option) is tuple and isinstance(value, list | tuple)):
                return _convert(option, value, where)
        return value
    if isinstance(hint, type) and dataclasses.is_dataclass(hint) and isinstance(value, Mapping):
        return config_from_dict(hint, value, where)
    if origin is tuple and isinstance(value, list | tuple):
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{where}[{k}]") for k, v in enumerate(value))
        if args and len(args) != len(value):
            raise ValueError(f"{where}: expected {len(args)} values, got {len(value)} ({list(value)})")
        return tuple(_convert(a, v, f"{where}[{k}]") for k, (a, v) in enumerate(zip(args, value, strict=False)))
    return value


class DictConfig:
    """Mixin for config dataclasses: ``to_dict`` (``asdict``) and its inverse ``from_dict``."""

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)  # type: ignore[call-overload]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], where: str | None = None) -> typing.Self:
        return config_from_dict(cls, data, where)
