"""Shared CLI plumbing: the per-invocation state, JSON output, one-line errors."""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


import typer
from rich.console import Console
from typer.core import TyperGroup

from ..errors import OmniDexError

__all__ = ["State", "state", "print_json", "console", "err_console", "ErrorReportingGroup"]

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


def state(ctx: typer.Context) -> State:
    root = ctx.find_root()
    if root.obj is None:
        root.obj = State()
    return root.obj


def print_json(data: Any) -> None:
    """Plain JSON on stdout (no rich markup), stable key order as built."""
    sys.stdout.write(json.dumps(data, indent=2, default=str) + "\n")
    sys.stdout.flush()


class ErrorReportingGroup(TyperGroup):
    """Root group: an ``OmniDexError`` anywhere below becomes one line on stderr and exit status 2."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except OmniDexError as exc:
            from rich.markup import escape

            err_console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
            raise typer.Exit(2) from None
