"""data_engine.config_cli: the field types the package CLIs need (Literal, sep-split tuples, dest prefixes)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Literal

import pytest

from data_engine.config_cli import add_config_arguments, config_from_args, option


@dataclass(frozen=True)
class _Inner:
    seed: int = option(0, "inner seed", cli="--inner-seed")
    mode: Literal["a", "b"] = option("a", "mode")
    widths: tuple[int, ...] = option((4, 4), "widths", sep=",")
    path: str | None = option(None, "a path")
    on: bool = option(True, "switch", cli="--switch")
    hold: float | None = option(15.0, "an optional number with a default")


@dataclass(frozen=True)
class _Outer:
    seed: int = option(1, "outer seed")


def _parse(*argv: str) -> tuple[_Inner, _Outer]:
    parser = argparse.ArgumentParser(exit_on_error=False)
    add_config_arguments(parser, _Inner, dest_prefix="inner.")
    add_config_arguments(parser, _Outer)
    args = parser.parse_args(list(argv))
    return config_from_args(_Inner, args, dest_prefix="inner."), config_from_args(_Outer, args)


def test_types_and_prefixes() -> None:
    assert _parse() == (_Inner(), _Outer())
    inner, outer = _parse("--inner-seed", "5", "--seed", "7", "--mode", "b", "--widths", "8,16", "32",
                          "--path", "x", "--no-switch")
    assert inner == _Inner(seed=5, mode="b", widths=(8, 16, 32), path="x", on=False) and outer == _Outer(seed=7)


@pytest.mark.parametrize("argv", [["--mode", "c"], ["--widths", "8,x"]])
def test_bad_values_are_argparse_errors(argv: list[str]) -> None:
    with pytest.raises(argparse.ArgumentError):
        _parse(*argv)


def test_an_optional_scalar_with_a_default_takes_none() -> None:
    """``--no-progress-light-hold none``: an ``X | None`` field whose default is not None can be set to None."""
    assert _parse("--hold", "none")[0].hold is None
    assert _parse("--hold", "7.5")[0].hold == 7.5 and _parse()[0].hold == 15.0
    with pytest.raises(argparse.ArgumentError):
        _parse("--hold", "far")
