"""One error root for the whole project; subpackages derive their own errors from it.

Every error a user can cause (bad config, bad file, unknown name) is an ``OmniDexError`` whose message says what
was wrong, where (file, key, field) and what would be valid. The CLI prints these as one line, no traceback.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["OmniDexError", "ConfigError", "UnknownNameError", "PluginUnavailableError", "DatasetError"]


class OmniDexError(Exception):
    """Root of every error raised on purpose by OmniDex."""


class ConfigError(OmniDexError):
    """A stack config file or override is invalid."""


class UnknownNameError(OmniDexError, KeyError):
    """A plugin (or other named thing) was asked for by a name that is not registered."""

    def __init__(self, kind: str, name: str, available: Iterable[str]):
        self.kind = kind
        self.name = name
        self.available = sorted(available)
        listed = ", ".join(self.available) if self.available else "(none installed)"
        super().__init__(f"unknown {kind} {name!r}; available: {listed}")

    def __str__(self) -> str:  # KeyError would quote the message
        return self.args[0]


class PluginUnavailableError(OmniDexError):
    """A plugin is registered but cannot run here (e.g. its optional dependency is missing)."""


class DatasetError(OmniDexError):
    """A dataset directory is missing, malformed, or written by an incompatible schema version."""
