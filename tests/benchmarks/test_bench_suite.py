"""The benchmark suite cannot rot: each suite benchmark's smallest setting (--smoke) runs and writes its headline
figures, the suite prints them in one table, and every diagnostic script still compiles."""

from __future__ import annotations

import json
import os
import py_compile
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"
sys.path.insert(0, str(BENCH))

from suite import SUITE  # noqa: E402

ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MUJOCO_GL": "egl"}


@pytest.mark.parametrize("name, script, extra", SUITE, ids=[s for _, s, _ in SUITE])
def test_smoke_setting_runs_and_reports_figures(tmp_path, name, script, extra):
    out = tmp_path / "figures.json"
    proc = subprocess.run([sys.executable, str(BENCH / script), *extra, "--smoke", "--suite-json", str(out)],
                          env=ENV, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    figures = json.loads(out.read_text())
    assert figures and all(f["benchmark"] == name and f["value"] and f["target"] for f in figures)
    assert all(f["met"] in (True, False, None) for f in figures)
    assert any(f["met"] is not None for f in figures) or name == "hand FK"  # the targets are judged


def test_suite_prints_one_table(tmp_path):
    proc = subprocess.run([sys.executable, str(BENCH / "suite.py"), "--smoke", "--only", "hand FK"], env=ENV,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "OmniDex benchmarks" in proc.stdout and "FK + point sets" in proc.stdout and "leap" in proc.stdout
    bad = subprocess.run([sys.executable, str(BENCH / "suite.py"), "--only", "nothing"], env=ENV,
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "the suite: hand FK" in bad.stderr


@pytest.mark.parametrize("script", sorted((BENCH / "diagnostics").glob("*.py")), ids=lambda p: p.name)
def test_diagnostics_compile(script, tmp_path):
    py_compile.compile(str(script), cfile=str(tmp_path / "x.pyc"), doraise=True)
