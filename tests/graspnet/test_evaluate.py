"""omnidex graspnet eval on the tiny checkpoint: every method's row, both denominators, the finger buckets; the
shipped checkpoint loads for its hand."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.graspnet import default_checkpoint
from omnidex_core.graspnet.evaluate import METHODS, pick_rows, summarise

from graspnet_scenes import one_line_error, run_cli


def test_summarise_both_denominators():
    trials = [{"success": True, "fc": True, "gt": False, "fa": True, "penetration_mm": 1.0, "n_fingers": 2},
              {"success": False, "fc": True, "gt": True, "fa": False, "penetration_mm": 3.0, "n_fingers": 2},
              {"success": True, "fc": False, "gt": None, "fa": True, "penetration_mm": 2.0, "n_fingers": 5}]
    s = summarise(trials)
    assert s["gsr"] == 2 / 3 and s["acc_fc"] == 2 / 3 and s["acc_fc_success"] == 0.5
    assert s["acc_gt"] == 0.5 and s["acc_gt_success"] == 0.0  # None (no label) is left out
    assert s["penetration_mm"] == 2.0
    assert s["gsr_by_fingers"] == {"2": {"trials": 2, "gsr": 0.5}, "4+": {"trials": 1, "gsr": 1.0}}
    lo, hi = s["gsr_ci95"]  # Wilson 95 % interval: three trials say little
    assert lo < 0.25 and hi > 0.9 and lo < s["gsr"] < hi


def test_wilson_interval():
    from omnidex_core.stats import wilson

    assert wilson(0, 0) == (0.0, 0.0)
    lo, hi = wilson(132, 240)  # 0.55 of 240 trials: about +- 0.06
    assert abs(lo - 0.487) < 2e-3 and abs(hi - 0.612) < 2e-3
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0


def test_eval_cli(tiny_checkpoint, tiny_data):
    res = CliRunner().invoke(app, ["graspnet", "eval", str(tiny_checkpoint), "--data", str(tiny_data), "--rows",
                                   "1", "--n", "2", "--refine", "2", "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    assert doc["objects"] == ["cup_000"] and set(doc["methods"]) == set(METHODS)
    assert doc["candidates"] == 4  # the default: 4 x 2 refined per method, the critic's best 2 kept
    for m in ("graspnet", "no_text", "retrieval"):
        s = doc["methods"][m]
        assert s["trials"] == 2 and 0 <= s["gsr"] <= 1 and "acc_fc_success" in s and s["diversity"] is not None
    # the DataGen row reads the source dataset: all 6 planned cup grasps, 5 of them held
    assert doc["methods"]["datagen"]["trials"] == 6 and abs(doc["methods"]["datagen"]["gsr"] - 5 / 6) < 1e-9


def test_eval_refuses_training_objects(tiny_checkpoint, tiny_data):
    res = CliRunner().invoke(app, ["graspnet", "eval", str(tiny_checkpoint), "--data", str(tiny_data),
                                   "--objects", "mug_000"])
    assert res.exit_code == 2 and "trained on" in res.output and "cup_000" in res.output
    one_line_error(res, "trained on", "cup_000")  # the progress bar does not stay above the error


def test_skip_rows_are_the_rows_an_evaluation_leaves_out(tiny_checkpoint, tiny_data):
    evaluated, tuning = pick_rows(100, 60, seed=1), pick_rows(100, 40, seed=1, skip_rows=60)
    assert len(evaluated) == 60 and len(tuning) == 40 and not set(evaluated) & set(tuning)
    assert sorted([*evaluated, *tuning]) == list(range(100))
    assert list(pick_rows(10, 40, seed=0)) == list(range(10))  # more rows asked than there are: all of them
    assert list(pick_rows(100, 60, seed=1)) != list(pick_rows(100, 60, seed=2))
    one_line_error(run_cli("graspnet", "eval", tiny_checkpoint, "--data", tiny_data, "--skip-rows", 999),
                   "--skip-rows 999", "rows")


def test_shipped_leap_checkpoint():
    from omnidex_core.graspnet.train import load_checkpoint

    ck = default_checkpoint("leap")
    assert ck.is_file() and ck.stat().st_size <= 30e6
    model, codec, info = load_checkpoint(ck, hand="leap")
    assert codec.dim == 60 and info["epochs"] >= 1
    assert not set(info["objects"]["train"]) & set(info["objects"]["test"])  # held-out objects stay held out
    # built from >= 10,000 validated grasps on >= 20 objects (train + validation rows; the test objects apart)
    assert info["rows"]["train"] + info["rows"]["val"] >= 10000 and len(info["objects"]["train"]) >= 20


def test_instructed_fingers():
    from omnidex_core.graspnet.infer import instructed_fingers

    F = ("index", "middle", "ring", "thumb")
    assert instructed_fingers("pinch the mug's handle with thumb and index finger", F) == ("index", "thumb")
    assert instructed_fingers("Four fingers and the palm wrap the body", F) == F
    assert instructed_fingers("two fingers pinch the cap", F) == ()  # which two is not said
    assert instructed_fingers("hold the bottle", F) == ()
