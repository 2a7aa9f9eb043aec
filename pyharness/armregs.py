"""Register lists of ARM Thumb-2 disassembly (`push {r4-r7, lr}`, `vpush {d8-d9}`).

Standard library only: `tools/target/stack_usage.py` runs under the system python3 at
image build time, `pyharness.pil` inside the venv; both count words with this.
"""

from __future__ import annotations

import re


def reglist_words(operands: str) -> int:
    """32-bit words named by the `{...}` register list in `operands` (a d register is 2,
    ranges expand); 0 when there is no list."""
    m = re.search(r"\{([^}]*)\}", operands)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        if not part:
            continue
        width = 2 if part.startswith("d") else 1
        if "-" in part:
            a, b = part.split("-")
            n += (int(b[1:]) - int(a[1:]) + 1) * width
        else:
            n += width
    return n
