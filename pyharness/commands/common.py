"""Helpers shared by the CLI sub-commands: argument checking, output paths and JSON.

JSON style (every `--json` output; checked by tests/test_cli_json_schemas.py against the
schema each command ships in pyharness/schemas/<command>.schema.json, spaces in the command
replaced by "_", e.g. plan_natural.schema.json):

- ONE object per run, printed by :func:`emit_json`, which puts ``"command"`` (the
  sub-command as typed, e.g. ``"plan natural"``) and ``"schema_version"``
  (:data:`SCHEMA_VERSION`) first;
- keys snake_case (``^[a-z][a-z0-9_]*$``, also inside nested objects, so data names such
  as cores are written ``cortex_m3``) with the unit at the end: ``t_s``, ``w0_rad_s``,
  ``energy_j``, ``torque_nm``, ``in_nms``, ``f2_n2m2s``; unitless values carry none;
- the one exception: keys an issue spells out as the command's interface keep that spelling,
  listed in :data:`ISSUE_KEYS` per command (issue 15: ``geoslew se2 plan`` has ``H``, ``M``,
  ``c``, ``branch``, ``cost``, ``collision_free`` and ``samples`` of ``t, X, Y, theta, v,
  omega``; of these only ``H``, ``M``, ``X``, ``Y`` are not snake_case, and ``segments``
  reuses ``H``, ``M`` for the same quantities per segment); every other key follows the rule;
- ``"status"``: a name string, ``"ok"`` on success, otherwise the command's documented
  failure name (``"constraints_not_met"``, ...); C statuses in ``*_status`` fields are
  gs_status_t names (``"GS_OK"``, ``"GS_ERR_RANGE"``: :func:`c_status_name`);
- values computed by the float32 flight build are printed at float32 precision (the
  shortest decimal that reads back to the same float32: :func:`f32`, or
  ``emit_json(..., float32=True)`` for a payload that is float32 throughout); double
  values at full precision; NaN/Inf never appear (null instead).

Exit codes: 0 success, 1 a run that completed but failed its check (documented per
command), 2 bad input (:class:`UsageError`, one line on stderr), 3 no feasible plan
(`plan`), 4 a file error during the run (one line on stderr), 141 stdout closed (a pipe
into `head`: no message).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

if TYPE_CHECKING:  # numpy is imported where used: `geoslew --help` must not pay for it
    import numpy as np

#: version of every command's JSON layout (bump with a schema change that is not additive)
SCHEMA_VERSION = 1
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_NO_PLAN = 3
EXIT_IO = 4
EXIT_PIPE = 141
SNAKE_CASE = re.compile(r"^[a-z][a-z0-9_]*$")
#: JSON keys an issue specifies verbatim for a command (they are its interface and keep
#: their spelling; the snake_case check allows exactly these, for that command only)
ISSUE_KEYS: dict[str, frozenset[str]] = {
    # issue 15: "JSON with H, M, c, branch, cost, collision_free and samples of t, X, Y, theta, v, omega"
    "se2 plan": frozenset({"H", "M", "c", "branch", "cost", "collision_free", "samples",
                           "t", "X", "Y", "theta", "v", "omega"}),
}


class UsageError(Exception):
    """Bad command-line input: reported as one line on stderr, exit code 2."""


def finite_float(text: str) -> float:
    """argparse type: a finite float (NaN and Inf are refused with a clear message)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not finite")
    return value


def positive_float(text: str) -> float:
    value = finite_float(text)
    if value <= 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} must be positive")
    return value


def unit_quaternion(values: Sequence[float], name: str, tol: float = 1e-2) -> np.ndarray:
    """Normalise a user quaternion; refuse one whose norm is zero or far from 1.

    The thesis prints quaternions rounded to 2-3 digits, so a norm within `tol` of 1 is
    accepted and normalised.
    """
    import numpy as np

    q = np.asarray(values, dtype=float)
    n = float(np.linalg.norm(q))
    if n == 0.0 or abs(n - 1.0) > tol:
        raise UsageError(f"{name}: quaternion norm {n:.6g} is not 1 (tolerance {tol})")
    return q / n


def emit_json(command: str | Mapping[str, Any], payload: Mapping[str, Any] | None = None, *,
              float32: bool = False) -> None:
    """Print ONE JSON object ``{"command": command, "schema_version": SCHEMA_VERSION, **payload}``.

    `payload` must hold ``"status"`` (a name string); numpy arrays and scalars are
    converted, NaN/Inf become null, and with ``float32=True`` every float is printed at
    float32 precision (use :func:`f32` on single fields instead when the payload mixes
    float32 and double values). The legacy one-argument form ``emit_json(payload)`` is
    accepted only when the payload already names its ``"command"``.
    """
    if payload is None:
        if not isinstance(command, Mapping) or "command" not in command:
            raise TypeError('emit_json(command, payload): name the sub-command, e.g. emit_json("plan natural", out)')
        payload = {k: v for k, v in command.items() if k != "command"}
        command = str(command["command"])
    if not isinstance(command, str) or not command:
        raise TypeError("emit_json: command must be the sub-command name")
    if not isinstance(payload.get("status"), str):
        raise TypeError(f"emit_json({command!r}): the payload needs a \"status\" name string")
    text = json.dumps(json_document(command, payload, float32=float32), indent=2, allow_nan=False)
    sys.stdout.write(text + "\n")


def json_document(command: str, payload: Mapping[str, Any], *, float32: bool = False) -> dict[str, Any]:
    """The ONE object :func:`emit_json` prints, as plain JSON values: ``"command"``,
    ``"schema_version"`` (:data:`SCHEMA_VERSION`) and ``"status"`` first, then the rest of
    `payload` (numpy converted, NaN/Inf as null, `float32` as for :func:`emit_json`). The
    programs under tools/ write their JSON through this too (:func:`write_json`), with the
    tool's file name as the command (``"sr_vs_qf"`` for tools/sr_vs_qf.py)."""
    if not isinstance(command, str) or not command:
        raise TypeError("json_document: command must be the (sub-)command name")
    if not isinstance(payload.get("status"), str):
        raise TypeError(f"json_document({command!r}): the payload needs a \"status\" name string")
    doc = {"command": command, "schema_version": SCHEMA_VERSION, "status": payload["status"]}
    doc.update({k: v for k, v in payload.items() if k not in doc})
    return _plain(doc, float32)


def write_json(path: str | os.PathLike[str], command: str, payload: Mapping[str, Any], *,
               float32: bool = False) -> dict[str, Any]:
    """Write :func:`json_document` of `command` to `path` (parent directories created; check
    the path with :func:`check_output_file` before a long run) and return the document."""
    doc = json_document(command, payload, float32=float32)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    return doc


def f32(value: Any) -> Any:
    """`value` (float, numpy scalar or array, list, tuple, dict of them) with every float
    replaced by the shortest decimal that reads back to the same float32, as a Python
    float (so json prints that decimal: 0.1f prints 0.1, not 0.10000000149011612)."""
    return _plain(value, True)


def _f32_scalar(x: float) -> float:
    import numpy as np

    v = np.float32(x)
    if not np.isfinite(v):
        return float(v)
    return float(np.format_float_scientific(v, unique=True, trim="-"))


def _plain(obj: Any, float32: bool) -> Any:
    import numpy as np

    if isinstance(obj, Mapping):
        return {str(k): _plain(v, float32) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return [_plain(v, float32 or obj.dtype == np.float32) for v in obj.tolist()]
    if isinstance(obj, (list, tuple)):
        return [_plain(v, float32) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, np.float32):
        float32 = True
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not math.isfinite(x):
            return None
        return _f32_scalar(x) if float32 else x
    if obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def schema_path(command: str) -> Path:
    """The JSON Schema shipped for `command` (package data pyharness/schemas/)."""
    return Path(__file__).resolve().parent.parent / "schemas" / f"{command.replace(' ', '_')}.schema.json"


def c_status_name(code: int) -> str:
    """gs_status_t name of a C status code ("GS_OK", "GS_ERR_RANGE", ...)."""
    from pyharness.flight import FLOAT  # the extension loads only when a command needs it

    return FLOAT.status_name(int(code))


def bad_json_keys(obj: Any, path: str = "", allowed: frozenset[str] | None = None) -> list[str]:
    """Keys anywhere in `obj` that are not snake_case (the schema test uses this).

    With `allowed` unset and `obj` a command's output, the keys :data:`ISSUE_KEYS` lists for
    its ``"command"`` are allowed too (and only those)."""
    if allowed is None:
        allowed = ISSUE_KEYS.get(str(obj.get("command")), frozenset()) if isinstance(obj, Mapping) else frozenset()
    bad: list[str] = []
    if isinstance(obj, Mapping):
        for k, v in obj.items():
            if not SNAKE_CASE.match(str(k)) and str(k) not in allowed:
                bad.append(f"{path}/{k}")
            bad += bad_json_keys(v, f"{path}/{k}", allowed)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            bad += bad_json_keys(v, f"{path}[{i}]", allowed)
    return bad


# -- output paths: checked before any work starts -------------------------------------------
def check_output_file(path: str, flag: str) -> Path:
    """Make sure `path` can be written (parent directories created), before the run.

    Raises UsageError naming `flag` otherwise; a file that did not exist is not left behind.
    """
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{flag}: {path} is a directory")
    existed = p.exists()
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        with open(p, "a"):
            pass
    except OSError as exc:
        raise UsageError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
    if not existed:
        p.unlink()
    return p


def check_output_dir(path: str, flag: str) -> Path:
    """Create directory `path` if needed and make sure files can be written in it, before
    the run; UsageError naming `flag` otherwise."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise UsageError(f"{flag}: {path} is not a directory")
    probe = p / f".geoslew-write-test-{os.getpid()}"
    try:
        p.mkdir(parents=True, exist_ok=True)
        with open(probe, "w"):
            pass
        probe.unlink()
    except OSError as exc:
        raise UsageError(f"{flag}: cannot write in {path}: {exc.strerror or exc}") from None
    return p


def print_table(headers: Sequence[str], rows: Iterable[Sequence[Any]], fmt: str = "{:>12.6g}") -> None:
    """Print an aligned plain-text table."""
    rendered = [[c if isinstance(c, str) else fmt.format(c) for c in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in rendered)) if rendered else len(h)
              for i, h in enumerate(headers)]
    print("  ".join(h.rjust(w) for h, w in zip(headers, widths)))
    print("  ".join("-" * w for w in widths))
    for r in rendered:
        print("  ".join(c.rjust(w) for c, w in zip(r, widths)))


# -- programs under tools/: the CLI's argument errors and exit codes --------------------------
class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors raise :class:`UsageError` (one line on stderr, exit 2,
    no usage block), as the `geoslew` command line's parser; for the programs under tools/."""

    def error(self, message: str) -> None:
        raise UsageError(message)


def run_tool(prog: str, main: Any, argv: Sequence[str] | None = None) -> int:
    """Run a tools/ program's ``main(argv) -> int`` with the CLI's error handling (pyharness/cli.py):
    :class:`UsageError` -> ``prog: error: message`` on stderr, exit 2; a file error -> one line,
    exit 4; a closed stdout -> exit 141 silently; Ctrl-C -> exit 130. Never a traceback for these."""
    try:
        code = int(main(None if argv is None else list(argv)))
        sys.stdout.flush()
        return code
    except UsageError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except Exception:  # captured or already closed stdout
            pass
        return EXIT_PIPE
    except OSError as exc:
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"{prog}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_IO
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def pick_names(text: str, choices: Sequence[str], flag: str, what: str = "case",
               allow_none: bool = False) -> list[str]:
    """A comma-separated list of names from `choices` ("all": every one; with `allow_none`,
    "none": an empty list), in the order given; :class:`UsageError` naming `flag` for an
    unknown name or an empty list."""
    if text.strip() == "all":
        return list(choices)
    if allow_none and text.strip() == "none":
        return []
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in choices]
    if bad:
        raise UsageError(f"{flag}: unknown {what}{'s' if len(bad) > 1 else ''} {', '.join(bad)} "
                         f"(choose from {', '.join(choices)})")
    if not names:
        raise UsageError(f"{flag}: no {what} given")
    return names
