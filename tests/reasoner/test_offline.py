"""The offline backend end to end: inputs, the chain, the reasoning table, resume, and what the answers rest on."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from omnidex_core.dataset import DatasetStore
from omnidex_core.errors import ReasonerError
from omnidex_core.reasoner import (AFFORDANCE_CLASSES, REASONING_TABLE, Reasoner, ReasonOptions, make_backend, reason_dataset)
from omnidex_core.reasoner.bench import bench_inputs, run_bench

from .conftest import write_dataset

SCHEMA = {"grasp_id": "string", "backend": "string", "model": "string", "agents": "string", "coarse": "string",
          "feix_id": "int64", "feix_name": "string", "contact_fingers": "list<item: string>",
          "contact_links": "list<item: string>", "palm_contact": "bool", "flexion": "list<item: double>",
          "affordance": "string", "part": "string", "human_like": "bool", "descriptions": "list<item: string>",
          "latency_s": "double", "error": "string"}


@pytest.fixture(scope="module")
def inputs(bench_rows):
    return bench_inputs(bench_rows)


def test_inputs_carry_h_o_c_and_nothing_intended(inputs, bench_rows):
    x = inputs[0]
    assert set(x.hand.flexion) == set(x.hand.fingers) and all(0 <= v <= 1 for v in x.hand.flexion.values())
    assert x.object.parts and all(p.affordance in AFFORDANCE_CLASSES for p in x.object.parts)
    assert x.contact.vote_part in {p.name for p in x.object.parts}
    text = x.model_dump_json()
    assert "intended" not in text and "feix" not in text


def test_reasoning_rows_answer_every_field(inputs, bench_rows):
    r = Reasoner(make_backend("offline"))
    for x, lab in zip(inputs, bench_rows):
        row = r.reason(x)
        assert row.error is None
        assert row.coarse in ("power", "intermediate", "precision") and row.feix_id is not None
        assert row.affordance in AFFORDANCE_CLASSES and row.part in {p.name for p in x.object.parts}
        assert len(row.flexion) == len(x.hand.fingers)
        assert len(row.descriptions) >= 3 and len(set(row.descriptions)) == len(row.descriptions)
        assert all(row.part in d for d in row.descriptions)
        assert all(row.feix_name in d for d in row.descriptions)
        assert set(row.contact_fingers) <= set(x.hand.fingers)


def test_accuracy_on_the_sample_and_ablations_cost_what_they_feed(bench_rows, inputs):
    names = ["multi + CoT + RAG", "  no contact info", "  no affordance info", "  no finger info", "multi agent"]
    rows = {r.name: r for r in run_bench("offline", rows=bench_rows, inputs=inputs, names=names)}
    full = rows["multi + CoT + RAG"]
    assert full.acc_contact.value >= 0.8 and full.acc_func.value >= 0.8 and full.acc_coarse.value >= 0.7
    assert rows["  no contact info"].acc_contact.value < full.acc_contact.value - 0.2
    assert rows["  no affordance info"].acc_func.value < full.acc_func.value - 0.2
    assert rows["  no finger info"].acc_fine.value < full.acc_fine.value
    assert rows["multi agent"].acc_fine.value < full.acc_fine.value  # no retrieval: names only
    assert 0 <= full.acc_fine.lo <= full.acc_fine.value <= full.acc_fine.hi <= 1


def test_reason_dataset_writes_the_table_and_resumes(small_dataset):
    first = reason_dataset(small_dataset, "offline", limit=3)
    assert first.units_done == 1 and first.grasps == 3
    store = DatasetStore.open(small_dataset)
    assert store.row_count(REASONING_TABLE) == 3
    second = reason_dataset(small_dataset, "offline")
    assert second.units_skipped == 1 and second.units_done == 2
    t = store.read(REASONING_TABLE)
    ids = t.column("grasp_id").to_pylist()
    assert sorted(ids) == sorted(store.read("grasps").column("grasp_id").to_pylist()) and len(set(ids)) == len(ids)
    schema = pq.read_schema(store.part_files(REASONING_TABLE)[0])
    assert {f.name: str(f.type).replace("element:", "item:") for f in schema} == SCHEMA
    assert t.column("error").null_count == t.num_rows
    run = json.loads((small_dataset / REASONING_TABLE / "_run.json").read_text())
    assert run["settings"]["backend"] == "offline" and "usage" in run
    with pytest.raises(ReasonerError, match="--table"):
        reason_dataset(small_dataset, "offline", options=ReasonOptions(cot=False))


def test_answers_do_not_depend_on_what_datagen_intended(tmp_path, bench_rows):
    rows = bench_rows[:6]
    a = write_dataset(tmp_path / "a", rows)
    b = write_dataset(tmp_path / "b", rows, intended=lambda r: dict(feix_id=1, coarse="power", intended_part="x",
                                                                      intended_fingers=["thumb"], feix_name="Large"))
    for root in (a.root, b.root):
        reason_dataset(root, "offline")
    ta, tb = (DatasetStore.open(r).to_pandas(REASONING_TABLE).sort_values("grasp_id") for r in (a.root, b.root))
    cols = ["coarse", "feix_id", "affordance", "part", "human_like"]
    assert ta[cols].values.tolist() == tb[cols].values.tolist()
    assert ta["descriptions"].map(list).tolist() == tb["descriptions"].map(list).tolist()


def test_empty_dataset_is_an_error(tmp_path):
    DatasetStore.create(tmp_path / "empty", seed=0)
    with pytest.raises(ReasonerError, match="no grasps"):
        reason_dataset(tmp_path / "empty", "offline")


def test_metrics_report_agreement_and_kls_from_the_reasoning(small_dataset, tmp_path, bench_rows):
    from omnidex_core.reasoner.metrics import reasoning_metrics

    assert reasoning_metrics(small_dataset) is None  # no reasoning yet
    reason_dataset(small_dataset, "offline")
    pred = DatasetStore.open(small_dataset).to_pandas(REASONING_TABLE).sort_values("grasp_id")
    # a dataset of the same states whose DataGen columns agree with the reasoning on known grasps only:
    # fingers on the first 6 of 9, palm contact on all but 2, the voted part on the first 4
    rows = bench_rows[:9]
    answers = {a["grasp_id"]: a for a in pred.to_dict("records")}

    def realised(r):
        i = rows.index(r)
        a = answers[f"{r['hand']}|{r['object']}|{i // 3:03d}/{i % 3}"]  # write_dataset's id of row i
        fingers = list(a["contact_fingers"]) if i < 6 else (["index"] if list(a["contact_fingers"]) == ["thumb"]
                                                           else ["thumb"])
        return dict(contact_fingers=fingers, palm_contact=bool(a["palm_contact"]) != (i in (2, 7)),
                    affordance_vote=a["part"] if i < 4 else "no_such_part")

    other = write_dataset(tmp_path / "known", rows, intended=realised).root
    reason_dataset(other, "offline")
    again = DatasetStore.open(other).to_pandas(REASONING_TABLE).sort_values("grasp_id")
    assert again["contact_fingers"].map(list).tolist() == pred["contact_fingers"].map(list).tolist()
    m = reasoning_metrics(other)
    assert m.grasps == 9 and m.answered == 9 and m.failed == 0
    assert m.fingers_agree == pytest.approx(6 / 9) and m.palm_agree == pytest.approx(7 / 9)
    assert m.part_agree == pytest.approx(4 / 9)
    assert m.kl_type is not None and 0 <= m.kl_type <= np.log(32) + 1e-9
    assert m.kl_affordance is not None and m.kl_affordance >= 0
    assert m.type_agree_intended is not None
