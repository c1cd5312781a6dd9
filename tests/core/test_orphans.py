"""Pool workers exit when their parent dies: ``kill -9`` of a running job (an OOM killer, a batch scheduler)
leaves no process computing on. A real parent process is killed with SIGKILL."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")

SCRIPT = """
import os, sys, time
from omnidex_core.executors import run_tasks
print(os.getpid(), flush=True)
for _ in run_tasks([(time.sleep, (300,)), (time.sleep, (300,))], "local", workers=2):
    pass
"""


def _children(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(d.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_workers_exit_when_the_parent_is_killed():
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    parent = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True, env=env)
    children: list[int] = []
    try:
        pid = int(parent.stdout.readline())
        deadline = time.monotonic() + 60
        workers: list[int] = []
        while time.monotonic() < deadline:  # two workers (and the resource tracker) spawned
            workers = [c for c in _children(pid)
                       if "spawn_main" in Path(f"/proc/{c}/cmdline").read_bytes().decode(errors="replace")]
            if len(workers) == 2:
                break
            time.sleep(0.2)
        assert len(workers) == 2, "the pool did not start two workers"
        children = _children(pid)
        time.sleep(1.0)
        os.kill(pid, signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and any(_alive(c) for c in children):
            time.sleep(0.2)
        left = [c for c in children if _alive(c)]
        assert not left, f"processes of the killed job still run: {left}"
    finally:
        if parent.poll() is None:
            parent.kill()
        for c in set(children) | set(_children(parent.pid)):  # never leave one behind, even when the test fails
            try:
                os.kill(c, signal.SIGKILL)
            except ProcessLookupError:
                pass
