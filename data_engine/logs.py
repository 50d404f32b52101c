"""Logging of the command-line tools: the project's own messages at INFO, third-party ones from WARNING.

A root logger at INFO lets every library's INFO lines through (matplotlib's "Using categorical units ..."
once per plotted axis, among others), which buries the few lines a user runs the tool for.
"""

from __future__ import annotations

import logging
import sys

PROJECT_PACKAGES = ("data_engine", "perception", "policy", "evaluation")


def configure_cli_logging(verbose: bool = False) -> None:
    """Root at WARNING (DEBUG with ``verbose``: everything), the project's packages at INFO (DEBUG)."""
    logging.basicConfig(level=logging.DEBUG if verbose else logging.WARNING, stream=sys.stderr,
                        format="%(levelname)s %(name)s: %(message)s")
    for name in PROJECT_PACKAGES:
        logging.getLogger(name).setLevel(logging.DEBUG if verbose else logging.INFO)
