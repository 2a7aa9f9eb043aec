"""Helpers shared by the CLI sub-commands: argument checking and output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Iterable, Sequence

import numpy as np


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
    q = np.asarray(values, dtype=float)
    n = float(np.linalg.norm(q))
    if n == 0.0 or abs(n - 1.0) > tol:
        raise UsageError(f"{name}: quaternion norm {n:.6g} is not 1 (tolerance {tol})")
    return q / n


def emit_json(payload: dict[str, Any]) -> None:
    json.dump(payload, sys.stdout, indent=2, default=_jsonable)
    sys.stdout.write("\n")


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def print_table(headers: Sequence[str], rows: Iterable[Sequence[Any]], fmt: str = "{:>12.6g}") -> None:
    """Print an aligned plain-text table."""
    rendered = [[c if isinstance(c, str) else fmt.format(c) for c in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in rendered)) if rendered else len(h)
              for i, h in enumerate(headers)]
    print("  ".join(h.rjust(w) for h, w in zip(headers, widths)))
    print("  ".join("-" * w for w in widths))
    for r in rendered:
        print("  ".join(c.rjust(w) for c, w in zip(r, widths)))
