"""Job settings in omnidex.toml: the [generate] / [validate] / [ablate] tables give those commands' flags (a flag
on the command line wins; a bad key or value is one line naming the file, table and key), and
``omnidex generate --from-manifest`` reruns a dataset's recorded job."""

from __future__ import annotations

import json

import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app

runner = CliRunner()

JOB = """
[generate]
objects = ["mug_000"]
types = [2]
per_type = 1
batch = 1
steps = 2
sim = "none"
workers = 1
weight = { vote = 1, "pad.normal" = 30 }
"""


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def _params(path):
    return json.loads((path / "manifest.json").read_text())["params"]


def _grasps(path):
    return sorted(pq.read_table(path / "grasps").to_pylist(), key=lambda r: r["grasp_id"])


@pytest.fixture(scope="module")
def job(tmp_path_factory):
    """A config file with a [generate] table, and the dataset it made."""
    root = tmp_path_factory.mktemp("job")
    cfg = root / "omnidex.toml"
    cfg.write_text(JOB)
    r = run("--config", cfg, "generate", "--out", root / "a", "--json")
    assert r.exit_code == 0, r.output
    return cfg, root / "a"


def test_generate_takes_its_flags_from_the_table(job):
    _, ds = job
    p = _params(ds)
    assert p["objects"] == ["mug_000"] and p["types"] == [2] and p["per_type"] == 1 and p["sim"] is None
    assert p["optim"] == {"steps": 2, "weights": {"vote": 1.0}, "weights_by_opposition": {"pad": {"normal": 30.0}}}
    assert len(_grasps(ds)) == 1


def test_a_flag_wins_over_the_table(job, tmp_path):
    cfg, _ = job
    # type 1 fits no part of the mug: the error shows the flag's value, not the table's type 2
    r = run("--config", cfg, "generate", "--out", tmp_path / "b", "--types", "1")
    assert r.exit_code == 2 and "grasp type(s) 1" in r.stderr, r.output
    assert not (tmp_path / "b").exists()


def test_from_manifest_reruns_the_recorded_job(job, tmp_path):
    _, ds = job
    r = run("generate", "--out", tmp_path / "c", "--from-manifest", ds / "manifest.json", "--json")
    assert r.exit_code == 0, r.output
    assert _params(tmp_path / "c") == _params(ds)
    a, c = _grasps(ds), _grasps(tmp_path / "c")
    assert [g["grasp_qpos"] for g in a] == [g["grasp_qpos"] for g in c]  # the same job, the same grasps


@pytest.mark.parametrize("args, message", [
    (["--per-type", "3"], "drop --per-type"),
    ([], "expected a dataset's manifest.json"),
])
def test_from_manifest_errors(job, tmp_path, args, message):
    _, ds = job
    src = ds / "manifest.json"
    if not args:  # a file that is not a manifest
        src = tmp_path / "job.json"
        src.write_text("{}")
    r = run("generate", "--out", tmp_path / "d", "--from-manifest", src, *args)
    assert r.exit_code == 2 and message in r.stderr, r.output
    assert not (tmp_path / "d").exists()


@pytest.mark.parametrize("table, message", [
    ("[generate]\nper_typ = 2\n", "[generate] per_typ is not a flag of omnidex generate; keys: out, hand"),
    ("[generate]\nper_type = 0\n", "[generate] per_type = 0:"),
    ("[generate]\nobjects = 3.5\n", None),  # read as the flag's text: fails as an object name, not as a type
    ("[validate]\nworkers = 'many'\n", "[validate] workers = 'many':"),
    ("[ablate]\nmethod = 'omnidex'\n", "[ablate] method is not a flag of omnidex ablate"),
])
def test_bad_tables_are_one_line_errors(tmp_path, table, message):
    cfg = tmp_path / "omnidex.toml"
    cfg.write_text(table)
    command = table.split("]")[0][1:]
    args = {"generate": ["--out", tmp_path / "o"], "validate": [tmp_path], "ablate": ["--out", tmp_path / "o"]}
    r = run("--config", cfg, command, *args[command])
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith("error:") and len(r.stderr.strip().splitlines()) == 1, r.stderr
    if message:
        assert str(cfg) in r.stderr and message in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()


def test_validate_takes_its_flags_from_the_table(job, tmp_path):
    cfg = tmp_path / "omnidex.toml"
    cfg.write_text('[validate]\nsim = ["mujoco"]\nprotocol = ["fc"]\njson = true\n')
    _, ds = job
    r = run("--config", cfg, "validate", ds)
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["validated_grasps"] == 1 and "mujoco" in doc["protocols"]["fc"]["sims"]
