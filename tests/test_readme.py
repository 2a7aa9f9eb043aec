"""README stays in sync with the code it quotes."""

from __future__ import annotations

import re
from pathlib import Path

from pyharness.commands import COMMAND_MODULES

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_c_example_is_tools_example_c():
    blocks = re.findall(r"```c\n(.*?)```", README, re.S)
    assert len(blocks) == 2
    assert blocks[0] == (ROOT / "tools" / "example.c").read_text()
    # the embedding section quotes the bare-metal loop of tools/target/main.c line by line
    main_c = {ln.strip() for ln in (ROOT / "tools" / "target" / "main.c").read_text().splitlines()}
    for line in blocks[1].splitlines():
        code = re.sub(r"/\*.*?\*/", "", line).strip()
        assert not code or code in main_c, f"README quotes a line not in tools/target/main.c: {code!r}"


def test_commands_quoted_exist():
    for name in re.findall(r"^geoslew (\w+)", README, re.M):
        assert name in COMMAND_MODULES, name
    makefile = (ROOT / "Makefile").read_text()
    for target in re.findall(r"^make (\w+)", README, re.M):
        assert re.search(rf"^{target}:", makefile, re.M), target
