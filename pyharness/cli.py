"""The `geoslew` command line: one sub-command per module in `pyharness.commands`.

Each command module defines `register(subparsers)`, which adds its parser and sets
`func(args) -> int` as the handler. Bad input raises `UsageError` (exit 2, one line on
stderr); a handler returns its own exit code otherwise (codes in
`pyharness.commands.common`).

Start-up stays light: `geoslew --help` and `--version` import no command module (the
one-line summaries are read from the modules' source), and `geoslew CMD ...` imports only
the module of CMD, whose heavy imports (scipy, the plant, the emulator) happen inside
the handler. `make bench-cli` measures the start-up time.

Errors never end in a traceback: a closed stdout (`geoslew ... | head`) exits 141
silently, a file error one line on stderr and exit 4.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import importlib.util
import sys
from typing import Sequence

from pyharness import __version__
from pyharness.commands import COMMAND_MODULES
from pyharness.commands.common import UsageError, run_tool


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse would print usage; keep it to one line
        raise UsageError(message)


def _summary(name: str) -> str:
    """The `help=` of the module's add_parser(name, ...) call, read from its source (no
    import), else the first line of its docstring."""
    spec = importlib.util.find_spec(f"pyharness.commands.{name}")
    if spec is None or spec.origin is None:
        return ""
    try:
        with open(spec.origin, encoding="utf-8") as fh:
            tree = ast.parse(fh.read())
    except (OSError, SyntaxError):
        return ""
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "add_parser"
                and node.args and isinstance(node.args[0], ast.Constant) and node.args[0].value == name):
            for kw in node.keywords:
                if kw.arg == "help" and isinstance(kw.value, ast.Constant) and isinstance(kw.value.value, str):
                    return kw.value.value
    doc = ast.get_docstring(tree) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The full parser (every command module imported), or with `only` the parser in which
    only that command is real and the others are listed by name and summary."""
    parser = _Parser(prog="geoslew", description="geoslew attitude guidance harness")
    parser.add_argument("--version", action="version", version=f"geoslew {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for name in COMMAND_MODULES:
        if only is None or name == only:
            importlib.import_module(f"pyharness.commands.{name}").register(sub)
        else:
            sub.add_parser(name, help=_summary(name))
    return parser


def _command_word(argv: Sequence[str]) -> str | None:
    for a in argv:
        if not a.startswith("-"):
            return a
        if a in ("-h", "--help", "--version"):
            return None
    return None


def _run(argv: list[str]) -> int:
    word = _command_word(argv)
    if word is None:
        parser = build_parser(only="")           # help, version or nothing: no command imported
    elif word in COMMAND_MODULES:
        parser = build_parser(only=word)
    else:
        parser = build_parser()                  # let argparse name the valid choices
    args = parser.parse_args(argv)
    return int(args.func(args))


def main(argv: Sequence[str] | None = None) -> int:
    """The command line: one-line errors with their exit codes, never a traceback (the error
    handling the tools/ programs share, pyharness.commands.common.run_tool)."""
    return run_tool("geoslew", _run, list(sys.argv[1:] if argv is None else argv))
