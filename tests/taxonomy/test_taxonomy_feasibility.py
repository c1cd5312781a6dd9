"""Per-hand feasibility and virtual-finger mapping (LEAP: no little finger; DLR-HIT II: five fingers)."""

from __future__ import annotations

import copy
import types

import pytest
import yaml

from omnidex_core.hookspecs import hookimpl
from omnidex_core.taxonomy import (DEFAULT_PATH, FINGERS, PALM, UnknownHandFingersError, assess_types,
                                   feasible_types, hand_finger_names, infeasible_types, load_taxonomy,
                                   parse_taxonomy)

LEAP = ["thumb", "index", "middle", "ring"]
DLR = ["thumb", "index", "middle", "ring", "little"]


@pytest.fixture(scope="module")
def kb():
    return load_taxonomy()


def test_kb_hand_profiles_match_the_hand_annotations(kb):
    assert list(kb.hand("leap").fingers) == LEAP
    assert list(kb.hand("dlr_hit2").fingers) == DLR


def test_leap_never_maps_a_virtual_finger_to_a_little_finger(kb):
    fts = feasible_types(LEAP, "leap", kb=kb)
    assert fts, "LEAP must be able to do most types"
    for ft in fts:
        m = ft.mapping
        used = set(m.vf1) | set(m.vf2) | set(m.vf3) | set(m.contact_fingers)
        assert "little" not in used, ft.type.name
        assert used - {PALM} <= set(LEAP)
        assert m.vf2, ft.type.name
        assert set(m.vf1) == set(ft.type.vf1)          # VF1 is never remapped


def test_leap_infeasible_set_and_reasons(kb):
    bad = infeasible_types(LEAP, "leap", kb=kb)
    assert [v.type.id for v in bad] == [6]
    assert "Prismatic 3 Finger" in bad[0].reason and bad[0].source == "override"
    # the explicit override agrees with the generic rule (which knows nothing about 'leap')
    generic = infeasible_types(LEAP, kb=kb)
    assert [v.type.id for v in generic] == [6] and generic[0].source == "generic"
    assert "differs only by digit count" in generic[0].reason


def test_leap_collapses_four_finger_vf2_onto_index_middle_ring(kb):
    by_id = {ft.type.id: ft for ft in feasible_types(LEAP, "leap", kb=kb)}
    for tid in (1, 2, 3, 10, 11, 12, 13, 15, 19, 22, 30):
        assert by_id[tid].mapping.vf2 == ("index", "middle", "ring"), tid
        assert by_id[tid].note == "VF2 index+middle+ring+little mapped to index+middle+ring"
    assert by_id[17].mapping.vf2 == ("middle", "ring") and by_id[17].mapping.vf3 == ("index",)
    assert by_id[18].mapping.vf2 == ("index", "middle", "ring") and by_id[18].note is None  # little optional
    assert by_id[7].mapping.vf2 == ("index", "middle", "ring") and by_id[7].note is None
    assert by_id[1].mapping.contact_fingers == ("thumb", "index", "middle", "ring")


def test_dlr_hit2_can_do_every_type_with_the_human_mapping(kb):
    verdicts = assess_types(DLR, "dlr_hit2", kb=kb)
    assert len(verdicts) == 33 and all(v.feasible for v in verdicts)
    for v in verdicts:
        t, m = v.type, v.mapping
        assert (m.vf1, m.vf2, m.vf3) == (t.vf1, t.vf2, t.vf3)
        assert m.contact_fingers == t.contact_digits
    assert not kb.hand("dlr_hit2").infeasible


def test_finger_order_and_case_do_not_matter(kb):
    a = [(ft.type.id, ft.mapping) for ft in feasible_types(["Ring", "THUMB", "middle", "index"], kb=kb)]
    b = [(ft.type.id, ft.mapping) for ft in feasible_types(LEAP, kb=kb)]
    assert a == b


def test_bad_finger_names(kb):
    with pytest.raises(UnknownHandFingersError, match="pinky"):
        assess_types(["thumb", "pinky"], kb=kb)
    with pytest.raises(UnknownHandFingersError, match="duplicate"):
        assess_types(["thumb", "index", "index"], kb=kb)


def test_thumbless_hand_keeps_only_palm_and_finger_types(kb):
    ok = {ft.type.id for ft in feasible_types(["index", "middle", "ring", "little"], kb=kb)}
    for tid in ok:
        t = kb.get(tid)
        assert "thumb" not in t.required_digits
    assert 15 in ok and 23 in ok          # Fixed Hook, Adduction Grip need no thumb
    assert 9 not in ok and 1 not in ok    # pinch needs VF1 thumb; Large Diameter's wrap uses the thumb


def test_three_finger_hand_generic_rule(kb):
    bad = {v.type.id: v.reason for v in infeasible_types(["thumb", "index", "middle"], kb=kb)}
    assert set(bad) == {6, 7, 17, 21, 26, 27}
    assert "Prismatic 2 Finger (8)" in bad[7] and "Tripod (14)" in bad[27]
    assert "cannot be formed" in bad[21]


def test_explicit_mapping_override(kb):
    raw = yaml.safe_load(DEFAULT_PATH.read_text())
    data = copy.deepcopy(raw)
    data["hands"]["threefinger"] = {"fingers": ["thumb", "index", "middle"],
                                    "mappings": {21: {"vf2": ["middle"]}}, "infeasible": {14: "too small"}}
    kb2 = parse_taxonomy(data)
    v = {x.type.id: x for x in assess_types(["thumb", "index", "middle"], "threefinger", kb=kb2)}
    assert v[21].feasible and v[21].mapping.vf2 == ("middle",) and v[21].source == "override"
    assert not v[14].feasible and v[14].reason == "too small"


def test_hand_fingers_fall_back_to_the_kb_without_a_hand_plugin(make_registry, kb):
    make_registry()  # no hand plugins at all
    hf = hand_finger_names("leap", kb)
    assert hf.fingers == tuple(LEAP) and hf.source == "knowledge_base"
    with pytest.raises(UnknownHandFingersError, match="dlr_hit2, leap"):
        hand_finger_names("shadow", kb)


def test_hand_fingers_come_from_the_plugin_when_it_says_them(make_registry, kb):
    class Hand:
        finger_names = ["thumb", "index", "middle"]

    class Opaque:  # a hand model that does not expose finger names in our vocabulary
        fingers = {"ff": 1, "th": 2}

    ns = types.SimpleNamespace()
    ns.register_hands = hookimpl(lambda register: (register("tri", Hand), register("leap", Opaque)))
    make_registry(ns)
    assert hand_finger_names("tri", kb).fingers == ("thumb", "index", "middle")
    assert hand_finger_names("tri", kb).source == "plugin"
    assert hand_finger_names("leap", kb).source == "knowledge_base"
    assert set(FINGERS) >= set(hand_finger_names("leap", kb).fingers)


@pytest.mark.parametrize("hand", ["leap", "dlr_hit2"])
def test_kb_profiles_agree_with_installed_hand_plugins(hand, kb):
    from omnidex_core.plugins import discover

    reg = discover()
    if not reg.has("hands", hand) or not reg.get("hands", hand).available:
        pytest.skip(f"hand plugin {hand!r} not installed")
    from omnidex_core.taxonomy.hand_fingers import _fingers_of

    try:
        model = reg.create("hands", hand)
    except Exception as exc:  # the plugin is another area's; only compare when it builds
        pytest.skip(f"hand plugin {hand!r} does not build here: {exc}")
    fingers = _fingers_of(model)
    if fingers is None:
        pytest.skip(f"hand plugin {hand!r} does not expose finger names")
    assert fingers == tuple(kb.hand(hand).fingers)
