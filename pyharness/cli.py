"""The `geoslew` command line: one sub-command per module in `pyharness.commands`.

Each command module defines `register(subparsers)`, which adds its parser and sets
`func(args) -> int` as the handler. Bad input raises `UsageError` (exit 2, one line on
stderr); a handler returns its own exit code otherwise.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from pyharness.commands import COMMAND_MODULES
from pyharness.commands.common import UsageError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would print usage; keep it to one line
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="geoslew", description="geoslew attitude guidance harness")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(f"pyharness.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        return int(args.func(args))
    except UsageError as exc:
        print(f"geoslew: error: {exc}", file=sys.stderr)
        return 2
