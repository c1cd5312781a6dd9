"""Append-only, crash-safe dataset directory.

Layout::

    DIR/manifest.json                 schema version, stack config, software versions, seed, job parameters
    DIR/<table>/<unit>.parquet        one part file per completed work unit (e.g. object x grasp type x batch)
    DIR/<table>/_plan.json            optional: the unit keys a job intends to write (for progress / info)
    DIR/<table>/_sums/<unit>.parquet.json   the part's size and sha256, recorded when it was written

A part is written to a hidden temporary file and then hard-linked into place (which fails if the name exists),
so a crash leaves at most a hidden ``.tmp-*`` file that every reader ignores, and two writers of the same unit
can never both land: a unit is written exactly once. A unit is complete iff its part file exists, so a writer
resumes by skipping ``completed_units()``. Part files are plain Parquet, readable by pandas, DuckDB, Hugging Face
datasets and Ray Data (they skip dot-files, as pyarrow does).

Each part's size and sha256 are recorded next to it (``_sums/``, which readers skip as they skip ``_plan.json``),
so a truncated or overwritten part is found: readers raise a ``DatasetError`` naming the file, and ``check()`` /
``repair()`` (run by every resume and by ``omnidex dataset check``) list and set aside corrupt parts, so the
job regenerates them. Tables named ``<base>.<qualifier>`` (``validation.mujoco.fc``) are derived from the unit's
rows in the base tables: a corrupt part of a base table (``grasps``) sets aside the unit's parts in every table,
one of a derived table only itself.

A process hashes each part at most once while it is unchanged (and parses a part without a recorded sum once): the
sha256 of a part is remembered by its path, inode, size, mtime and ctime (``_UnchangedFileMemo``), so the checks of
one command (``omnidex validate`` checks the whole dataset, reads each unit and summarises the tables) do not hash
a part again. Any write changes the part's mtime and ctime; a part modified less than ``_RACY_NS`` before it was
hashed is not remembered (a rewrite within the same timestamp tick could keep them), so it is hashed again on its
next check.
"""

from __future__ import annotations

import datetime as _dt
import errno
import hashlib
import importlib.metadata as md
import json
import os
import platform
import re
import threading
import time
import uuid
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple
from urllib.parse import quote, unquote

import pyarrow as pa
import pyarrow.parquet as pq
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import DatasetError, validation_message
from ..fileio import TMP_PREFIX, atomic_write_text

__all__ = ["DatasetStore", "Manifest", "SCHEMA_VERSION", "MANIFEST_NAME", "software_versions", "BadPart"]

SCHEMA_VERSION = 1
MANIFEST_NAME = "manifest.json"
PLAN_NAME = "_plan.json"
SUMS_DIR = "_sums"
_TMP_PREFIX = TMP_PREFIX
_CORRUPT_PREFIX = ".corrupt-"
_TABLE_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")
_TRACKED_DISTS = ("omnidex", "torch", "numpy", "pyarrow", "pytorch-kinematics", "trimesh", "mujoco", "pybullet",
                  "sapien", "coacd", "diffusers", "litellm", "ray")


def software_versions() -> dict[str, str]:
    """Versions of Python and of the installed distributions that shape results."""
    out = {"python": platform.python_version()}
    for dist in _TRACKED_DISTS:
        try:
            out[dist] = md.version(dist)
        except md.PackageNotFoundError:
            pass
    return out


class Manifest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    format: str = "omnidex-dataset"
    schema_version: int = SCHEMA_VERSION
    created: str = Field(default_factory=lambda: _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))
    seed: int = 0
    stack: dict[str, Any] = Field(default_factory=dict)
    params: dict[str, Any] = Field(default_factory=dict, description="job parameters that define the units")
    versions: dict[str, str] = Field(default_factory=software_versions)
    usage: dict[str, dict[str, Any]] = Field(default_factory=dict, description="per derived table (e.g. "
                                             "'reasoning'): the LMM tokens, requests and cost its runs spent")


class BadPart(NamedTuple):
    """A part file that is not what was written: truncated, overwritten, unreadable."""

    table: str
    key: str
    path: Path
    reason: str


def _file_sum(path: Path) -> tuple[int, str]:
    h = hashlib.sha256()
    size = 0
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
            size += len(block)
    return size, h.hexdigest()


#: A part whose mtime is less than this before the moment it was checked is not remembered (checked again next
#: time): file systems stamp times in ticks (a kernel's clock tick; 1-2 s on FAT, HFS+, ext3), and a same-size
#: rewrite in the tick it was checked in could keep its mtime and ctime.
_RACY_NS = 2_000_000_000


class _UnchangedFileMemo:
    """What this process learnt about a file (its sha256; that it parses), kept while the file keeps its path,
    inode, size, mtime and ctime; nothing is kept about a file modified less than ``_RACY_NS`` before."""

    def __init__(self, max_entries: int = 200_000):
        self._facts: dict[tuple[str, int, int, int, int, int], Any] = {}
        self._lock = threading.Lock()
        self._max = max_entries

    @staticmethod
    def _key(path: Path, st: os.stat_result) -> tuple[str, int, int, int, int, int]:
        return (str(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)

    def get(self, path: Path, st: os.stat_result) -> Any:
        with self._lock:
            return self._facts.get(self._key(path, st))

    def put(self, path: Path, st: os.stat_result, started_ns: int, fact: Any) -> None:
        """Keep ``fact``, learnt from a look at the file that began at ``started_ns`` (``time.time_ns()``)."""
        if st.st_mtime_ns >= started_ns - _RACY_NS:
            return
        with self._lock:
            if len(self._facts) >= self._max:
                self._facts.clear()
            self._facts[self._key(path, st)] = fact


_sha256s = _UnchangedFileMemo()
_parsed = _UnchangedFileMemo()


def _part_sha256(path: Path, st: os.stat_result) -> str:
    """The sha256 of the part ``path`` whose ``os.stat`` is ``st``, hashed once per process while it is
    unchanged."""
    digest = _sha256s.get(path, st)
    if digest is None:
        started = time.time_ns()
        size, digest = _file_sum(path)
        if size == st.st_size:
            _sha256s.put(path, st, started, digest)
    return digest


def _atomic_write_text(path: Path, text: str) -> None:
    atomic_write_text(path, text, fsync=True)


def _unit_file(key: str) -> str:
    if not key:
        raise DatasetError("a unit key must be a non-empty string")
    return quote(key, safe="-_.,=+@") + ".parquet"


def _unit_key(filename: str) -> str:
    return unquote(filename[: -len(".parquet")])


class DatasetStore:
    """A dataset directory. Use ``create`` to start or resume a job, ``open`` to read one."""

    def __init__(self, root: str | os.PathLike[str], manifest: Manifest):
        self.root = Path(root)
        self.manifest = manifest

    # -- opening ---------------------------------------------------------------------------------------------
    @classmethod
    def create(cls, root: str | os.PathLike[str], *, seed: int = 0, stack: Mapping[str, Any] | None = None,
               params: Mapping[str, Any] | None = None, param_defaults: Mapping[str, Any] | None = None
               ) -> DatasetStore:
        """Start a dataset, or resume one whose manifest has the same seed, stack and parameters.

        ``param_defaults``: the value a parameter had before it existed. A dataset written by an earlier version
        that did not store such a parameter resumes when this run leaves it at that value (a job field added
        later, at a default that keeps the old behaviour, does not lock out the datasets written before it)."""
        root = Path(root)
        want = Manifest(seed=seed, stack=dict(stack or {}), params=dict(params or {}))
        if (root / MANIFEST_NAME).exists():
            store = cls.open(root)
            cls._check_resume(store, want, param_defaults)
            store.repair()  # corrupt parts count as not done: this run writes them again
            return store
        root.mkdir(parents=True, exist_ok=True)
        _atomic_write_text(root / MANIFEST_NAME, want.model_dump_json(indent=2))
        return cls(root, want)

    @classmethod
    def check_resume(cls, root: str | os.PathLike[str], *, seed: int = 0, stack: Mapping[str, Any] | None = None,
                     params: Mapping[str, Any] | None = None, param_defaults: Mapping[str, Any] | None = None
                     ) -> None:
        """Raise the ``DatasetError`` that ``create`` would for a dataset at ``root`` that this job cannot resume;
        nothing when there is no dataset there yet. Writes nothing (a command checks it before it starts)."""
        if (Path(root) / MANIFEST_NAME).exists():
            cls._check_resume(cls.open(root), Manifest(seed=seed, stack=dict(stack or {}), params=dict(params or {})),
                              param_defaults)

    @staticmethod
    def _check_resume(store: DatasetStore, want: Manifest, param_defaults: Mapping[str, Any] | None) -> None:
        have = store.manifest
        # Compare through JSON so tuples/lists and int/float spellings match what is on disk.
        as_json = lambda v: json.loads(json.dumps(v, default=str))  # noqa: E731
        for name in ("seed", "stack", "params"):
            a, b = as_json(getattr(have, name)), as_json(getattr(want, name))
            if name == "params" and param_defaults and isinstance(a, dict):
                a = {**{k: v for k, v in as_json(dict(param_defaults)).items() if k in b}, **a}
            if a == b:
                continue
            if isinstance(a, dict) and isinstance(b, dict):
                keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
                what = "in " + ", ".join(f"{k} (dataset {a.get(k)!r}, this run {b.get(k)!r})" for k in keys)
            else:
                what = f"(dataset {a!r}, this run {b!r})"
            raise DatasetError(f"{store.root / MANIFEST_NAME}: cannot resume, {name} differs {what}; use a new "
                               "output directory, or the dataset's own parameters")

    @classmethod
    def open(cls, root: str | os.PathLike[str]) -> DatasetStore:
        root = Path(root)
        path = root / MANIFEST_NAME
        if not path.is_file():
            raise DatasetError(f"{root} is not an OmniDex dataset (no {MANIFEST_NAME})")
        try:
            raw = json.loads(path.read_text(encoding="utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise DatasetError(f"{path}: not valid JSON ({exc}); the manifest is damaged") from None
        except OSError as exc:
            raise DatasetError(f"{path}: cannot be read: {exc.strerror or exc}") from None
        if not isinstance(raw, dict):
            raise DatasetError(f"{path}: a manifest is a JSON object, this file holds a {type(raw).__name__}")
        version = raw.get("schema_version")
        if version != SCHEMA_VERSION:
            raise DatasetError(f"{path}: schema_version {version!r} is not supported (this OmniDex reads "
                               f"{SCHEMA_VERSION})")
        try:
            manifest = Manifest.model_validate(raw)
        except ValidationError as exc:
            raise DatasetError(validation_message(exc, f"{path}: invalid manifest")) from None
        return cls(root, manifest)

    def record_usage(self, table: str, usage: Mapping[str, Any]) -> None:
        """Record in the manifest what the runs that wrote ``table`` spent (tokens, requests, cost; the totals
        over every run, not one run's). The job parameters are untouched, so resuming is unaffected."""
        self.table_dir(table)  # the name is checked
        self.manifest = self.manifest.model_copy(update={"usage": {**self.manifest.usage, table: dict(usage)}})
        _atomic_write_text(self.root / MANIFEST_NAME, self.manifest.model_dump_json(indent=2))

    # -- tables and units ------------------------------------------------------------------------------------
    def table_dir(self, table: str) -> Path:
        if not _TABLE_RE.match(table):
            raise DatasetError(f"invalid table name {table!r} (letters, digits, '_', '.', '-')")
        return self.root / table

    def tables(self) -> list[str]:
        return sorted(p.name for p in self.root.iterdir()
                      if p.is_dir() and _TABLE_RE.match(p.name) and not p.name.startswith((".", "_"))
                      and p.name != "objects")

    def unit_path(self, table: str, key: str) -> Path:
        return self.table_dir(table) / _unit_file(key)

    def has_unit(self, table: str, key: str) -> bool:
        return self.unit_path(table, key).exists()

    def part_files(self, table: str) -> list[Path]:
        d = self.table_dir(table)
        if not d.is_dir():
            return []
        return sorted(p for p in d.iterdir() if p.suffix == ".parquet" and not p.name.startswith((".", "_")))

    def completed_units(self, table: str) -> set[str]:
        return {_unit_key(p.name) for p in self.part_files(table)}

    def temp_files(self) -> list[Path]:
        return sorted(p for p in self.root.rglob(f"{_TMP_PREFIX}*"))

    def set_aside_files(self) -> list[Path]:
        """Corrupt parts that ``repair()`` set aside (hidden, ignored by readers; safe to delete)."""
        return sorted(p for p in self.root.rglob(f"{_CORRUPT_PREFIX}*"))

    def write_unit(self, table: str, key: str, data: pa.Table | Sequence[Mapping[str, Any]],
                   schema: pa.Schema | None = None) -> Path:
        """Write one unit's rows as a part file, atomically and at most once.

        ``data`` is a pyarrow Table or a list of row dicts (then ``schema`` is needed for an empty list). Raises
        ``DatasetError`` if the unit already exists: the store is append-only.
        """
        if not isinstance(data, pa.Table):
            rows = list(data)
            if not rows and schema is None:
                raise DatasetError(f"unit {key!r} of table {table!r}: an empty unit needs a schema")
            data = pa.Table.from_pylist(rows, schema=schema)
        elif schema is not None:
            data = data.cast(schema)
        final = self.unit_path(table, key)
        final.parent.mkdir(parents=True, exist_ok=True)
        meta = dict(data.schema.metadata or {})
        meta[b"omnidex.unit"] = key.encode()
        meta[b"omnidex.schema_version"] = str(SCHEMA_VERSION).encode()
        data = data.replace_schema_metadata(meta)
        tmp = final.with_name(f"{_TMP_PREFIX}{uuid.uuid4().hex}.parquet")
        try:
            pq.write_table(data, tmp)
            with open(tmp, "rb") as fh:
                os.fsync(fh.fileno())
            size, digest = _file_sum(tmp)
            try:
                os.link(tmp, final)  # atomic, and refuses to replace an existing unit
            except FileExistsError:
                raise DatasetError(f"{final}: unit {key!r} already exists in table {table!r} "
                                   "(datasets are append-only; skip completed_units() when resuming)") from None
            except OSError as exc:  # file systems without hard links: rename (still atomic, not exclusive)
                if exc.errno in (errno.EACCES, errno.EROFS, errno.ENOSPC, errno.EDQUOT):
                    raise
                if final.exists():
                    raise DatasetError(f"{final}: unit {key!r} already exists in table {table!r}") from None
                os.replace(tmp, final)
        finally:
            tmp.unlink(missing_ok=True)
        # after the part (a crash in between leaves a part without its sum, which check() reads through instead)
        sums = final.parent / SUMS_DIR
        sums.mkdir(exist_ok=True)
        _atomic_write_text(sums / f"{final.name}.json", json.dumps({"size": size, "sha256": digest}))
        return final

    # -- integrity -------------------------------------------------------------------------------------------
    def recorded_sum(self, path: Path) -> dict[str, Any] | None:
        """The size and sha256 recorded when the part ``path`` was written (None: not recorded)."""
        rec = path.parent / SUMS_DIR / f"{path.name}.json"
        try:
            data = json.loads(rec.read_text())
            return {"size": int(data["size"]), "sha256": str(data["sha256"])}
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def part_problem(self, path: Path, *, full: bool = True) -> str | None:
        """Why the part ``path`` is not what was written, or None. ``full``: compare the sha256 too (else the
        size only); a part with no recorded sum is read through (pyarrow must parse it)."""
        want = self.recorded_sum(path)
        try:
            st = path.stat()
        except OSError as exc:
            return f"cannot be read ({exc.strerror})"
        size = st.st_size
        if want is not None:
            if size != want["size"]:
                return f"{size} bytes, {want['size']} were written (truncated or overwritten)"
            if full and _part_sha256(path, st) != want["sha256"]:
                return "its sha256 differs from the one recorded when it was written (overwritten or damaged)"
            return None
        if _parsed.get(path, st):
            return None
        started = time.time_ns()
        try:
            pq.read_table(path)
        except Exception as exc:  # noqa: BLE001 - pyarrow raises several kinds for a damaged file
            return f"not a readable Parquet file ({type(exc).__name__}: {' '.join(str(exc).split())})"
        _parsed.put(path, st, started, True)
        return None

    def check(self, tables: Iterable[str] | None = None, *, record: bool = False) -> list[BadPart]:
        """Every part of ``tables`` (default: all) that is not what was written (size, sha256, or unreadable).
        ``record``: a readable part with no recorded sum (a crash between the part and its sum, or a dataset written
        before sums) gets one now, where the folder is writable."""
        bad = []
        for t in (self.tables() if tables is None else tables):
            for f in self.part_files(t):
                reason = self.part_problem(f)
                if reason:
                    bad.append(BadPart(t, _unit_key(f.name), f, reason))
                elif record and self.recorded_sum(f) is None:
                    try:
                        self._record_sum(f)
                    except OSError:  # read-only: it is read through again next time
                        pass
        return bad

    def _record_sum(self, part: Path) -> None:
        size, digest = _file_sum(part)
        sums = part.parent / SUMS_DIR
        sums.mkdir(exist_ok=True)
        _atomic_write_text(sums / f"{part.name}.json", json.dumps({"size": size, "sha256": digest}))

    def repair(self, bad: Sequence[BadPart] | None = None) -> list[Path]:
        """Set corrupt parts aside (renamed to hidden ``.corrupt-*`` files, which readers skip) so that the units
        count as not done and a resume writes them again; returns the parts set aside. A corrupt part of a base
        table sets aside the unit in every table (its derived rows were made from it), one of a derived table
        (``<base>.<qualifier>``) only itself. Nothing is written when nothing is corrupt."""
        bad = self.check(record=True) if bad is None else bad
        targets: dict[Path, None] = {}
        for b in bad:
            targets[b.path] = None
            if "." not in b.table:
                for t in self.tables():
                    p = self.unit_path(t, b.key)
                    if p.exists():
                        targets[p] = None
        for p in targets:
            os.replace(p, p.with_name(f"{_CORRUPT_PREFIX}{uuid.uuid4().hex[:8]}-{p.name}"))
            (p.parent / SUMS_DIR / f"{p.name}.json").unlink(missing_ok=True)
        return list(targets)

    def _checked(self, path: Path) -> Path:
        reason = self.part_problem(path)
        if reason:
            raise DatasetError(f"{path}: corrupt part: {reason}; run `omnidex dataset check {self.root}` to find "
                               "and regenerate the corrupt parts")
        return path

    def _read_part(self, path: Path, what: str, fn, *, check: bool = True):
        """``fn(path)``, a damaged part named in the error; ``check``: its size and sha256 first (False for a part
        this read has checked already)."""
        if check:
            self._checked(path)
        try:
            return fn(path)
        except (pa.ArrowException, OSError) as exc:
            raise DatasetError(f"{path}: corrupt part: cannot read its {what} ({' '.join(str(exc).split())}); run "
                               f"`omnidex dataset check {self.root}` to find and regenerate the corrupt parts") from None

    # -- plan ------------------------------------------------------------------------------------------------
    def set_plan(self, table: str, keys: Iterable[str]) -> None:
        """Record which units a job intends to write (merged with any earlier plan; nothing is written when the plan
        already holds them all, so a complete dataset on a read-only file system can be resumed and read). A
        damaged plan (e.g. truncated by a full disk) is replaced: the plan is recomputed by every job."""
        d = self.table_dir(table)
        try:
            have = self.planned_units(table)
        except DatasetError:
            have = []
        merged = list(dict.fromkeys([*have, *keys]))
        if merged == have and (d / PLAN_NAME).is_file():
            return
        d.mkdir(parents=True, exist_ok=True)
        _atomic_write_text(d / PLAN_NAME, json.dumps({"units": merged}))

    def planned_units(self, table: str) -> list[str]:
        path = self.table_dir(table) / PLAN_NAME
        if not path.is_file():
            return []
        try:
            units = json.loads(path.read_text())["units"]
            if not isinstance(units, list) or not all(isinstance(u, str) for u in units):
                raise TypeError("units is not a list of names")
        except (ValueError, KeyError, TypeError) as exc:
            raise DatasetError(f"{path}: damaged plan ({type(exc).__name__}: {exc}); re-run the job to write it "
                               "again, or delete the file") from None
        return list(units)

    # -- reading ---------------------------------------------------------------------------------------------
    def read(self, table: str, columns: Sequence[str] | None = None) -> pa.Table:
        """All completed rows of ``table`` (an empty table when none); a corrupt part is a ``DatasetError`` naming
        it."""
        files = self.part_files(table)
        if not files:
            return pa.table({})
        schema = pa.unify_schemas([self._read_part(f, "schema", pq.read_schema) for f in files],
                                  promote_options="permissive")
        parts = [self._read_part(f, "rows", lambda p: pq.read_table(p, columns=columns, schema=None), check=False)
                 for f in files]  # checked by the schema pass
        parts = [p.cast(pa.schema([schema.field(n) for n in p.column_names])) for p in parts]
        out = pa.concat_tables(parts, promote_options="permissive")
        return out.replace_schema_metadata(None)

    def read_unit(self, table: str, key: str, columns: Sequence[str] | None = None) -> pa.Table:
        """The rows of one completed unit."""
        path = self.unit_path(table, key)
        if not path.is_file():
            raise DatasetError(f"{self.root}: table {table!r} has no unit {key!r}")
        return self._read_part(path, "rows", lambda p: pq.read_table(p, columns=columns)).replace_schema_metadata(None)

    @property
    def objects_dir(self) -> Path:
        """Where a job stores the objects its grasps refer to (one folder per object)."""
        return self.root / "objects"

    def to_pandas(self, table: str, columns: Sequence[str] | None = None):
        return self.read(table, columns).to_pandas()

    def row_count(self, table: str) -> int:
        return sum(self._read_part(f, "row count", lambda p: pq.ParquetFile(p).metadata.num_rows)
                   for f in self.part_files(table))

    def info(self) -> dict[str, Any]:
        """The documented ``omnidex dataset info --json`` shape (docs/cli-json.md)."""
        tables = {}
        for t in self.tables():
            done = sorted(self.completed_units(t))
            plan = self.planned_units(t)
            pending = [k for k in plan if k not in set(done)]
            tables[t] = {
                "rows": self.row_count(t),
                "units_complete": len(done),
                "units_planned": len(plan) if plan else None,
                "complete": (not pending) if plan else None,
                "units": {"complete": done, "pending": pending},
            }
        m = self.manifest
        return {"schema": 1, "path": str(self.root), "format": m.format, "schema_version": m.schema_version,
                "created": m.created, "seed": m.seed, "stack": m.stack, "params": m.params, "versions": m.versions,
                "tables": tables, "temp_files": len(self.temp_files()),
                "corrupt_set_aside": len(self.set_aside_files())}
