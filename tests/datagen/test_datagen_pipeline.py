"""Generation jobs: planning, determinism, an end-to-end run whose kept grasps hold in MuJoCo, resume after a
killed run, and the Ray executor on a local cluster."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.dataset import GRASPS_TABLE, DatasetStore, GraspRecord, validation_table
from omnidex_core.datagen.pipeline import run_generate
from omnidex_core.datagen.settings import GenerateConfig
from omnidex_core.datagen.units import plan_units, unit_seed
from omnidex_core.plugins import registry
from omnidex_core.sim import SimScene, get_protocol

runner = CliRunner()
OBJECT, TYPES = "box_000", [12, 27]  # Precision Disk and Quadpod on a small box
FAST = {"steps": 60}


def _cfg(**kw) -> GenerateConfig:
    base = dict(hand="leap", objects=[OBJECT], types=TYPES, per_type=2, batch=2, seed=3, optim=FAST)
    base.update(kw)
    return GenerateConfig(**base)


def test_units_cover_the_job_once_and_seeds_are_stable():
    units, skipped = plan_units(_cfg(per_type=5, batch=2), lambda o, t: "" if t == 12 else "nope")
    assert [u.key for u in units] == ["box_000|t12|b000", "box_000|t12|b001", "box_000|t12|b002"]
    assert [u.size for u in units] == [2, 2, 1] and skipped == [("box_000", 27, "nope")]
    assert unit_seed(3, units[0].key) == unit_seed(3, units[0].key) != unit_seed(4, units[0].key)


def test_planned_parts_spread_each_objects_grasps_evenly_and_deterministically():
    options = {1: ["handle"], 2: ["handle", "body"], 3: ["handle", "body"], 4: ["body", "rim"], 5: ["rim"]}
    cfg = _cfg(objects=["mug", "cup"], types=list(options), per_type=2, batch=2, balance_parts=True)
    units, _ = plan_units(cfg, lambda o, t: "", lambda o, t: options[t])
    for obj in ("mug", "cup"):
        planned = {u.feix_id: u.part for u in units if u.object == obj}
        assert all(planned[t] in options[t] for t in options)
        counts = {p: list(planned.values()).count(p) for p in ("handle", "body", "rim")}
        assert max(counts.values()) - min(counts.values()) <= 1, counts  # 5 units over 3 parts: 2/2/1
    assert plan_units(cfg, lambda o, t: "", lambda o, t: options[t])[0] == units  # same plan on a resume
    # per object: a resume that re-plans only the objects with unfinished units plans them the same
    cup_only, _ = plan_units(cfg.model_copy(update={"objects": ["cup"]}), lambda o, t: "", lambda o, t: options[t])
    assert cup_only == [u for u in units if u.object == "cup"]
    random_parts, _ = plan_units(_cfg(objects=["mug"], types=list(options), balance_parts=False),
                                 lambda o, t: "", lambda o, t: options[t])
    assert all(u.part is None for u in random_parts)


def test_planning_by_predicted_votes_gives_the_part_beside_the_body_to_the_types_that_realise_it():
    # types 1-2 wrap the handle and are predicted to vote mostly for the body; types 3-4 pinch it cleanly
    options = {1: ["handle", "body"], 2: ["handle", "body"], 3: ["handle", "body"], 4: ["handle", "body"]}
    wrap = {"handle": {"handle": 0.3, "body": 0.7}, "body": {"body": 1.0}}
    pinch = {"handle": {"handle": 1.0}, "body": {"body": 1.0}}

    def prior(obj, t, part):
        return (wrap if t <= 2 else pinch)[part]

    cfg = _cfg(objects=["mug"], types=list(options), per_type=8, batch=8, balance_parts=True)
    units, _ = plan_units(cfg, lambda o, t: "", lambda o, t: options[t], prior)
    # the greedy alone (types in id order) puts wrap 2 on the handle; the local search swaps it with a pinch
    assert {u.feix_id: u.part for u in units} == {1: "body", 2: "body", 3: "handle", 4: "handle"}
    assert plan_units(cfg, lambda o, t: "", lambda o, t: options[t], prior)[0] == units  # deterministic
    # without the prior (or with part_plan "count") every grasp counts for its part: two units each, any pair
    for counted in (plan_units(cfg, lambda o, t: "", lambda o, t: options[t])[0],
                    plan_units(cfg.model_copy(update={"part_plan": "count"}), lambda o, t: "",
                               lambda o, t: options[t], prior)[0]):
        assert sorted(u.part for u in counted) == ["body", "body", "handle", "handle"]
    # "votes" balances the predicted votes: when every type spills from the handle onto the body, all go to the
    # handle (expected votes 12.8 / 19.2) where "match" keeps two on each part (6.4 / 25.6)
    spill = {"handle": {"handle": 0.4, "body": 0.6}, "body": {"body": 1.0}}
    for mode, n_handle in (("votes", 4), ("match", 2)):
        plan, _ = plan_units(cfg.model_copy(update={"part_plan": mode}), lambda o, t: "", lambda o, t: options[t],
                             lambda o, t, p: spill[p])
        assert sum(u.part == "handle" for u in plan) == n_handle, mode
    # a part the sampler cannot start on is planned only when nothing else is left
    blocked, _ = plan_units(cfg, lambda o, t: "", lambda o, t: {**options, 1: ["handle"]}[t],
                            lambda o, t, p: None if p == "handle" else prior(o, t, p))
    assert {u.feix_id: u.part for u in blocked} == {1: "handle", 2: "body", 3: "body", 4: "body"}


def test_vote_prior_predicts_that_a_wrap_on_a_mug_handle_lands_on_the_body():
    from omnidex_core.datagen.planning import shares_from_rays, shares_from_votes, vote_prior
    from omnidex_core.objects.source import find_object
    from omnidex_core.taxonomy import get_grasp_type

    # 2 of 4 start poses vote for the body: 0.4 + 0.6 * 0.5 for the body, the rest as the other votes went
    assert shares_from_votes(["body", "handle", "", "spout"], "body") == pytest.approx(
        {"body": 0.7, "handle": 0.15, "spout": 0.15})
    assert shares_from_votes(["handle"] * 3, "handle") == {"handle": 1.0}
    # 1 of 3 ray hits on the handle (the miss does not count): 1 - 0.8 / 3 for the body
    assert shares_from_rays([[0, 0, -1, 1]], ["body", "handle"], "body") == pytest.approx(
        {"body": 1 - 0.8 / 3, "handle": 0.8 / 3})
    leap, mug = registry().shared("hands", "leap"), find_object("mug_000")
    wrap = vote_prior(leap, mug, get_grasp_type(3), "handle", seed=1, n=8)  # Medium Wrap
    pinch = vote_prior(leap, mug, get_grasp_type(23), "handle", seed=1, n=8)  # Adduction Grip: between two fingers
    body = vote_prior(leap, mug, get_grasp_type(7), "body", seed=1, n=8)  # Prismatic 3 Finger on the body
    assert sum(wrap.values()) == pytest.approx(1.0)
    assert wrap["handle"] < 0.5 < wrap["body"]
    assert pinch["handle"] > wrap["handle"] + 0.2 and body["body"] > 0.9


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    out = tmp_path_factory.mktemp("gen") / "ds"
    run = run_generate(out, _cfg())
    return out, run


def test_end_to_end_dataset_and_kept_grasps_hold(generated):
    out, run = generated
    store = DatasetStore.open(out)
    grasps = store.read(GRASPS_TABLE).to_pylist()
    assert run.grasps == len(grasps) > 0 and len({g["grasp_id"] for g in grasps}) == len(grasps)
    assert {g["feix_id"] for g in grasps} <= set(TYPES)
    val = store.read(validation_table("mujoco", "fc")).to_pydict()
    assert sorted(val["grasp_id"]) == sorted(g["grasp_id"] for g in grasps)
    kept = [GraspRecord.from_row(g) for g in grasps if dict(zip(val["grasp_id"], val["success"]))[g["grasp_id"]]]
    assert kept, "no grasp of the end-to-end run held"
    # Re-check every kept grasp in a fresh simulator from the stored states alone.
    hand = registry().create("hands", "leap")
    asset = registry().create("objects", "builtin").load(OBJECT)
    fc = get_protocol("fc")
    scene = SimScene(hand, OBJECT, asset.convex_pieces(), fc.physics)
    with registry().create("sims", "mujoco") as backend:
        backend.load(scene)
        for rec in kept:
            assert fc.run(backend, scene, rec.states()).success, rec.grasp_id
    for g in grasps:  # intended semantics are recorded for every grasp
        assert g["intended_fingers"] and g["intended_part"] and g["feix_name"]


def test_rerun_skips_finished_units(generated):
    out, run = generated
    again = run_generate(out, _cfg())
    assert again.units_done == 0 and again.units_skipped_existing == run.units_done
    assert "plan" in run.seconds and "plan" not in again.seconds  # nothing left to plan
    with pytest.raises(Exception, match="differs"):
        run_generate(out, _cfg(per_type=3))


def test_metrics_by_type_splits_the_dataset(generated):
    out, run = generated
    whole = runner.invoke(app, ["metrics", str(out), "--json"])
    res = runner.invoke(app, ["metrics", str(out), "--by", "type", "--json"])
    assert whole.exit_code == 0 and res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    total = json.loads(whole.stdout)["metrics"]
    groups = doc["breakdown"]["groups"]
    assert doc["breakdown"]["by"] == "type" and len(groups) == len(TYPES)
    assert sum(g["n_grasps"] for g in groups) == run.grasps
    # the groups' success rates, weighted by their grasps, are the dataset's
    assert sum(g["success_rate"] * g["n_validated"] for g in groups) / sum(g["n_validated"] for g in groups) == \
        pytest.approx(total["success_rate"])
    text = runner.invoke(app, ["metrics", str(out), "--by", "opposition"])
    assert text.exit_code == 0 and "By opposition" in text.stdout
    bad = runner.invoke(app, ["metrics", str(out), "--by", "finger"])
    assert bad.exit_code == 2 and "--by 'finger'" in bad.stderr and "opposition" in bad.stderr


def test_metrics_of_some_objects_or_types_only(generated):
    out, _ = generated
    by_type = json.loads(runner.invoke(app, ["metrics", str(out), "--by", "type", "--json"]).stdout)
    groups = {g["group"].split()[0]: g for g in by_type["breakdown"]["groups"]}
    res = runner.invoke(app, ["metrics", str(out), "--types", "12", "--json"])
    assert res.exit_code == 0, res.output
    only = json.loads(res.stdout)["metrics"]
    assert only["n_grasps"] == groups["12"]["n_grasps"] > 0
    assert only["success_rate"] == pytest.approx(groups["12"]["success_rate"])
    assert only["fingers_match_rate"] == pytest.approx(groups["12"]["fingers_match_rate"])
    same = runner.invoke(app, ["metrics", str(out), "--objects", OBJECT, "--json"])
    assert json.loads(same.stdout)["metrics"] == by_type["metrics"]  # every grasp is of that object
    bad = runner.invoke(app, ["metrics", str(out), "--objects", "mug_000"])
    assert bad.exit_code == 2 and "no grasps of object mug_000" in bad.stderr and OBJECT in bad.stderr
    absent = runner.invoke(app, ["metrics", str(out), "--types", "9"])  # feasible for LEAP, not in this job
    assert absent.exit_code == 2 and "grasp type 9" in absent.stderr and "12, 27" in absent.stderr


def test_metrics_of_the_grasps_planned_on_some_parts_only(generated):
    out, run = generated
    by_part = json.loads(runner.invoke(app, ["metrics", str(out), "--by", "part", "--json"]).stdout)
    groups = {g["group"]: g for g in by_part["breakdown"]["groups"]}
    assert len(groups) == 2, groups  # the box's body and lid both planned
    for name, group in groups.items():
        part = name.split("/", 1)[1]
        for arg in (name, part):  # object/part, or the part name of every object
            res = runner.invoke(app, ["metrics", str(out), "--parts", arg, "--json"])
            assert res.exit_code == 0, res.output
            only = json.loads(res.stdout)["metrics"]
            assert only["n_grasps"] == group["n_grasps"] > 0
            assert only["success_rate"] == pytest.approx(group["success_rate"])
            assert only["affordance_match_rate"] == pytest.approx(group["affordance_match_rate"])
    both = json.loads(runner.invoke(app, ["metrics", str(out), "--parts", ",".join(groups), "--json"]).stdout)
    assert both["metrics"]["n_grasps"] == run.grasps
    by_type = json.loads(runner.invoke(app, ["metrics", str(out), "--types", "27", "--json"]).stdout)["metrics"]
    mixed = json.loads(runner.invoke(app, ["metrics", str(out), "--parts", "body,lid", "--types", "27",
                                          "--json"]).stdout)["metrics"]
    assert mixed["n_grasps"] == by_type["n_grasps"] < run.grasps  # both filters apply
    bad = runner.invoke(app, ["metrics", str(out), "--parts", "handle"])
    assert bad.exit_code == 2 and "intended part handle" in bad.stderr and f"{OBJECT}/lid" in bad.stderr


def test_resume_of_a_dataset_whose_manifest_predates_a_job_field(generated, tmp_path):
    # a dataset written before GenerateConfig.states existed (no such key in its manifest) resumes at the default
    import shutil

    out, run = generated
    old = tmp_path / "old"
    shutil.copytree(out, old)
    manifest = old / "manifest.json"
    m = json.loads(manifest.read_text())
    del m["params"]["states"]
    manifest.write_text(json.dumps(m))
    again = run_generate(old, _cfg())
    assert again.units_done == 0 and again.units_skipped_existing == run.units_done
    with pytest.raises(Exception, match="params differs in states"):
        run_generate(old, _cfg(states={"squeeze_force": 4.0}))


def test_resume_after_killed_run_loses_and_duplicates_nothing(tmp_path):
    out = tmp_path / "ds"
    cfg = _cfg(per_type=6, batch=1, sim=None)
    script = textwrap.dedent(f"""
        from omnidex_core.datagen.pipeline import run_generate
        from omnidex_core.datagen.settings import GenerateConfig
        run_generate({str(out)!r}, GenerateConfig.model_validate_json({cfg.model_dump_json()!r}))
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            if (out / "manifest.json").is_file() and len(DatasetStore.open(out).completed_units(GRASPS_TABLE)) >= 2:
                break
            time.sleep(0.2)
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    store = DatasetStore.open(out)
    done_before = store.completed_units(GRASPS_TABLE)
    planned = store.planned_units(GRASPS_TABLE)
    assert 2 <= len(done_before) < len(planned), "the run was not interrupted mid-job"
    run = run_generate(out, cfg)
    assert run.units_done == len(planned) - len(done_before)
    rows = store.read(GRASPS_TABLE).to_pydict()
    assert len(rows["grasp_id"]) == len(set(rows["grasp_id"]))
    assert store.info()["tables"][GRASPS_TABLE]["complete"] is True
    # Resumed units are the same grasps an uninterrupted run makes (per-unit seeds).
    clean = tmp_path / "clean"
    run_generate(clean, cfg)
    a = {g: q for g, q in zip(rows["grasp_id"], rows["grasp_qpos"])}
    b = DatasetStore.open(clean).read(GRASPS_TABLE).to_pydict()
    for g, q in zip(b["grasp_id"], b["grasp_qpos"]):
        assert np.allclose(a[g], q, atol=1e-6), g


def test_units_of_a_type_optimised_together_are_the_grasps_of_one_at_a_time(tmp_path):
    cfg = _cfg(objects=[OBJECT, "bottle_000"], sim=None)
    grouped = run_generate(tmp_path / "grouped", cfg, group=4)
    single = run_generate(tmp_path / "single", cfg, group=1)
    assert grouped.units_done == single.units_done == 4 and grouped.grasps == single.grasps == 8
    a = DatasetStore.open(tmp_path / "grouped").read(GRASPS_TABLE).to_pydict()
    b = DatasetStore.open(tmp_path / "single").read(GRASPS_TABLE).to_pydict()
    assert sorted(a["grasp_id"]) == sorted(b["grasp_id"])
    for name in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos", "affordance_vote"):
        qa = dict(zip(a["grasp_id"], a[name]))
        assert all(qa[g] == q for g, q in zip(b["grasp_id"], b[name])), name
    with pytest.raises(ValueError, match="group"):
        run_generate(tmp_path / "bad", cfg, group=0)


def test_ray_executor_matches_local(tmp_path):
    ray = pytest.importorskip("ray")
    cfg = _cfg(types=[12], sim=None)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        run_generate(tmp_path / "ray", cfg, executor="ray")
    finally:
        ray.shutdown()
    run_generate(tmp_path / "local", cfg)
    a = DatasetStore.open(tmp_path / "ray").read(GRASPS_TABLE).to_pydict()
    b = DatasetStore.open(tmp_path / "local").read(GRASPS_TABLE).to_pydict()
    assert sorted(a["grasp_id"]) == sorted(b["grasp_id"])
    qa = dict(zip(a["grasp_id"], a["grasp_qpos"]))
    for g, q in zip(b["grasp_id"], b["grasp_qpos"]):
        assert np.allclose(qa[g], q, atol=1e-6)


def test_generate_cli_and_metrics(tmp_path, monkeypatch):
    monkeypatch.delenv("OMNIDEX_CONFIG", raising=False)
    out = tmp_path / "cli"
    res = runner.invoke(app, ["generate", "--hand", "leap", "--objects", OBJECT, "--types", "9", "--per-type", "2",
                              "--batch", "2", "--out", str(out), "--workers", "1", "--sim", "none", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["grasps"] == 2 and data["units_done"] == 1
    m = runner.invoke(app, ["metrics", str(out), "--json"])
    assert m.exit_code == 0, m.output
    metrics = json.loads(m.stdout)["metrics"]
    assert metrics["n_grasps"] == 2 and metrics["fingers_match_rate"] is not None
    # a second run of the job's other type, pooled with the first: measured as one dataset of both
    from omnidex_core.datagen.metrics import metrics_for_dataset

    other = tmp_path / "cli2"
    assert runner.invoke(app, ["generate", "--hand", "leap", "--objects", OBJECT, "--types", "12", "--per-type", "2",
                               "--batch", "2", "--out", str(other), "--workers", "1", "--sim", "none", "--steps",
                               "20"]).exit_code == 0
    pooled = metrics_for_dataset([out, other])
    assert pooled.n_grasps == 4 and pooled.n_objects == 1
    assert pooled.fingers_match_rate == pytest.approx(
        (2 * metrics["fingers_match_rate"] + 2 * metrics_for_dataset(other).fingers_match_rate) / 4)
    bad = runner.invoke(app, ["generate", "--hand", "leap", "--objects", OBJECT, "--types", "6", "--out",
                              str(tmp_path / "x")])
    assert bad.exit_code == 2 and "Prismatic 4 Finger" in bad.stderr and "not feasible" in bad.stderr


def test_job_states_are_checked_when_the_job_is_made():
    assert _cfg(states={"squeeze_force_by_opposition": {"pad": 4.0}}).states["squeeze_force_by_opposition"]
    with pytest.raises(ValueError, match="squeeze_forse"):
        _cfg(states={"squeeze_forse": 4.0})
    with pytest.raises(ValueError, match="squeeze_force_by_opposition"):
        _cfg(states={"squeeze_force_by_opposition": {"pad": -4.0}})


def test_generate_cli_energy_weights_reach_the_job_and_bad_ones_are_named(tmp_path, monkeypatch):
    monkeypatch.delenv("OMNIDEX_CONFIG", raising=False)
    out = tmp_path / "w"
    res = runner.invoke(app, ["generate", "--hand", "leap", "--objects", OBJECT, "--types", "9", "--per-type", "1",
                              "--batch", "1", "--out", str(out), "--workers", "1", "--sim", "none", "--steps", "5",
                              "--weight", "vote=1", "--weight", "resist=2.5", "--weight", "pad.normal=30",
                              "--optim", "vote_start=0.5", "--optim", "vote_local=128", "--contacts", "clear_keep=0.5",
                              "--initial", "spread=2", "--part-plan", "votes", "--states", "pad.squeeze_force=4",
                              "--states", "squeeze_force=6", "--object-sdf", "collision", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["grasps"] == 1  # sampled, optimised and finished on the collision geometry
    params = DatasetStore.open(out).manifest.params
    assert params["object_sdf"] == "collision"
    assert params["sampler"] == {"contacts": {"clear_keep": 0.5}, "initial": {"spread": 2.0}}
    assert params["part_plan"] == "votes"
    assert params["states"] == {"squeeze_force": 6.0, "squeeze_force_by_opposition": {"pad": 4.0}}
    assert params["optim"] == {"steps": 5, "weights": {"vote": 1.0, "resist": 2.5}, "vote_start": 0.5,
                               "vote_local": 128, "weights_by_opposition": {"pad": {"normal": 30.0}}}
    assert isinstance(params["optim"]["vote_local"], int)
    for opt, arg, words in (("--weight", "votes=1", ["unknown energy term", "'votes'", "vote"]),
                            ("--weight", "vote", ["NAME=VALUE"]), ("--weight", "vote=x", ["not a number"]),
                            ("--weight", "vote=-1", ["--weight: vote: must be >= 0"]),
                            ("--weight", "tip.normal=1", ["unknown opposition", "'tip'", "palm, pad, side"]),
                            ("--weight", "side.nrm=1", ["side", "unknown energy term", "'nrm'"]),
                            ("--optim", "weights=1", ["unknown optimiser setting", "vote_start"]),
                            ("--optim", "vote_start=2", ["--optim: vote_start: must be >= 0 and <= 1 (got 2.0)"]),
                            ("--optim", "steps=2.5", ["--optim", "steps"]),
                            ("--contacts", "clear=1", ["unknown AC-Sampler setting", "clear_keep"]),
                            ("--contacts", "clear_keep=0", ["--contacts: clear_keep: must be > 0 and <= 1 (got 0.0)"]),
                            ("--initial", "spred=3", ["unknown Tax-DFCSampler setting", "spread"]),
                            ("--initial", "batch=3", ["unknown Tax-DFCSampler setting"]),
                            ("--initial", "spread=0.5", ["--initial: spread: must be >= 1"]),
                            ("--part-plan", "best", ["--part-plan", "'best'", "match"]),
                            ("--object-sdf", "hull", ["--object-sdf", "'hull'", "collision"]),
                            ("--states", "squeeze=1", ["unknown pregrasp / squeeze setting", "squeeze_force"]),
                            ("--states", "pad.backoff=0.01", ["per opposition", "pad.squeeze_force"]),
                            ("--states", "tip.squeeze_force=1", ["per opposition", "palm, pad, side"]),
                            ("--states", "side.squeeze_force=-1", ["--states", "negative"])):
        bad = runner.invoke(app, ["generate", "--hand", "leap", "--objects", OBJECT, "--types", "9", "--out",
                                  str(tmp_path / "bad"), opt, arg])
        assert bad.exit_code == 2, bad.output
        assert all(w in bad.stderr for w in words), bad.stderr


def test_ablate_cli_gives_energy_weights_to_the_omnidex_row_only(tmp_path, monkeypatch):
    monkeypatch.delenv("OMNIDEX_CONFIG", raising=False)
    out = tmp_path / "abl"
    res = runner.invoke(app, ["ablate", "--hand", "leap", "--objects", OBJECT, "--types", "9", "--per-type", "1",
                              "--batch", "1", "--steps", "3", "--workers", "1", "--weight", "vote=1", "--json"] +
                        ["--out", str(out)])
    assert res.exit_code == 0, res.output
    rows = json.loads(res.stdout)["rows"]
    assert set(rows) == {"dexgraspnet", "dexgraspnet+tax_dfc", "dexgraspnet+ac", "omnidex"}
    assert DatasetStore.open(out / "omnidex").manifest.params["optim"] == {"steps": 3, "weights": {"vote": 1.0}}
    for method in ("dexgraspnet", "dexgraspnet_tax_dfc", "dexgraspnet_ac"):
        assert DatasetStore.open(out / method).manifest.params["optim"] == {"steps": 3}


def test_settled_run_stores_semantics_of_the_stored_states(tmp_path):
    """With the physics settle on, each stored grasp (settled or kept as optimised) carries the realised
    semantics of its own stored grasp state."""
    import torch

    from omnidex_core.datagen.semantics import realised_semantics

    out = tmp_path / "ds"
    run = run_generate(out, _cfg(types=[12], settle=True))
    grasps = DatasetStore.open(out).read(GRASPS_TABLE).to_pylist()
    assert run.grasps == len(grasps) == 2 and run.seconds.get("settle", 0) > 0
    run_generate(tmp_path / "plain", _cfg(types=[12]))
    plain = {g["grasp_id"]: g for g in DatasetStore.open(tmp_path / "plain").read(GRASPS_TABLE).to_pylist()}
    settled = [g for g in grasps if not np.allclose(g["grasp_qpos"], plain[g["grasp_id"]]["grasp_qpos"])]
    assert settled, "no grasp of the run was stored settled"
    hand = registry().create("hands", "leap")
    asset = registry().create("objects", "builtin").load(OBJECT)
    qpos = torch.tensor([g["grasp_qpos"] for g in grasps], dtype=hand.dtype)
    sem = realised_semantics(hand, asset, qpos)
    assert [sorted(f) for f in sem.contact_fingers] == [g["contact_fingers"] for g in grasps]
    assert sem.affordance_vote == [g["affordance_vote"] for g in grasps]


def test_benchmarks_comma_lists_give_the_clis_optimiser_settings():
    from omnidex_core.cli.datagen_cmd import GenerateError, optim_from_text

    assert optim_from_text(None, "vote=0, resist=10", "vote_start=0.5") == \
        {"vote_start": 0.5, "weights": {"vote": 0.0, "resist": 10.0}}
    assert optim_from_text(5, "", "") == {"steps": 5}
    with pytest.raises(GenerateError, match="--optim"):
        optim_from_text(None, "", "vote_start=2")


def test_synthesis_device_gets_its_own_hand_and_the_simulators_keep_the_cpu_one():
    from omnidex_core.datagen.worker import _hand_on

    shared = registry().shared("hands", "leap")
    assert _hand_on("leap", "cpu") is shared
    moved = _hand_on("leap", "meta")  # a device every torch build has
    assert moved is not shared and moved is _hand_on("leap", "meta")
    assert moved.device.type == "meta" and shared.device.type == "cpu"


@pytest.mark.skipif(__import__("torch").cuda.is_available(), reason="this machine has a CUDA device")
def test_generate_on_cuda_without_a_device_is_refused(tmp_path, monkeypatch):
    monkeypatch.delenv("OMNIDEX_CONFIG", raising=False)
    res = runner.invoke(app, ["--set", "device=cuda", "generate", "--hand", "leap", "--objects", OBJECT, "--types",
                              "9", "--per-type", "1", "--out", str(tmp_path / "ds"), "--sim", "none"])
    assert res.exit_code == 2 and "no CUDA device" in res.stderr and "'device'" in res.stderr
    assert not (tmp_path / "ds").exists()


@pytest.mark.skipif(not __import__("torch").cuda.is_available(), reason="no CUDA device")
def test_a_job_on_cuda_gives_the_cpu_jobs_units_with_valid_grasps(tmp_path, generated):
    cpu_out, _ = generated
    out = tmp_path / "cuda"
    run = run_generate(out, _cfg(), device="cuda")
    cuda_rows = DatasetStore.open(out).read(GRASPS_TABLE).to_pylist()
    cpu_rows = DatasetStore.open(cpu_out).read(GRASPS_TABLE).to_pylist()
    assert run.grasps == len(cuda_rows) == len(cpu_rows) and run.failed_units == 0
    key = lambda g: g["grasp_id"]  # noqa: E731
    for a, b in zip(sorted(cuda_rows, key=key), sorted(cpu_rows, key=key)):  # the same plan, other rounding
        assert (a["grasp_id"], a["intended_part"], a["intended_fingers"]) == (b["grasp_id"], b["intended_part"],
                                                                           b["intended_fingers"])
        assert np.isfinite(a["grasp_qpos"]).all() and np.isfinite(a["squeeze_qpos"]).all()
        assert a["max_penetration_m"] < 0.01
    val = DatasetStore.open(out).read(validation_table("mujoco", "fc")).to_pydict()
    assert sorted(val["grasp_id"]) == sorted(map(key, cuda_rows))
