"""The packaged knowledge base: all 33 Feix types, faithful to the reference table, lookups, cards."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from omnidex_core.errors import OmniDexError
from omnidex_core.taxonomy import (FINGERS, N_TYPES, PALM, UnknownGraspTypeError, get_grasp_type, load_taxonomy,
                                   parse_digit_range, type_to_json)

REFERENCE = json.loads((Path(__file__).with_name("feix_reference.json")).read_text())
REF_ROWS = {r["id"]: r for r in REFERENCE["grasps"]}
#: Where the KB departs from the reference's primary value, on purpose (docs/taxonomy.md, "Decisions").
DEVIATIONS = {(18, "vf2"), (23, "vf2")}


@pytest.fixture(scope="module")
def kb():
    return load_taxonomy()


def test_all_33_types_load_in_id_order(kb):
    assert len(kb) == N_TYPES == 33
    assert kb.ids == list(range(1, 34))
    assert [t.name for t in kb] == [REF_ROWS[i]["name"] for i in range(1, 34)]


@pytest.mark.parametrize("tid", range(1, 34))
def test_axes_match_the_reference_row(kb, tid):
    ref, t = REF_ROWS[tid], kb.get(tid)
    expected = {
        "coarse": ref["coarse_type"], "opposition": ref["opposition"], "thumb": ref["thumb"],
        "vf1": parse_digit_range(ref["vf1"]), "vf2": parse_digit_range(ref["vf2"]),
        "vf3": parse_digit_range(ref["vf3"]) if "vf3" in ref else (),
    }
    got = {"coarse": t.coarse, "opposition": t.opposition, "thumb": t.thumb, "vf1": t.vf1, "vf2": t.vf2,
           "vf3": t.vf3}
    for field, value in expected.items():
        if (tid, field) in DEVIATIONS:
            assert got[field] != value
            assert t.decision is not None and t.decision.field == field
        else:
            assert got[field] == value, f"type {tid} {field}"
    if "vf3" in ref:
        assert t.vf3_optional == ref["vf3"].startswith("(")


def test_every_disputed_or_deviating_row_documents_a_decision(kb):
    disputed = {r["id"] for r in REFERENCE["grasps"] if r["disputed"]}
    assert disputed == {18, 20, 25}
    decided = {t.id for t in kb if t.decision is not None}
    assert decided == disputed | {tid for tid, _ in DEVIATIONS}
    assert kb.get(18).vf2 == ("index", "middle", "ring") and kb.get(18).optional_digits == ("little",)
    assert kb.get(20).vf2 == ("middle",) and "index" in kb.get(20).contacts
    assert kb.get(25).thumb == "abducted"
    assert kb.get(23).vf1 == ("index",) and kb.get(23).vf2 == ("middle",) and "thumb" not in kb.get(23).contacts


def test_generation_attributes_are_consistent_with_the_opposition(kb):
    for t in kb:
        if t.opposition == "palm":
            assert t.vf1 == (PALM,) and t.palm_contact and t.pose.pregrasp == "power_pregrasp", t.name
            assert t.force_axis == "palm_normal"
        elif t.opposition == "pad":
            assert t.vf1 == ("thumb",) and not t.palm_contact, t.name
            assert t.pose.pregrasp in ("pad_pregrasp", "open") and t.force_axis == "thumb_to_fingers"
        else:
            assert t.pose.pregrasp in ("side_pregrasp", "open") and t.force_axis == "radial_ulnar", t.name
            # a side opposition touches somebody's side
            assert any("side" in c.regions for c in t.contacts.values()), t.name
        assert set(t.required_digits) <= set(t.contact_digits) <= set(FINGERS)
        assert t.object_size_mm.min < t.object_size_mm.max


def test_discrimination_facts_generation_relies_on(kb):
    large, medium, small = kb.get("large diameter"), kb.get("medium wrap"), kb.get("small diameter")
    assert small.object_size_mm.max < large.object_size_mm.min           # disjoint by size
    assert small.object_size_mm.min < medium.object_size_mm.min < large.object_size_mm.min
    assert (large.pose.flexion, small.pose.flexion) == ("medium", "strong")
    assert [len(kb.get(i).vf2) for i in (6, 7, 8)] == [4, 3, 2]          # Prismatic 4/3/2 by digit count
    assert (kb.get("tripod").vf2, kb.get("quadpod").vf2) == (("index", "middle"), ("index", "middle", "ring"))
    lat, lat3 = kb.get("lateral"), kb.get("lateral tripod")
    assert (lat.vf2, lat.thumb, lat3.vf2, lat3.thumb) == (("index",), "adducted", ("middle",), "abducted")
    assert kb.get("tip pinch").contacts["index"].regions == ("tip",)
    assert kb.get("palmar pinch").contacts["index"].regions == ("pad",)
    assert kb.get("fixed hook").pose.thumb_placement == "idle" and "thumb" not in kb.get("fixed hook").contacts
    assert kb.get("index finger extension").pose.flexion_of("index") == "extended"
    # every look-alike pair that differs only by digit count really has a different VF2 size
    for t in kb:
        for la in t.look_alikes:
            if la.by == ("digit_count",):
                assert len(t.vf2) != len(kb.get(la.id).vf2), (t.id, la.id)


@pytest.mark.parametrize("key", [7, "7", " 7 ", "Prismatic 3 Finger", "prismatic 3 finger", "PRISMATIC_3_FINGER",
                                 "prismatic-3-finger", "Prismatic3Finger", "7_Prismatic_3_Finger",
                                 "three finger prismatic"])
def test_lookup_by_id_name_alias_is_tolerant(kb, key):
    assert kb.get(key).id == 7


def test_alias_lookup(kb):
    assert kb.get("key pinch").name == "Lateral"
    assert get_grasp_type("pen grip").id == 20


@pytest.mark.parametrize("key", [0, 34, "34", "foo", "8_Prismatic_3_Finger", True, 7.0])
def test_unknown_type_raises_with_the_choices(kb, key):
    with pytest.raises(UnknownGraspTypeError) as ei:
        kb.get(key)
    assert isinstance(ei.value, OmniDexError) and isinstance(ei.value, KeyError)
    msg = str(ei.value)
    assert "1 Large Diameter" in msg and "33 Inferior Pincer" in msg


def test_resolve_lists(kb):
    assert len(kb.resolve("all")) == 33
    assert [t.id for t in kb.resolve("14, tripod,27")] == [14, 27]
    with pytest.raises(UnknownGraspTypeError):
        kb.resolve("1,nope")


def test_cards_are_compact_complete_and_distinct(kb):
    cards = kb.cards()
    assert len(set(cards)) == 33
    for t, card in zip(kb, cards):
        assert card.startswith(f"Grasp type {t.id}: {t.name}")
        for word in (t.coarse, t.opposition, f"thumb {t.thumb}", t.examples[0]):
            assert word in card
        for la in t.look_alikes:
            assert kb.get(la.id).name in card
        assert len(card) < 2500
    assert "palm touches" in kb.card(1) and "palm does not touch" in kb.card(9)


def test_json_view_has_feix_notation(kb):
    d = type_to_json(kb.get(5))
    assert d["feix"] == {"vf1": "palm", "vf2": "2-5", "vf3": "(1)"}
    assert d["contact_digits"] == ["thumb", "index", "middle", "ring", "little"]
    assert json.dumps(d)  # serialisable


def test_load_is_cached(kb):
    assert load_taxonomy() is kb
