"""Dataset store: append-only atomic parts, crash safety, resume by unit keys, manifest checks."""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import subprocess
import sys
import textwrap

import pyarrow as pa
import pytest

from omnidex_core.dataset import DatasetStore
from omnidex_core.errors import DatasetError

SCHEMA = pa.schema([("grasp_id", pa.string()), ("energy", pa.float64())])


def _rows(unit, n):
    return [{"grasp_id": f"{unit}/{i}", "energy": float(i)} for i in range(n)]


def test_write_read_and_info(tmp_path):
    store = DatasetStore.create(tmp_path / "ds", seed=3, stack={"hand": "leap"}, params={"per_type": 2})
    store.set_plan("grasps", ["mug|1", "mug|2", "pan|1"])
    store.write_unit("grasps", "mug|1", _rows("mug|1", 2))
    store.write_unit("grasps", "mug|2", [], schema=SCHEMA)  # a unit that produced nothing is still complete
    table = store.read("grasps")
    assert table.num_rows == 2 and table.column_names == ["grasp_id", "energy"]
    assert store.to_pandas("grasps")["grasp_id"].tolist() == ["mug|1/0", "mug|1/1"]
    info = DatasetStore.open(tmp_path / "ds").info()
    g = info["tables"]["grasps"]
    assert info["schema_version"] == 1 and info["seed"] == 3 and "pyarrow" in info["versions"]
    assert (g["rows"], g["units_complete"], g["units_planned"], g["complete"]) == (2, 2, 3, False)
    assert g["units"]["pending"] == ["pan|1"]


def test_units_are_written_once(tmp_path):
    store = DatasetStore.create(tmp_path)
    store.write_unit("grasps", "u", _rows("u", 1))
    with pytest.raises(DatasetError, match="already exists"):
        store.write_unit("grasps", "u", _rows("u", 1))
    assert store.read("grasps").num_rows == 1


def test_unit_keys_round_trip_through_file_names(tmp_path):
    store = DatasetStore.create(tmp_path)
    keys = ["mug_000|feix=17|batch=0", "a/b c", "ü"]
    for k in keys:
        store.write_unit("grasps", k, _rows(k, 1))
    assert store.completed_units("grasps") == set(keys)


def test_crash_mid_write_leaves_readable_dataset_without_partial_rows(tmp_path):
    root = tmp_path / "ds"
    store = DatasetStore.create(root)
    store.write_unit("grasps", "done", _rows("done", 3))
    # A writer process that dies (no cleanup, like SIGKILL) after half of a part file reached the disk.
    script = textwrap.dedent(f"""
        import os, pyarrow.parquet as pq
        from omnidex_core.dataset import DatasetStore
        real = pq.write_table
        def dying_write(table, where, **kw):
            real(table, where, **kw)
            size = os.path.getsize(where)
            with open(where, "r+b") as fh:
                fh.truncate(size // 2)
            os._exit(9)
        pq.write_table = dying_write
        store = DatasetStore.open({str(root)!r})
        store.write_unit("grasps", "crashed", [{{"grasp_id": "x", "energy": 1.0}}] * 100)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 9, proc.stderr
    store = DatasetStore.open(root)
    assert len(store.temp_files()) == 1  # the half-written file exists, hidden
    assert store.completed_units("grasps") == {"done"}
    assert store.read("grasps").num_rows == 3
    assert store.info()["temp_files"] == 1
    # Resume: the crashed unit is not complete, so it is written now, once.
    todo = [k for k in ["done", "crashed"] if k not in store.completed_units("grasps")]
    assert todo == ["crashed"]
    store.write_unit("grasps", "crashed", _rows("crashed", 4))
    assert store.read("grasps").num_rows == 7


def test_resume_refuses_different_job(tmp_path):
    DatasetStore.create(tmp_path, seed=1, params={"per_type": 4})
    assert DatasetStore.create(tmp_path, seed=1, params={"per_type": 4}).manifest.seed == 1
    with pytest.raises(DatasetError, match="params differs"):
        DatasetStore.create(tmp_path, seed=1, params={"per_type": 5})
    with pytest.raises(DatasetError, match="seed differs"):
        DatasetStore.create(tmp_path, seed=2, params={"per_type": 4})


def test_resume_of_a_dataset_written_before_a_parameter_existed(tmp_path):
    # an earlier version stored no "states"; leaving it at its default resumes, setting it does not
    DatasetStore.create(tmp_path, seed=1, params={"per_type": 4})
    defaults = {"states": {}, "per_type": 8}
    DatasetStore.create(tmp_path, seed=1, params={"per_type": 4, "states": {}}, param_defaults=defaults)
    with pytest.raises(DatasetError, match=r"params differs in states .*use a new output directory"):
        DatasetStore.create(tmp_path, seed=1, params={"per_type": 4, "states": {"squeeze_force": 4}},
                            param_defaults=defaults)
    with pytest.raises(DatasetError, match="params differs in per_type"):  # a stored value is never replaced
        DatasetStore.create(tmp_path, seed=1, params={"per_type": 8, "states": {}}, param_defaults=defaults)
    # without defaults a missing parameter is a difference, as before
    with pytest.raises(DatasetError, match="params differs in states"):
        DatasetStore.create(tmp_path, seed=1, params={"per_type": 4, "states": {}})


def test_open_errors_name_the_problem(tmp_path):
    with pytest.raises(DatasetError, match="is not an OmniDex dataset"):
        DatasetStore.open(tmp_path)
    (tmp_path / "manifest.json").write_text(json.dumps({"schema_version": 99}))
    with pytest.raises(DatasetError, match="schema_version 99 is not supported"):
        DatasetStore.open(tmp_path)
    with pytest.raises(DatasetError, match="invalid table name"):
        DatasetStore(tmp_path, None).table_dir("../escape")


def _race_writer(root, barrier, results):
    store = DatasetStore.open(root)
    barrier.wait()
    try:
        store.write_unit("grasps", "same", _rows(f"pid{os.getpid()}", 2))
        results.put("won")
    except DatasetError:
        results.put("lost")


def test_two_writers_of_one_unit_never_duplicate(tmp_path):
    DatasetStore.create(tmp_path)
    ctx = mp.get_context("spawn")
    barrier, results = ctx.Barrier(2), ctx.Queue()
    procs = [ctx.Process(target=_race_writer, args=(str(tmp_path), barrier, results)) for _ in range(2)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    outcome = sorted(results.get(timeout=5) for _ in procs)
    assert outcome == ["lost", "won"]
    assert DatasetStore.open(tmp_path).read("grasps").num_rows == 2
