"""Bad data files fail on load with errors that name the file and the field path."""

from __future__ import annotations

import copy
import os

import pytest
import yaml

from omnidex_core.errors import OmniDexError
from omnidex_core.taxonomy import DEFAULT_PATH, TaxonomyDataError, load_taxonomy, parse_taxonomy


@pytest.fixture(scope="module")
def raw():
    return yaml.safe_load(DEFAULT_PATH.read_text())


def _write(tmp_path, data, name="broken.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def _load_error(tmp_path, data) -> str:
    p = _write(tmp_path, data)
    with pytest.raises(TaxonomyDataError) as ei:
        load_taxonomy(p)
    assert isinstance(ei.value, OmniDexError)
    msg = str(ei.value)
    assert msg.startswith(str(p.resolve())), msg   # names the file
    return msg


def test_packaged_file_is_valid(raw):
    assert len(parse_taxonomy(copy.deepcopy(raw)).types) == 33


def test_unknown_enum_value(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["types"][3]["opposition"] = "pinch"
    data["types"][5]["contacts"]["index"]["regions"] = ["nail"]
    msg = _load_error(tmp_path, data)
    assert "types[3].opposition" in msg and "'pinch'" in msg and "'palm', 'pad' or 'side'" in msg
    assert "types[5].contacts.index.regions[0]" in msg and "'nail'" in msg


def test_duplicate_id(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["types"][1]["id"] = 1
    msg = _load_error(tmp_path, data)
    assert "duplicate id 1 (types[0], types[1])" in msg and "missing id(s) [2]" in msg


def test_missing_type(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["types"] = [t for t in data["types"] if t["id"] != 33]
    for t in data["types"]:  # drop references to it so only the missing id is reported
        t["look_alikes"] = [la for la in t.get("look_alikes", []) if la["id"] != 33]
    msg = _load_error(tmp_path, data)
    assert "missing id(s) [33]" in msg


def test_dangling_look_alike_and_unordered_size(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["types"][0]["look_alikes"][0]["id"] = 99
    data["types"][2]["object_size_mm"] = {"dimension": "diameter", "min": 50, "max": 20}
    msg = _load_error(tmp_path, data)
    assert "types[2].object_size_mm" in msg and "min (50.0) must be below max (20.0)" in msg
    # pydantic errors come first; fix them and the cross-record check reports the dangling reference
    data["types"][2]["object_size_mm"] = {"dimension": "diameter", "min": 20, "max": 50}
    msg = _load_error(tmp_path, data)
    assert "types[0].look_alikes[0].id: no grasp type 99" in msg


def test_unknown_key_and_uncovered_virtual_finger(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["types"][0]["colour"] = "red"
    assert "types[0].colour: Extra inputs are not permitted" in _load_error(tmp_path, data)
    data = copy.deepcopy(raw)
    del data["types"][6]["contacts"]["ring"]
    assert "types[6].contacts: virtual-finger digit 'ring' has no contact entry" in _load_error(tmp_path, data)


def test_hand_profile_must_name_real_types(tmp_path, raw):
    data = copy.deepcopy(raw)
    data["hands"]["leap"]["infeasible"][40] = "no such type"
    data["hands"]["leap"]["fingers"] = ["thumb", "index", "pinky"]
    msg = _load_error(tmp_path, data)
    assert "hands.leap.fingers[2]" in msg and "'pinky'" in msg


def test_invalid_yaml_and_missing_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("types: [unclosed\n")
    with pytest.raises(TaxonomyDataError, match="not valid YAML"):
        load_taxonomy(p)
    with pytest.raises(TaxonomyDataError, match="cannot read the file"):
        load_taxonomy(tmp_path / "absent.yaml")


def test_edited_file_is_reloaded(tmp_path, raw):
    p = _write(tmp_path, raw, "kb.yaml")
    first = load_taxonomy(p)
    assert load_taxonomy(p) is first
    data = copy.deepcopy(raw)
    data["types"][0]["examples"] = ["a changed example"]
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    st = p.stat()
    os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns + 10_000_000))
    assert load_taxonomy(p).get(1).examples == ("a changed example",)
