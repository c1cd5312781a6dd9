"""Running independent work units: in-process, on a local process pool (default), or as Ray tasks.

Used by every long job (generation, validation): each yields results as units finish, so the caller writes each
unit to the dataset as soon as it is done and a crash loses only the units in flight.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Literal, get_args

__all__ = ["run_tasks", "init_worker", "exit_with_parent", "check_ray_address", "Executor", "EXECUTORS"]

#: Where a job's tasks run: ``local`` (in this process, or a spawned process pool) or ``ray`` (Ray tasks).
Executor = Literal["local", "ray"]
EXECUTORS: tuple[str, ...] = get_args(Executor)


def check_ray_address(address: str | None, timeout_s: float = 5.0) -> str | None:
    """Why the Ray cluster at ``address`` cannot be reached (``host:port`` or ``ray://host:port``), or None when
    it answers, or ``address`` is None / ``auto`` / ``local`` (Ray finds or starts the cluster). A job checks this
    before it writes anything: ``ray.init`` on an unreachable address waits for minutes."""
    import socket

    if address is None or address in ("auto", "local"):
        return None
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        return f"expected host:port or ray://host:port, got {address!r}"
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s):
            return None
    except OSError as exc:
        return f"cannot reach {host}:{port} ({exc.strerror or exc})"


def exit_with_parent(parent_pid: int | None = None, poll_s: float = 0.5) -> None:
    """End this process when its parent dies (e.g. ``kill -9`` of ``omnidex generate`` by an OOM killer or a batch
    scheduler), so no worker computes on for nobody.

    On Linux the kernel sends SIGKILL on the parent's death (``prctl(PR_SET_PDEATHSIG)``); everywhere, a daemon
    thread also watches the parent pid and exits when it changes (the process was re-parented)."""
    import sys
    import threading

    if parent_pid is None:  # the pool's process (known to a spawned worker even if it has died already)
        import multiprocessing

        proc = multiprocessing.parent_process()
        parent_pid = proc.pid if proc is not None else os.getppid()
    parent = parent_pid
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)

    def watch() -> None:
        import time

        while os.getppid() == parent:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="omnidex-parent-watch", daemon=True).start()


def init_worker() -> None:
    """Worker start-up: exit when the parent dies (:func:`exit_with_parent`); one torch thread (small batched ops
    are much faster so on few cores)."""
    exit_with_parent()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    import torch

    torch.set_num_threads(1)


def run_tasks(tasks: Sequence[tuple[Callable[..., Any], tuple]], executor: Executor = "local", workers: int = 1,
              ray_address: str | None = None) -> Iterator[tuple[int, Any]]:
    """Run ``(fn, args)`` tasks; yield ``(task index, result)`` in completion order.

    executor "local": in this process when ``workers <= 1``, else a spawned process pool of ``workers``;
    "ray": Ray tasks on the cluster at ``ray_address`` (a local Ray with ``workers`` CPUs when None and Ray is not
    already initialised).
    """
    if executor == "ray":
        import ray

        if not ray.is_initialized():
            ray.init(address=ray_address, num_cpus=None if ray_address else workers, include_dashboard=False,
                     log_to_driver=False, ignore_reinit_error=True)
        remote = {fn: ray.remote(num_cpus=1)(fn) for fn, _ in tasks}
        index = {remote[fn].remote(*args): i for i, (fn, args) in enumerate(tasks)}
        pending = list(index)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield index[done[0]], ray.get(done[0])
    elif executor != "local":
        from .errors import UnknownNameError

        raise UnknownNameError("executor", executor, list(EXECUTORS))
    elif workers <= 1:
        for i, (fn, args) in enumerate(tasks):
            yield i, fn(*args)
    else:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                 initializer=init_worker) as pool:
            futures = {pool.submit(fn, *args): i for i, (fn, args) in enumerate(tasks)}
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
