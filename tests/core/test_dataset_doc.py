"""docs/dataset.md describes the tables as the code writes them: every column of the grasps schema with its type,
every fixed column of the validation schema, and each protocol's direction columns."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from omnidex_core.dataset import grasp_schema
from omnidex_core.sim.protocols import PROTOCOLS
from omnidex_core.sim.types import direction_key
from omnidex_core.sim.validate import validation_schema

DOC = Path(__file__).resolve().parents[2] / "docs" / "dataset.md"


def _rows(section: str) -> dict[str, str]:
    """column -> type of the first table under the heading ``section``."""
    text = DOC.read_text()
    start = text.index(f"## {section}")
    end = text.find("\n## ", start + 1)
    body = text[start:end if end > 0 else None]
    return {m.group(1): m.group(2).strip() for m in re.finditer(r"^\| `([^`]+)` \| ([^|]+) \|", body, re.M)}


def _type(t) -> str:
    return str(t).replace("list<item: ", "list<")


def test_grasps_table_names_every_column_with_its_type():
    rows = _rows("The grasps table")
    schema = {f.name: _type(f.type) for f in grasp_schema()}
    assert list(rows) == list(schema), "the doc lists the columns in the schema's order"
    assert rows == schema


@pytest.mark.parametrize("protocol", sorted(PROTOCOLS))
def test_validation_tables_name_every_column(protocol):
    rows = _rows("Validation tables")
    keys = [direction_key(d) for d in PROTOCOLS[protocol].direction_names]
    text = DOC.read_text()
    for f in validation_schema(protocol):
        name = f.name
        for k in keys:
            if name.startswith(k + "_"):
                name = "<direction>" + name[len(k):]
                break
        assert rows.get(name) == _type(f.type), name
    for k in keys:
        assert f"`{k}`" in text, k
