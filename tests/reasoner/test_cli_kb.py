"""The knowledge base, the written definitions, the errors, and the `omnidex reason` CLI."""

from __future__ import annotations

import json
import pickle

import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.errors import BackendError, ReasonerError, ResponseInvalidError
from omnidex_core.reasoner import PART_LABEL_AFFORDANCE, AFFORDANCE_CLASSES
from omnidex_core.reasoner.definitions import GraspState, apply_definitions, type_definitions
from omnidex_core.reasoner.kb import knowledge_base

LEAP = ("index", "middle", "ring", "thumb")


def test_kb_has_a_document_per_feasible_type_and_rules(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNIDEX_CACHE", str(tmp_path))
    kb = knowledge_base("leap", LEAP)
    types = [d for d in kb.documents if d.kind == "type"]
    assert len(types) == 32 and 6 not in {d.feix_ids[0] for d in types}  # Prismatic 4 Finger: no little finger
    assert any(d.doc_id == "rule:1-2" for d in kb.documents)  # Large vs Small Diameter
    assert "Definition of 1 Large Diameter" in kb.type_document(1).text
    emb = kb.embeddings
    assert emb.shape == (len(kb.documents), 384)
    assert list((tmp_path / "reasoner").glob("kb-*.npy"))  # cached on disk
    hits = kb.retrieve(kb.type_document(24).text, k=3, kinds=("type",))
    assert hits[0][0].doc_id == "type:24"


def _state(**kw):
    base = dict(palm=True, digits={"thumb", "index", "middle", "ring"},
                roles={f: {"proximal", "middle", "distal"} for f in ("index", "middle", "ring")} | {"thumb": {"distal"}},
                thumb_abducted=True, flexion={f: 0.8 for f in LEAP}, part_size_mm=[20.0, 22.0, 120.0],
                aperture_mm=40.0)
    base.update(kw)
    return GraspState(**base)


def test_definitions_tell_look_alikes_apart():
    defs = type_definitions("leap", LEAP)
    assert apply_definitions(_state(), defs).feix_name == "Small Diameter"
    wide = _state(flexion={f: 0.5 for f in LEAP}, part_size_mm=[80.0, 80.0, 200.0])
    assert apply_definitions(wide, defs).feix_name == "Large Diameter"
    pinch = _state(palm=False, digits={"thumb", "index"}, roles={"thumb": {"distal"}, "index": {"distal"}},
                   flexion={f: 0.3 for f in LEAP}, aperture_mm=20.0, part_size_mm=[10.0, 30.0, 40.0])
    lab = apply_definitions(pinch, defs)
    assert lab.feix_name == "Palmar Pinch" and lab.coarse == "precision" and lab.human_like and not lab.violated


def test_affordance_table_uses_the_sixteen_classes():
    assert len(AFFORDANCE_CLASSES) == 16 and set(PART_LABEL_AFFORDANCE.values()) <= set(AFFORDANCE_CLASSES)


@pytest.mark.parametrize("cls", [ReasonerError, BackendError, ResponseInvalidError])
def test_errors_survive_pickling(cls):
    e = pickle.loads(pickle.dumps(cls("--model: backend 'x' needs a model name")))
    assert type(e) is cls and str(e) == "--model: backend 'x' needs a model name"


runner = CliRunner()


def test_cli_reason_writes_and_reports(small_dataset):
    res = runner.invoke(app, ["reason", str(small_dataset), "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["grasps"] == 9 and doc["failed"] == 0
    res = runner.invoke(app, ["reason", str(small_dataset), "--json"])  # a rerun has nothing left to do
    assert json.loads(res.stdout)["units_done"] == 0
    gid = json.loads((small_dataset / "grasps" / "_plan.json").read_text())["units"][0] if \
        (small_dataset / "grasps" / "_plan.json").exists() else None
    from omnidex_core.dataset import DatasetStore

    gid = DatasetStore.open(small_dataset).read("grasps").column("grasp_id")[0].as_py()
    res = runner.invoke(app, ["reason", "show", str(small_dataset), "--grasp", gid, "--json"])
    assert res.exit_code == 0, res.output
    show = json.loads(res.stdout)
    assert show["answer"]["grasp_id"] == gid and show["chain"]["retrieved"] and show["chain"]["taxonomy"]["reasoning"]


@pytest.mark.parametrize("args, needle", [
    (["reason", "{ds}", "--agents", "three"], "--agents"),
    (["reason", "{missing}"], "not an OmniDex dataset"),
    (["reason", "{ds}", "--backend", "nope"], "unknown reasoning backend 'nope'"),
    (["reason", "show", "{ds}", "--grasp", "no/such"], "--grasp"),
    (["reason", "bench", "--set", "{missing}"], "--set"),
    (["reason", "bench", "--split", "train"], "--split"),
    (["reason", "bench", "--errors", "shape"], "--errors"),
])
def test_cli_bad_input_is_one_line_and_exit_2(small_dataset, tmp_path, args, needle):
    args = [a.format(ds=small_dataset, missing=tmp_path / "missing") for a in args]
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    err = res.stderr.strip()
    assert err.startswith("error:") and needle in err and len(err.splitlines()) == 1
    assert not (small_dataset / "reasoning").exists()


def test_classify_state_and_label_grasp_for_graspnet(bench_rows):
    from omnidex_core.objects.source import find_object
    from omnidex_core.plugins import registry
    from omnidex_core.reasoner import classify_state, label_grasp
    from omnidex_core.sim import GraspStates, HandPose

    r = next(r for r in bench_rows if r["hand"] == "leap" and r["palm_contact"])
    hand, asset = registry().create("hands", "leap"), find_object(r["object"])
    lab = classify_state(hand, asset, r["realised_qpos"])
    assert lab.coarse in ("power", "intermediate", "precision") and 1 <= lab.feix_id <= 33
    pose = HandPose.from_qpos(r["realised_qpos"])
    real = label_grasp(hand, asset, GraspStates(pose, pose, pose))
    assert set(real.contact_fingers) & set(r["contact_fingers"])  # closing from the realised state holds it again
    assert real.label.coarse in ("power", "intermediate", "precision") and len(real.qpos) == 7 + hand.n_dof


def test_bench_split_is_by_object_fixed_and_covers_both_hands_and_classes():
    from omnidex_core.reasoner.bench import SPLITS, load_bench, select_split, split_of

    rows = load_bench()
    halves = {s: select_split(rows, s) for s in SPLITS}
    assert sum(len(h) for h in halves.values()) == len(rows) == len(select_split(rows, "all"))
    objects = {s: {r["object"] for r in h} for s, h in halves.items()}
    assert not objects["dev"] & objects["test"]  # no object's grasps on both sides
    for h in halves.values():
        assert {r["hand"] for r in h} == {"leap", "dlr_hit2"}
        assert {r["coarse"] for r in h} == {"power", "intermediate", "precision"}
    # fixed by the name alone (SHA-256), not by the set's content or order
    import hashlib

    for o in {r["object"] for r in rows}:  # the documented rule: dev when the name's first SHA-256 byte is even
        assert split_of(o) == ("dev" if hashlib.sha256(o.encode()).digest()[0] % 2 == 0 else "test"), o
    assert {split_of(o) for o in ("bottle_000", "box_000")} == {"test", "dev"}


def test_cli_bench_reports_the_split_and_both_halves(tmp_path):
    from omnidex_core.reasoner.bench import load_bench, split_of

    rows = load_bench()
    pick = [r for r in rows if r["object"] == "box_000"][:3] + [r for r in rows if r["object"] == "bottle_000"][:3]
    sub = tmp_path / "set.jsonl"
    sub.write_text("".join(json.dumps(r) + "\n" for r in pick))
    res = runner.invoke(app, ["reason", "bench", "--set", str(sub), "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    row = doc["rows"][0]
    assert doc["split"] == "all" and doc["grasps"] == 6 and set(row["by_split"]) == {"dev", "test"}
    assert {k: v["acc_fine"]["n"] for k, v in row["by_split"].items()} == {"dev": 3, "test": 3}
    res = runner.invoke(app, ["reason", "bench", "--set", str(sub), "--split", split_of("box_000"), "--json"])
    doc = json.loads(res.stdout)
    assert doc["grasps"] == 3 and doc["rows"][0]["acc_fine"]["n"] == 3 and list(doc["rows"][0]["by_split"]) == \
        [split_of("box_000")]


def test_cli_bench_errors_lists_the_wrong_grasps_with_what_decided(tmp_path):
    from omnidex_core.reasoner.bench import load_bench

    rows = [r for r in load_bench() if r["object"] == "box_000"][:4]
    flip = {"power": "precision", "precision": "intermediate", "intermediate": "power"}
    rows[1] = {**rows[1], "coarse": flip[rows[1]["coarse"]]}  # a label the chain cannot match
    sub = tmp_path / "set.jsonl"
    sub.write_text("".join(json.dumps(r) + "\n" for r in rows))
    res = runner.invoke(app, ["reason", "bench", "--set", str(sub), "--errors", "coarse", "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    wrong = {w["id"]: w for w in doc["errors"]}
    assert doc["field"] == "coarse" and rows[1]["id"] in wrong and all(w["label"] != w["answer"] for w in wrong.values())
    w = wrong[rows[1]["id"]]
    assert w["label"] == rows[1]["coarse"] and w["labeller"]["links"] == rows[1]["contact_links"]
    assert set(w["inputs"]["links"]) <= set(w["inputs"]["distance_mm"]) and w["reasoning"]
