"""Validate a `--json` output against the schema its command ships (pyharness/schemas/) and
the common style rules of pyharness/commands/common.py (used by the CLI tests)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pyharness.commands.common import SCHEMA_VERSION, bad_json_keys, schema_path


#: the schemas of the programs under tools/ (their JSON has the CLI's envelope and style)
TOOL_SCHEMAS = Path(__file__).resolve().parents[1] / "tools" / "schemas"


def validate(doc: dict[str, Any], schema_dir: Path | None = None) -> None:
    """`doc` against its command's schema (pyharness/schemas/, or `schema_dir`, e.g.
    TOOL_SCHEMAS for a tools/ program) and the style rules."""
    import jsonschema

    assert isinstance(doc.get("command"), str), "no command field"
    assert doc.get("schema_version") == SCHEMA_VERSION
    assert isinstance(doc.get("status"), str), "status is not a name"
    path = schema_path(doc["command"]) if schema_dir is None else schema_dir / f"{doc['command']}.schema.json"
    assert path.exists(), f"no schema {path.name} for command {doc['command']!r}"
    schema = json.loads(path.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(doc), key=lambda e: list(e.path))
    assert not errors, "\n".join(f"{list(e.path)}: {e.message}" for e in errors[:10])
    assert not bad_json_keys(doc), f"keys not snake_case: {bad_json_keys(doc)}"
