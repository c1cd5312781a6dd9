"""A corpus of bad inputs a user can give the CLI (flags, config files, environment, datasets, meshes, OS
conditions): each gives its exit status, one line naming the flag / file and key (or typer's usage box), no
traceback, and leaves nothing on disk (the case's folder is byte-for-byte as before).

Driven in-process with typer's CliRunner. Cases marked ``ro`` need a folder this process cannot write: made with
chmod, and run with the effective uid of ``nobody`` when the tests run as root (root writes anywhere)."""

from __future__ import annotations

import contextlib
import json
import shutil
import stat
import tempfile
import types
from pathlib import Path
from typing import NamedTuple

import pytest
from typer.testing import CliRunner

from omnidex_core import plugins as _plugins
from omnidex_core.cli.main import app
from omnidex_core.config import CONFIG_ENV
from omnidex_core.hookspecs import hookimpl

runner = CliRunner()

GEN = ["generate", "--out", "out", "--objects", "mug_000", "--types", "2", "--workers", "1", "--sim", "none"]
CUBE = """v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0.05 0.05 0\nv 0 0 0.05\nv 0.05 0 0.05\nv 0 0.05 0.05\nv 0.05 0.05 0.05
f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6
"""


class Case(NamedTuple):
    id: str
    args: list[str]
    status: int
    fragment: str
    setup: tuple[str, ...] = ()
    env: dict[str, str] = {}
    usage: bool = False  # typer's usage error (its box), not our one line
    ro: bool = False  # needs an unwritable folder


C = Case
CASES = [
    # -- generate: names, types, numbers, before anything is written ------------------------------------------
    C("gen-unknown-object", [*GEN, "--objects", "nosuchobj"], 2, "no object 'nosuchobj'"),
    C("gen-empty-objects", [*GEN, "--objects", ""], 2, "--objects needs a comma-separated list"),
    C("gen-comma-objects", [*GEN, "--objects", " , "], 2, "--objects needs a comma-separated list"),
    C("gen-empty-types", [*GEN, "--types", ""], 2, "--types '' names no grasp type"),
    C("gen-unknown-type", [*GEN, "--types", "99"], 2, "unknown grasp type '99'"),
    C("gen-type-infeasible-on-hand", [*GEN, "--types", "6"], 2, "is not feasible for hand 'leap'"),
    C("gen-infeasible-pair", [*GEN, "--types", "1"], 2, "nothing to generate: no part of mug_000"),
    C("gen-protocol", [*GEN, "--sim", "mujoco", "--protocol", "bogus"], 2, "--protocol 'bogus' is unknown"),
    C("gen-seed-negative", [*GEN, "--seed", "-1"], 2, "Invalid value for '--seed'", usage=True),
    C("gen-seed-huge", [*GEN, "--seed", "99999999999999999999"], 2, "Invalid value for '--seed'", usage=True),
    C("gen-set-seed-huge", ["--set", "seed=99999999999999999999", *GEN], 2,
      "--set: seed: must be >= 0 and <= 9223372036854775807 (got 99999999999999999999)"),
    C("gen-set-seed-negative", ["--set", "seed=-3", *GEN], 2, "--set: seed: must be >= 0"),
    C("gen-optim-negative-steps", [*GEN, "--optim", "steps=-1"], 2, "--optim: steps: must be >= 0 (got -1.0)"),
    C("gen-optim-unknown", [*GEN, "--optim", "nosuch=1"], 2, "unknown optimiser setting 'nosuch'"),
    C("gen-optim-no-value", [*GEN, "--optim", "steps"], 2, "expected NAME=VALUE"),
    C("gen-optim-not-a-number", [*GEN, "--optim", "steps=abc"], 2, "'abc' is not a number"),
    C("gen-contacts-negative", [*GEN, "--contacts", "clear_keep=-5"], 2, "--contacts: clear_keep: must be > 0"),
    C("gen-states-negative", [*GEN, "--states", "squeeze_force=-1"], 2, "--states: squeeze_force: must be >= 0"),
    C("gen-states-opposition-negative", [*GEN, "--states", "pad.squeeze_force=-1"], 2, "is negative"),
    C("gen-states-unknown-opposition", [*GEN, "--states", "hand.squeeze_force=1"], 2, "unknown opposition 'hand'"),
    C("gen-weight-inf", [*GEN, "--weight", "vote=inf"], 2, "--weight 'vote=inf': must be a finite number"),
    C("gen-weight-nan", [*GEN, "--weight", "vote=nan"], 2, "must be a finite number"),
    C("gen-weight-unknown", [*GEN, "--weight", "bogus=1"], 2, "unknown energy term 'bogus'"),
    C("gen-weight-opposition-inf", [*GEN, "--weight", "pad.normal=inf"], 2, "must be a finite number"),
    C("gen-initial-unknown", [*GEN, "--initial", "batch=3"], 2, "unknown Tax-DFCSampler setting 'batch'"),
    C("gen-settle-without-sim", [*GEN, "--settle"], 2, "--settle needs a simulator"),
    C("gen-per-type-unbounded", [*GEN, "--per-type", "1000000000"], 2, "is 125000000 work units per object; at most 2048"),
    C("gen-job-too-many-units", [*GEN, "--objects", "all", "--types", "all", "--per-type", "512", "--batch", "1"],
      2, "work units per object; at most 2048"),
    C("gen-per-type-zero", [*GEN, "--per-type", "0"], 2, "Invalid value for '--per-type'", usage=True),
    C("gen-batch-zero", [*GEN, "--batch", "0"], 2, "Invalid value for '--batch'", usage=True),
    C("gen-workers-zero", [*GEN, "--workers", "0"], 2, "Invalid value for '--workers'", usage=True),
    C("gen-workers-unbounded", [*GEN, "--workers", "100000"], 2, "Invalid value for '--workers'", usage=True),
    C("gen-method", [*GEN, "--method", "bogus"], 2, "--method 'bogus' is unknown"),
    C("gen-executor", [*GEN, "--executor", "bogus"], 2, "--executor 'bogus' is unknown"),
    C("gen-ray-address-unreachable", [*GEN, "--executor", "ray", "--ray-address", "127.0.0.1:1"], 2,
      "--ray-address 127.0.0.1:1: cannot reach 127.0.0.1:1"),
    C("gen-ray-address-malformed", [*GEN, "--executor", "ray", "--ray-address", "nohostport"], 2,
      "expected host:port or ray://host:port"),
    C("gen-part-plan", [*GEN, "--part-plan", "bogus"], 2, "--part-plan 'bogus' is unknown"),
    C("gen-object-sdf", [*GEN, "--object-sdf", "bogus"], 2, "--object-sdf 'bogus' is unknown"),
    C("gen-unknown-hand", [*GEN, "--hand", "nosuchhand"], 2, "unknown hand 'nosuchhand'; available:"),
    C("gen-unknown-sim", [*GEN, "--sim", "nosuchsim"], 2, "unknown simulator 'nosuchsim'"),
    C("gen-resume-other-params", [*GEN, "--out", "ds", "--types", "3"], 2,
      "ds/manifest.json: cannot resume, params differs in batch (dataset 1, this run 8)",
      setup=("ds",)),
    # -- generate: the operating system ------------------------------------------------------------------------
    C("gen-out-is-a-file", [*GEN, "--out", "afile"], 2, "--out afile: exists and is not a directory",
      setup=("file",)),
    C("gen-out-under-a-file", [*GEN, "--out", "afile/sub"], 2, "afile is a file, not a directory", setup=("file",)),
    C("gen-out-empty-string", [*GEN, "--out", ""], 2, "--out '.': the folder is not empty and is not an OmniDex "
      "dataset", setup=("file",)),
    C("gen-out-foreign-folder", [*GEN, "--out", "objdir"], 2, "--out 'objdir': the folder is not empty",
      setup=("foreign",)),
    C("ablate-out-holds-a-foreign-folder", ["ablate", "--out", "abl", "--objects", "mug_000"], 2,
      "--out 'abl/omnidex': the folder is not empty", setup=("foreign_ablate",)),
    C("gen-out-read-only", [*GEN, "--out", "ro/out"], 2, "is not writable", setup=("ro",), ro=True),
    C("gen-cache-under-a-file", GEN, 2, "$OMNIDEX_CACHE (the cache directory)", setup=("file",),
      env={"OMNIDEX_CACHE": "afile/cache"}),
    C("gen-cache-read-only", [*GEN, "--out", "rw/out"], 2, "$OMNIDEX_CACHE (the cache directory)",
      setup=("ro", "rw"), env={"OMNIDEX_CACHE": "ro/cache"}, ro=True),
    # -- config files and the environment ---------------------------------------------------------------------
    C("config-env-is-a-directory", GEN, 2, "config file . ($OMNIDEX_CONFIG) is a directory, not a TOML file",
      env={CONFIG_ENV: "."}),
    C("config-not-utf8", ["--config", "latin1.toml", *GEN], 2, "not UTF-8 text", setup=("latin1",)),
    C("config-missing", ["--config", "missing.toml", *GEN], 2, "config file missing.toml does not exist"),
    C("config-not-toml", ["--config", "bad.toml", *GEN], 2, "bad.toml: not valid TOML", setup=("badtoml",)),
    C("config-unknown-key", ["--config", "keys.toml", *GEN], 2, "keys.toml: unknown key 'colour'; allowed keys:",
      setup=("keystoml",)),
    C("config-bad-seed-in-file", ["--config", "seed.toml", "config", "show"], 2, "seed.toml: seed: must be >= 0",
      setup=("seedtoml",)),
    C("config-set-device", ["--set", "device=tpu", *GEN], 2, "--set: device: expected 'auto', 'cpu' or 'cuda'"),
    C("config-set-unknown-hand", ["--set", "hand=nosuch", *GEN], 2, "hand = 'nosuch' is not a known hand"),
    C("config-set-unknown-key", ["--set", "nokey=1", *GEN], 2, "unknown key 'nokey'"),
    C("config-set-no-equals", ["--set", "hand", *GEN], 2, "must look like key=value"),
    C("plugins-allowlist-matches-nothing", ["hands", "show", "leap"], 2,
      "$OMNIDEX_PLUGINS='nosuch' loads only the plugins it names", setup=("fresh_registry",),
      env={"OMNIDEX_PLUGINS": "nosuch"}),
    # -- ablate ------------------------------------------------------------------------------------------------
    C("ablate-out-is-a-file", ["ablate", "--out", "afile", "--objects", "mug_000"], 2, "exists and is not a directory",
      setup=("file",)),
    C("ablate-weight-inf", ["ablate", "--out", "out", "--objects", "mug_000", "--weight", "vote=inf"], 2,
      "must be a finite number"),
    C("ablate-unknown-object", ["ablate", "--out", "out", "--objects", "nosuchobj"], 2, "no object 'nosuchobj'"),
    C("ablate-infeasible", ["ablate", "--out", "out", "--objects", "mug_000", "--types", "1"], 2,
      "nothing to generate"),
    # -- datasets: metrics, info, check, export, validate -----------------------------------------------------
    C("metrics-not-a-dataset", ["metrics", "nodir"], 2, "nodir is not an OmniDex dataset (no manifest.json)"),
    C("metrics-truncated-part", ["metrics", "ds"], 2, "corrupt part: ", setup=("ds", "truncate")),
    C("metrics-garbage-part", ["metrics", "ds"], 2, "corrupt part", setup=("ds", "garbage")),
    C("metrics-by", ["metrics", "ds", "--by", "bogus"], 2, "--by 'bogus': expected one of", setup=("ds",)),
    C("metrics-manifest-wrong-shape", ["metrics", "ds"], 2, "a manifest is a JSON object, this file holds a list",
      setup=("ds", "manifest_list")),
    C("metrics-manifest-truncated", ["metrics", "ds"], 2, "manifest.json: not valid JSON",
      setup=("ds", "manifest_truncated")),
    C("metrics-manifest-schema", ["metrics", "ds"], 2, "schema_version 99 is not supported",
      setup=("ds", "manifest_schema")),
    C("metrics-manifest-bad-field", ["metrics", "ds"], 2, "invalid manifest: seed: ", setup=("ds", "manifest_field")),
    C("info-truncated-part", ["dataset", "info", "ds"], 2, "corrupt part: ", setup=("ds", "truncate")),
    C("info-garbage-part", ["dataset", "info", "ds"], 2, "corrupt part", setup=("ds", "garbage")),
    C("info-truncated-plan", ["dataset", "info", "ds"], 2, "_plan.json: damaged plan", setup=("ds", "plan")),
    C("check-dry-run-finds-truncated", ["dataset", "check", "ds", "--dry-run"], 1, "corrupt",
      setup=("ds", "truncate")),
    C("check-read-only-corrupt", ["dataset", "check", "ds"], 2, "the dataset directory is not writable",
      setup=("ds", "truncate", "readonly_ds"), ro=True),
    C("export-out-is-a-file", ["export", "ds", "afile"], 2, "OUT afile: exists and is not a directory",
      setup=("ds", "file")),
    C("export-out-read-only", ["export", "ds", "ro/out"], 2, "is not writable", setup=("ds", "ro"), ro=True),
    C("export-truncated-part", ["export", "ds", "out"], 2, "corrupt part", setup=("ds", "truncate")),
    C("export-format", ["export", "ds", "out", "--format", "bogus"], 2, "unknown export format 'bogus'",
      setup=("ds",)),
    C("validate-protocol", ["validate", "ds", "--protocol", "bogus"], 2, "unknown validation protocol 'bogus'",
      setup=("ds",)),
    C("validate-sim", ["validate", "ds", "--sim", "nosuchsim"], 2, "unknown simulator 'nosuchsim'", setup=("ds",)),
    C("validate-corrupt-part", ["validate", "ds"], 2, "corrupt part: ", setup=("ds", "truncate")),
    C("validate-workers-unbounded", ["validate", "ds", "--workers", "100000"], 2, "Invalid value for '--workers'",
      setup=("ds",), usage=True),
    C("validate-not-a-dataset", ["validate", "nodir"], 2, "is not an OmniDex dataset"),
    C("validate-read-only", ["validate", "ds"], 2, "the dataset directory is not writable",
      setup=("ds", "readonly_ds"), ro=True),
    # -- objects: import, point clouds, renders ---------------------------------------------------------------
    C("import-nan-vertices", ["objects", "import", "nan.obj", "--name", "nanobj"], 2,
      "nan.obj: vertices: vertices contain NaN or inf", setup=("nan",)),
    C("import-negative-mass", ["objects", "import", "cube.obj", "--name", "c1", "--mass", "-1"], 2,
      "--mass -1: must be a positive number", setup=("cube",)),
    C("import-zero-density", ["objects", "import", "cube.obj", "--name", "c1", "--density", "0"], 2,
      "--density 0: must be a positive number", setup=("cube",)),
    C("import-zero-scale", ["objects", "import", "cube.obj", "--name", "c1", "--scale", "0"], 2,
      "--scale 0: must be a positive number", setup=("cube",)),
    C("import-nan-mass", ["objects", "import", "cube.obj", "--name", "c1", "--mass", "nan"], 2,
      "Invalid value for '--mass'", setup=("cube",), usage=True),
    C("import-name-taken", ["objects", "import", "cube.obj", "--name", "mug_000"], 2, "is taken by the 'builtin'",
      setup=("cube",)),
    C("pointcloud-negative-noise", ["objects", "pointcloud", "mug_000", "--out", "p.ply", "--noise", "-1"], 2,
      "Invalid value for '--noise'", usage=True),
    C("pointcloud-nan-noise", ["objects", "pointcloud", "mug_000", "--out", "p.ply", "--noise", "nan"], 2,
      "Invalid value for '--noise'", usage=True),
    C("pointcloud-zero-points", ["objects", "pointcloud", "mug_000", "--out", "p.ply", "--points", "0"], 2,
      "Invalid value for '--points'", usage=True),
    C("pointcloud-zero-views", ["objects", "pointcloud", "mug_000", "--out", "p.ply", "--views", "0"], 2,
      "Invalid value for '--views'", usage=True),
    C("pointcloud-under-a-file", ["objects", "pointcloud", "mug_000", "--out", "afile/p.ply"], 2,
      "afile is a file, not a directory", setup=("file",)),
    C("pointcloud-suffix", ["objects", "pointcloud", "mug_000", "--out", "p.txt"], 2, "expected a .ply file"),
    C("pointcloud-read-only", ["objects", "pointcloud", "mug_000", "--out", "ro/p.ply"], 2, "is not writable",
      setup=("ro",), ro=True),
    C("pointcloud-unknown-object", ["objects", "pointcloud", "nosuch", "--out", "p.ply"], 2, "no object 'nosuch'"),
    C("render-size-zero", ["objects", "render", "mug_000", "--out", "r.png", "--size", "0"], 2,
      "Invalid value for '--size'", usage=True),
    C("render-nan-azimuth", ["objects", "render", "mug_000", "--out", "r.png", "--azimuth", "nan"], 2,
      "Invalid value for '--azimuth'", usage=True),
    C("render-out-is-a-directory", ["objects", "render", "mug_000", "--out", "."], 2, "is a directory"),
    C("render-read-only", ["objects", "render", "mug_000", "--out", "ro/r.png"], 2, "is not writable",
      setup=("ro",), ro=True),
    # -- hands and plugins -------------------------------------------------------------------------------------
    C("hand-factory-raises", ["hands", "show", "badhand"], 2,
      "hand plugin 'badhand' (in-process plugin", setup=("badhand",)),
    C("hands-render-width", ["hands", "render", "leap", "--out", "r.png", "--width", "0"], 2,
      "Invalid value for '--width'", usage=True),
    C("hands-render-suffix", ["hands", "render", "leap", "--out", "r.jpg"], 2, "expected a .png file"),
    C("hands-show-unknown", ["hands", "show", "nosuch"], 2, "unknown hand 'nosuch'"),
    C("taxonomy-unknown", ["taxonomy", "show", "99"], 2, "unknown grasp type '99'"),
]


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    """A real (tiny) dataset: one grasp of mug_000, two optimisation steps, no simulator."""
    root = tmp_path_factory.mktemp("corpus-ds")
    r = runner.invoke(app, ["generate", "--out", str(root / "ds"), "--objects", "mug_000", "--types", "2",
                            "--per-type", "1", "--batch", "1", "--steps", "2", "--sim", "none", "--workers", "1",
                            "--json"])
    assert r.exit_code == 0, r.output
    return root / "ds"


def _part(ds: Path) -> Path:
    return next((ds / "grasps").glob("*.parquet"))


def _bad_factory():
    raise RuntimeError("the URDF of badhand\nis missing")


def _setup(work: Path, names: tuple[str, ...], dataset: Path, stack: contextlib.ExitStack) -> None:
    for name in names:
        if name == "ds":
            shutil.copytree(dataset, work / "ds")
        elif name == "file":
            (work / "afile").write_text("not a folder\n")
        elif name == "ro":
            (work / "ro").mkdir()
            (work / "ro").chmod(0o555)
        elif name == "readonly_ds":
            for p in sorted((work / "ds").rglob("*"), reverse=True):
                p.chmod(p.stat().st_mode & ~0o222)
            (work / "ds").chmod(0o555)
        elif name == "truncate":
            p = _part(work / "ds")
            p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])
        elif name == "garbage":
            p = _part(work / "ds")
            p.write_bytes(b"\x00" * p.stat().st_size)
        elif name == "plan":
            p = work / "ds" / "grasps" / "_plan.json"
            p.write_text(p.read_text()[:7])
        elif name.startswith("manifest_"):
            p = work / "ds" / "manifest.json"
            m = json.loads(p.read_text())
            text = {"manifest_list": "[1, 2]", "manifest_truncated": p.read_text()[:40],
                    "manifest_schema": json.dumps({**m, "schema_version": 99}),
                    "manifest_field": json.dumps({**m, "seed": "many"})}[name]
            p.write_text(text)
        elif name == "foreign":
            (work / "objdir").mkdir()
            (work / "objdir" / "notes.txt").write_text("mine\n")
        elif name == "foreign_ablate":
            (work / "abl" / "omnidex").mkdir(parents=True)
            (work / "abl" / "omnidex" / "notes.txt").write_text("mine\n")
        elif name == "latin1":
            (work / "latin1.toml").write_bytes('hand = "leap" # caf\xe9\n'.encode("latin-1"))
        elif name == "badtoml":
            (work / "bad.toml").write_text("hand = \n")
        elif name == "keystoml":
            (work / "keys.toml").write_text('colour = "red"\n')
        elif name == "seedtoml":
            (work / "seed.toml").write_text("seed = -1\n")
        elif name == "nan":
            (work / "nan.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 nan\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
        elif name == "cube":
            (work / "cube.obj").write_text(CUBE)
        elif name == "badhand":
            plugin = types.SimpleNamespace(register_hands=hookimpl(lambda register: register("badhand", _bad_factory)))
            _plugins.reset_registry(_plugins.discover([plugin]))
            stack.callback(_plugins.reset_registry, None)
        elif name == "fresh_registry":  # discovered again under the case's environment
            _plugins.reset_registry(None)
            stack.callback(_plugins.reset_registry, None)
        elif name == "rw":
            (work / "rw").mkdir()
            (work / "rw").chmod(0o777)
        else:  # pragma: no cover - a typo in the corpus
            raise AssertionError(name)


def _snapshot(root: Path) -> dict[str, tuple]:
    return {str(p.relative_to(root)): (p.is_dir(), None if p.is_dir() else p.stat().st_size,
                                       None if p.is_dir() else p.stat().st_mtime_ns)
            for p in root.rglob("*")}




@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case: Case, dataset, monkeypatch, as_nobody):
    work = Path(tempfile.mkdtemp(prefix="omnidex-corpus-"))
    work.chmod(0o755)  # reachable by nobody (the ro cases)
    monkeypatch.chdir(work)
    monkeypatch.delenv(CONFIG_ENV, raising=False)
    monkeypatch.delenv("OMNIDEX_PLUGINS", raising=False)
    env = {"OMNIDEX_OBJECTS": str(work / "objs"), **case.env}
    try:
        with contextlib.ExitStack() as stack:
            _setup(work, case.setup, dataset, stack)
            before = _snapshot(work)
            with as_nobody(case.ro):
                r = runner.invoke(app, case.args, env=env)
            after = _snapshot(work)
        assert r.exit_code == case.status, (r.output, r.exception)
        assert case.fragment in r.output, r.output
        assert "Traceback" not in r.output
        if case.status == 2 and not case.usage:
            lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
            assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
        assert after == before, "the command left something on disk"
    finally:
        for p in [work, *work.rglob("*")]:
            if p.is_dir() and not p.is_symlink():
                p.chmod(p.stat().st_mode | stat.S_IWUSR | stat.S_IXUSR)
        shutil.rmtree(work)


def test_the_corpus_is_large():
    assert len(CASES) >= 60 and len({c.id for c in CASES}) == len(CASES)


def test_a_message_over_several_lines_prints_as_one_and_a_bug_keeps_its_traceback():
    import typer

    from omnidex_core.cli._common import ErrorReportingGroup
    from omnidex_core.errors import DatasetError

    mini = typer.Typer(cls=ErrorReportingGroup, pretty_exceptions_enable=False)

    @mini.command("multi")
    def multi():
        raise DatasetError("first line\n  second line\n")

    @mini.command("bug")
    def bug():
        raise ZeroDivisionError("a bug")

    r = runner.invoke(mini, ["multi"])
    assert r.exit_code == 2 and r.stderr == "error: first line; second line\n"
    r = runner.invoke(mini, ["bug"])
    assert r.exit_code == 1 and isinstance(r.exception, ZeroDivisionError)  # not hidden as a user error
