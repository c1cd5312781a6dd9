"""Shared CLI plumbing: the per-invocation state, JSON output, one-line errors, checks of the paths a command
will write (before it writes anything)."""

from __future__ import annotations

import errno
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


import typer
from rich.console import Console
from typer.core import TyperGroup

from ..errors import OmniDexError, validation_message

__all__ = ["State", "state", "print_json", "console", "err_console", "ErrorReportingGroup", "UsageError",
           "one_line", "check_output_dir", "check_output_file", "finite",
           "check_dataset_writable", "check_dataset_dir", "MAX_WORKERS", "check_intact"]


#: The most worker processes a local pool is asked for (a typo such as --workers 100000 would fork that many).
MAX_WORKERS = 1024


class UsageError(OmniDexError):
    """A command's arguments are invalid (the message names the flag or argument and what is allowed)."""

console = Console()
err_console = Console(stderr=True)


@dataclass
class State:
    """What the root options set; config and registry are loaded on first use."""

    config_path: Path | None = None
    overrides: list[str] = field(default_factory=list)
    _config: Any = None
    _config_file: Path | None = None

    @property
    def registry(self):
        from ..plugins import registry

        return registry()

    def config(self):
        if self._config is None:
            from ..config import load_config

            self._config, self._config_file = load_config(self.config_path, self.overrides, self.registry)
        return self._config

    @property
    def config_file(self) -> Path | None:
        self.config()
        return self._config_file

    def job_table(self, command: str, *, check_plugins: bool = True) -> tuple[dict[str, Any], str]:
        """The config's table of a job command (``generate``, ``validate``, ``ablate``) and where it came from (the
        file, or ``--set``). ``check_plugins=False``: read without the plugin registry, whose names are then not
        checked (a command's ``--help``, which shows the table's values as its defaults, loads no plugin)."""
        if check_plugins or self._config is not None:
            cfg, file = self.config(), self.config_file
        else:
            from ..config import load_config

            cfg, file = load_config(self.config_path, self.overrides)
        return cfg.job_table(command), str(file or "--set")


def state(ctx: typer.Context) -> State:
    root = ctx.find_root()
    if root.obj is None:
        root.obj = State()
    return root.obj


def print_json(data: Any) -> None:
    """Plain JSON on stdout (no rich markup), stable key order as built."""
    sys.stdout.write(json.dumps(data, indent=2, default=str) + "\n")
    sys.stdout.flush()


#: OS conditions a user causes (permissions, a file where a folder should be, a full disk): one line, no traceback.
_USER_ERRNOS = {errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOSPC, errno.EDQUOT, errno.EISDIR, errno.ENOTDIR,
                errno.EEXIST, errno.ENOENT, errno.ENAMETOOLONG, errno.ELOOP, errno.ENOTEMPTY}


def _os_message(exc: OSError) -> str:
    where = " -> ".join(str(f) for f in (exc.filename, exc.filename2) if f is not None)
    what = exc.strerror or type(exc).__name__
    out = f"{where}: {what}" if where else what
    from ..objects.paths import CACHE_ENV, cache_root

    try:
        if exc.filename is not None and Path(cache_root()).resolve() in Path(exc.filename).resolve().parents:
            out += f" (the cache directory; set ${CACHE_ENV} to a writable folder)"
    except OSError:
        pass
    return out


def one_line(exc: BaseException) -> str | None:
    """The one-line message of an error a user can cause; None for any other exception (a bug: a traceback)."""
    from pydantic import ValidationError

    pool = sys.modules.get("concurrent.futures.process")  # not loaded: no pool ran, so no pool broke

    if isinstance(exc, OmniDexError):
        return str(exc)
    if isinstance(exc, ValidationError):
        return validation_message(exc, exc.title)
    if isinstance(exc, OSError) and exc.errno in _USER_ERRNOS:
        return _os_message(exc)
    if pool is not None and isinstance(exc, pool.BrokenProcessPool):
        return ("a worker process died before finishing (killed by the OS, e.g. out of memory?); what finished is "
                "kept: run the same command again to resume")
    return None


class ErrorReportingGroup(TyperGroup):
    """Root group: an error a user can cause anywhere below (an ``OmniDexError``, a pydantic validation error, an
    OS condition such as a read-only folder) becomes one line on stderr and exit status 2."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except Exception as exc:
            message = one_line(exc)
            if message is None:
                raise
            from rich.markup import escape

            message = "; ".join(ln.strip() for ln in message.splitlines() if ln.strip())  # one line, always

            err_console.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
            raise typer.Exit(2) from None


def finite(flag: str):
    """A typer callback: the option's value (a number, or a list of them) must be finite (click's ranges let
    ``nan`` through)."""

    def check(value):
        for v in value if isinstance(value, (list, tuple)) else [value]:
            if v is not None and not math.isfinite(v):
                raise typer.BadParameter(f"{v!r} is not a finite number", param_hint=f"'{flag}'")
        return value

    return check


def _writable(path: Path, mode: int = os.W_OK | os.X_OK) -> bool:
    """Whether this process may write there (its effective ids; a read-only file system counts)."""
    return os.access(path, mode, effective_ids=os.access in os.supports_effective_ids)


def _nearest_existing(path: Path) -> Path:
    p = path.absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def check_output_dir(path: Path, what: str) -> None:
    """``path`` is (or can be created as) a folder this process can write into: an output folder (an existing one,
    resumed or added to, or a new one), the cache; else a ``UsageError`` naming ``what`` (a flag, an argument, an
    environment variable)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise UsageError(f"{what} {path}: exists and is not a directory")
    base = _nearest_existing(path)
    if not base.is_dir():
        raise UsageError(f"{what} {path}: {base} is a file, not a directory")
    if not _writable(base):
        raise UsageError(f"{what} {path}: {'directory' if base == path.absolute() else 'parent directory'} "
                         f"{base} is not writable")


def check_dataset_dir(path: Path, flag: str) -> None:
    """A dataset a job creates or resumes: a new or empty folder, or a dataset (never files of something else,
    e.g. ``--out ''``, which is the current folder)."""
    from ..dataset.store import MANIFEST_NAME

    check_output_dir(path, flag)
    path = Path(path)
    if path.is_dir() and not (path / MANIFEST_NAME).exists() and any(path.iterdir()):
        raise UsageError(f"{flag} {str(path)!r}: the folder is not empty and is not an OmniDex dataset (no "
                         f"{MANIFEST_NAME}); give a new or empty folder, or a dataset to resume")


def check_output_file(path: Path, flag: str, suffixes: tuple[str, ...] = ()) -> None:
    """An output file: not a folder, in a writable folder, with one of ``suffixes`` when given."""
    path = Path(path)
    if path.is_dir():
        raise UsageError(f"{flag} {path}: is a directory; give a file name")
    if suffixes and path.suffix.lower() not in suffixes:
        raise UsageError(f"{flag} {path}: expected a {' or '.join(suffixes)} file")
    if path.exists() and not _writable(path, os.W_OK):
        raise UsageError(f"{flag} {path}: the file is not writable")
    base = _nearest_existing(path.parent)
    if not base.is_dir():
        raise UsageError(f"{flag} {path}: {base} is a file, not a directory")
    if not _writable(base):
        raise UsageError(f"{flag} {path}: directory {base} is not writable")


def check_dataset_writable(path: Path, what: str) -> None:
    """A dataset a command adds tables to: the folder must be writable (checked before any work)."""
    from ..dataset import DatasetStore

    DatasetStore.open(path)
    if not _writable(path):
        raise UsageError(f"{what} {path}: the dataset directory is not writable (read-only); copy it somewhere "
                         "writable first")


def check_intact(path: Path) -> None:
    """A dataset a command adds to must have no corrupt part (it would read or count it): else the error names the
    first and points at ``omnidex dataset check``, which regenerates them."""
    from ..dataset import DatasetStore
    from ..errors import DatasetError

    bad = DatasetStore.open(path).check()
    if bad:
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        raise DatasetError(f"{bad[0].path}: corrupt part: {bad[0].reason}{more}; run `omnidex dataset check {path}` "
                           "to regenerate the corrupt parts first")
