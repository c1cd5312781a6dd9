"""Corrupt or missing parts are found: each part's size and sha256 are recorded when it is written; readers name a
bad part; a resume and ``omnidex dataset check`` set it aside and write it again; a damaged plan or manifest is
one error naming the file; reading a complete dataset writes nothing (a read-only file system is fine)."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from urllib.parse import unquote

import pyarrow as pa
import pytest
from typer.testing import CliRunner

from omnidex_core.cli.main import app
from omnidex_core.dataset import DatasetStore
from omnidex_core.errors import DatasetError

runner = CliRunner()
SCHEMA = pa.schema([("unit", pa.string()), ("x", pa.float64())])


def _store(tmp_path: Path) -> DatasetStore:
    store = DatasetStore.create(tmp_path / "ds", seed=1, params={"job": "test"})
    for key in ("a", "b"):
        store.write_unit("grasps", key, [{"unit": key, "x": 1.0}], schema=SCHEMA)
        store.write_unit("validation.sim.fc", key, [{"unit": key, "x": 2.0}], schema=SCHEMA)
    store.set_plan("grasps", ["a", "b"])
    return store


def test_each_part_records_its_size_and_sha256(tmp_path):
    store = _store(tmp_path)
    part = store.unit_path("grasps", "a")
    rec = store.recorded_sum(part)
    assert rec["size"] == part.stat().st_size and len(rec["sha256"]) == 64
    assert store.check() == []
    assert [p.name for p in store.part_files("grasps")] == ["a.parquet", "b.parquet"]  # sums are not parts
    assert store.read("grasps").num_rows == 2


def test_a_truncated_part_is_named_by_every_reader(tmp_path):
    store = _store(tmp_path)
    part = store.unit_path("grasps", "a")
    part.write_bytes(part.read_bytes()[:100])
    for read in (lambda: store.read("grasps"), lambda: store.read_unit("grasps", "a"),
                 lambda: store.row_count("grasps"), store.info):
        with pytest.raises(DatasetError, match=rf"{part}: corrupt part: 100 bytes, \d+ were written"):
            read()


def test_an_overwritten_part_of_the_same_size_is_found_by_its_hash(tmp_path):
    store = _store(tmp_path)
    part = store.unit_path("grasps", "b")
    data = bytearray(part.read_bytes())
    data[len(data) // 2] ^= 0xFF
    part.write_bytes(bytes(data))
    (bad,) = store.check()
    assert (bad.table, bad.key, bad.path) == ("grasps", "b", part) and "sha256" in bad.reason
    with pytest.raises(DatasetError, match=rf"{part}: corrupt part: its sha256 differs"):
        store.read("grasps")  # readers compare the hash too: a flipped value is not read as data


def _age(store: DatasetStore, seconds: float = 3600.0) -> None:
    """Give every part an mtime ``seconds`` ago (a dataset written earlier)."""
    ns = time.time_ns() - int(seconds * 1e9)
    for t in store.tables():
        for p in store.part_files(t):
            os.utime(p, ns=(ns, ns))


def _count_hashes(monkeypatch) -> list[str]:
    import omnidex_core.dataset.store as store_module

    calls: list[str] = []
    real = store_module._file_sum
    monkeypatch.setattr(store_module, "_file_sum", lambda path: (calls.append(Path(path).name), real(path))[1])
    return calls


def test_one_process_hashes_each_unchanged_part_once(tmp_path, monkeypatch):
    store = _store(tmp_path)
    _age(store)
    calls = _count_hashes(monkeypatch)
    assert store.check() == []  # what omnidex validate does: check it all, read each unit, read every table
    for key in ("a", "b"):
        store.read_unit("grasps", key)
    again = DatasetStore.open(store.root)  # another reader in the same process
    assert again.read("grasps").num_rows == 2 and again.read("validation.sim.fc").num_rows == 2
    assert again.row_count("grasps") == 2 and again.check() == []
    assert sorted(calls) == ["a.parquet", "a.parquet", "b.parquet", "b.parquet"]  # 4 parts, each hashed once


def test_a_part_rewritten_after_it_was_hashed_is_found(tmp_path, monkeypatch):
    store = _store(tmp_path)
    _age(store)
    assert store.check() == []
    part = store.unit_path("grasps", "b")
    old = part.stat()
    data = bytearray(part.read_bytes())
    data[len(data) // 2] ^= 0xFF
    part.write_bytes(bytes(data))  # same size, new mtime
    (bad,) = store.check()
    assert bad.path == part and "sha256" in bad.reason
    with pytest.raises(DatasetError, match=rf"{part}: corrupt part: its sha256 differs"):
        DatasetStore.open(store.root).read("grasps")
    # the same rewrite with the old mtime put back (cp -p, rsync -t): its ctime still differs
    other = store.unit_path("grasps", "a")
    before = other.stat()
    time.sleep(0.05)  # past the ctime tick of the _age() above (a kernel's clock tick is at most 10 ms)
    data = bytearray(other.read_bytes())
    data[len(data) // 2] ^= 0xFF
    other.write_bytes(bytes(data))
    os.utime(other, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert other.stat().st_mtime_ns == before.st_mtime_ns and other.stat().st_size == old.st_size
    assert {b.path for b in store.check()} == {part, other}


def test_a_part_without_a_sum_is_parsed_once_and_a_rewrite_is_found(tmp_path, monkeypatch):
    import omnidex_core.dataset.store as store_module

    store = _store(tmp_path)  # written before sums existed
    for t in store.tables():
        for p in (store.table_dir(t) / "_sums").iterdir():
            p.unlink()
    _age(store)
    parsed = []
    real = store_module.pq.read_table
    monkeypatch.setattr(store_module.pq, "read_table",
                        lambda path, **kw: (kw or parsed.append(Path(path).name), real(path, **kw))[1])
    assert store.check() == [] and store.check() == []
    assert DatasetStore.open(store.root).read("grasps").num_rows == 2
    assert sorted(parsed) == ["a.parquet", "a.parquet", "b.parquet", "b.parquet"]  # the check's parse, once each
    part = store.unit_path("grasps", "a")
    part.write_bytes(b"x" * part.stat().st_size)
    (bad,) = store.check()
    assert bad.path == part and "not a readable Parquet file" in bad.reason


def test_a_fresh_part_rewritten_in_the_same_moment_is_found(tmp_path):
    store = _store(tmp_path)  # just written: its mtime may not change on a rewrite within the same tick
    assert store.check() == []
    part = store.unit_path("grasps", "a")
    st = part.stat()
    data = bytearray(part.read_bytes())
    data[len(data) // 2] ^= 0xFF
    part.write_bytes(bytes(data))
    os.utime(part, ns=(st.st_atime_ns, st.st_mtime_ns))
    (bad,) = store.check()
    assert bad.path == part and "sha256" in bad.reason


def test_a_part_without_a_recorded_sum_is_read_through(tmp_path):
    store = _store(tmp_path)  # e.g. written before sums existed, or a crash between the part and its sum
    for p in (store.table_dir("grasps") / "_sums").iterdir():
        p.unlink()
    assert store.check() == [] and store.recorded_sum(store.unit_path("grasps", "a")) is None
    DatasetStore.create(store.root, seed=1, params={"job": "test"})  # a resume records the missing sums
    assert store.recorded_sum(store.unit_path("grasps", "a"))["size"] == store.unit_path("grasps", "a").stat().st_size
    for p in (store.table_dir("grasps") / "_sums").iterdir():
        p.unlink()
    store.unit_path("grasps", "a").write_bytes(b"PAR1 not really")
    (bad,) = store.check()
    assert bad.key == "a" and "not a readable Parquet file" in bad.reason


def test_repair_sets_aside_a_base_part_with_its_derived_rows_and_a_derived_part_alone(tmp_path):
    store = _store(tmp_path)
    base = store.unit_path("grasps", "a")
    base.write_bytes(b"garbage")
    derived = store.unit_path("validation.sim.fc", "b")
    derived.write_bytes(b"garbage")
    moved = store.repair()
    assert set(moved) == {base, store.unit_path("validation.sim.fc", "a"), derived}
    assert store.completed_units("grasps") == {"b"} and store.completed_units("validation.sim.fc") == set()
    assert len(store.set_aside_files()) == 3 and store.info()["corrupt_set_aside"] == 3
    store.write_unit("grasps", "a", [{"unit": "a", "x": 1.0}], schema=SCHEMA)  # the unit can be written again
    assert store.check() == [] and store.read("grasps").num_rows == 2


def test_a_resume_repairs_and_an_intact_dataset_is_left_alone(tmp_path):
    store = _store(tmp_path)
    before = {p: p.stat().st_mtime_ns for p in store.root.rglob("*")}
    DatasetStore.create(store.root, seed=1, params={"job": "test"})
    assert {p: p.stat().st_mtime_ns for p in store.root.rglob("*")} == before
    store.unit_path("grasps", "b").write_bytes(b"x")
    again = DatasetStore.create(store.root, seed=1, params={"job": "test"})
    assert again.completed_units("grasps") == {"a"}


def test_a_damaged_plan_is_named_and_replaced_by_the_next_job(tmp_path):
    store = _store(tmp_path)
    plan = store.table_dir("grasps") / "_plan.json"
    plan.write_text('{"units": ["a", "b"')
    with pytest.raises(DatasetError, match=rf"{plan}: damaged plan"):
        store.planned_units("grasps")
    store.set_plan("grasps", ["a", "b"])
    assert store.planned_units("grasps") == ["a", "b"]


def test_an_unchanged_plan_is_not_written_again(tmp_path):
    store = _store(tmp_path)
    plan = store.table_dir("grasps") / "_plan.json"
    mtime = plan.stat().st_mtime_ns
    store.set_plan("grasps", ["b", "a"])
    assert plan.stat().st_mtime_ns == mtime
    store.set_plan("grasps", ["c"])
    assert store.planned_units("grasps") == ["a", "b", "c"]


@pytest.mark.parametrize("text, message", [
    ("[1, 2]", "a manifest is a JSON object, this file holds a list"),
    ('{"schema_version": 1', "not valid JSON"),
    (b"\xff\xfe{}", "not valid JSON"),
])
def test_a_damaged_manifest_is_one_error_naming_it(tmp_path, text, message):
    store = _store(tmp_path)
    path = store.root / "manifest.json"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(DatasetError, match=message):
        DatasetStore.open(store.root)


def test_reading_a_complete_dataset_on_a_read_only_folder_writes_nothing(tmp_path):
    store = _store(tmp_path)
    paths = sorted(store.root.rglob("*"), reverse=True)
    for p in paths:
        p.chmod(p.stat().st_mode & ~0o222)
    store.root.chmod(0o555)
    try:
        before = {p: p.stat().st_mtime_ns for p in paths}
        ro = DatasetStore.open(store.root)
        ro.set_plan("grasps", ["a", "b"])  # what a resume or validation of a complete dataset does
        DatasetStore.create(store.root, seed=1, params={"job": "test"})
        assert ro.info()["tables"]["grasps"]["complete"] is True and ro.read("grasps").num_rows == 2
        assert {p: p.stat().st_mtime_ns for p in paths} == before
    finally:
        for p in [store.root, *paths]:
            p.chmod(p.stat().st_mode | 0o200)


def test_dataset_check_regenerates_a_corrupt_and_a_missing_part_byte_for_byte(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["generate", "--out", "ds", "--objects", "mug_000", "--types", "2,3", "--per-type", "1",
                            "--batch", "1", "--steps", "2", "--sim", "none", "--workers", "1", "--json"])
    assert r.exit_code == 0, r.output
    store = DatasetStore.open(tmp_path / "ds")
    parts = store.part_files("grasps")
    assert len(parts) == 2
    original = {p.name: p.read_bytes() for p in parts}
    parts[0].write_bytes(original[parts[0].name][:50])
    parts[1].unlink()
    r = runner.invoke(app, ["dataset", "check", "ds", "--dry-run", "--json"])
    report = json.loads(r.stdout)
    assert r.exit_code == 1 and [c["path"] for c in report["corrupt"]] == [str(Path("ds") / "grasps" / parts[0].name)]
    assert report["missing"] == {"grasps": [unquote(parts[1].stem)]}
    r = runner.invoke(app, ["dataset", "check", "ds", "--workers", "1", "--json"])
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["regenerated"]["units"] == 2 and report["after"] == {"corrupt": 0, "missing": {}}
    assert {p.name: p.read_bytes() for p in store.part_files("grasps")} == original
    r = runner.invoke(app, ["dataset", "check", "ds"])
    assert r.exit_code == 0 and "every part is as written" in r.stdout


def test_files_and_folders_written_are_readable_by_others(tmp_path, monkeypatch):
    from omnidex_core.objects.paths import atomic_write_bytes
    from omnidex_core.objects.source import find_object
    from omnidex_core.objects.store import save_object

    old = os.umask(0o022)
    try:
        atomic_write_bytes(tmp_path / "r.png", b"png")
        folder = save_object(find_object("mug_000"), tmp_path / "objects" / "mug_000")
    finally:
        os.umask(old)
    assert (tmp_path / "r.png").stat().st_mode & 0o777 == 0o644
    assert folder.stat().st_mode & 0o777 == 0o755
    assert all(p.stat().st_mode & 0o777 == 0o644 for p in folder.iterdir())


def test_validate_summarises_a_complete_read_only_dataset_and_writes_nothing(tmp_path, monkeypatch, as_nobody):
    import shutil
    import tempfile

    work = Path(tempfile.mkdtemp(prefix="omnidex-ro-"))
    work.chmod(0o755)
    monkeypatch.chdir(work)
    try:
        r = runner.invoke(app, ["generate", "--out", "ds", "--objects", "mug_000", "--types", "2", "--per-type", "1",
                                "--batch", "1", "--steps", "2", "--sim", "mujoco", "--workers", "1", "--json"])
        assert r.exit_code == 0, r.output
        # once with write access: the modules it loads are then loaded (this machine's Python may live where
        # nobody cannot read); it has nothing to write either
        assert runner.invoke(app, ["validate", "ds", "--sim", "mujoco"]).exit_code == 0
        paths = sorted((work / "ds").rglob("*"), reverse=True)
        for p in [*paths, work / "ds"]:
            p.chmod(p.stat().st_mode & ~0o222)
        before = {p: p.stat().st_mtime_ns for p in paths}

        with as_nobody():
            ok = runner.invoke(app, ["validate", "ds", "--sim", "mujoco", "--json"])
            refused = runner.invoke(app, ["validate", "ds", "--sim", "mujoco", "--protocol", "gravity6"])
        assert ok.exit_code == 0, ok.output
        assert json.loads(ok.stdout)["skipped_units"] == 1
        assert refused.exit_code == 2 and "the dataset directory is not writable" in refused.stderr
        assert {p: p.stat().st_mtime_ns for p in paths} == before
    finally:
        for p in [work, *work.rglob("*")]:
            if p.is_dir():
                p.chmod(0o755)
        shutil.rmtree(work)
