"""Plugin discovery and the registry of named implementations per kind.

Discovery loads every entry point in the group ``omnidex`` (built-in plugins included), registers each module
with a pluggy ``PluginManager``, then calls the ``register_<kind>`` hooks with a callback that records
``PluginEntry`` rows. Nothing heavy is imported: a plugin declares the modules it ``requires`` and availability is
checked with ``importlib.util.find_spec``. A module that fails to import is recorded as a ``LoadFailure`` with
its original error; discovery itself never raises.

``OMNIDEX_PLUGINS`` is an allow-list of entry-point names (comma-separated; empty = load none) for when a broken
plugin gets in the way.
"""

from __future__ import annotations

import importlib.metadata as md
import importlib.util
import os
import threading
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import pluggy

from . import hookspecs
from .errors import OmniDexError, PluginBuildError, PluginUnavailableError, UnknownNameError
from .hookspecs import KINDS, PROJECT

__all__ = [
    "PluginEntry",
    "LoadFailure",
    "PluginRegistry",
    "registry",
    "reset_registry",
    "ENTRY_POINT_GROUP",
    "ALLOWLIST_ENV",
]

ENTRY_POINT_GROUP = PROJECT
ALLOWLIST_ENV = "OMNIDEX_PLUGINS"

# Singular nouns for messages ("unknown hand 'foo'").
_SINGULAR = {"hands": "hand", "sims": "simulator", "llms": "reasoning backend", "encoders": "encoder",
             "objects": "object source"}


def kind_noun(kind: str) -> str:
    return _SINGULAR.get(kind, kind)


@dataclass(frozen=True)
class PluginEntry:
    """One registered implementation: a name within a kind, and where it comes from."""

    kind: str
    name: str
    factory: Callable[..., Any] = field(repr=False, compare=False)
    plugin: str  # the pluggy plugin (entry point / module) that registered it
    distribution: str | None  # the installed distribution providing it, None for in-process plugins
    version: str | None
    requires: tuple[str, ...] = ()
    extra: str | None = None
    description: str = ""
    aliases: tuple[str, ...] = ()

    @property
    def missing(self) -> tuple[str, ...]:
        """Required top-level modules that cannot be found."""
        out = []
        for mod in self.requires:
            top = mod.split(".")[0]
            try:
                found = importlib.util.find_spec(top) is not None
            except (ImportError, ValueError):
                found = False
            if not found:
                out.append(mod)
        return tuple(out)

    @property
    def available(self) -> bool:
        return not self.missing

    @property
    def reason(self) -> str | None:
        """Why the plugin cannot run here, with the command that fixes it; None when available."""
        missing = self.missing
        if not missing:
            return None
        what = ", ".join(missing)
        verb = "is" if len(missing) == 1 else "are"
        hint = f"pip install omnidex[{self.extra}]" if self.extra else f"pip install {' '.join(missing)}"
        return f"{what} {verb} not installed: {hint}"

    def create(self, **kwargs: Any) -> Any:
        """Instantiate the implementation (imports its heavy dependencies now)."""
        if not self.available:
            raise PluginUnavailableError(f"{kind_noun(self.kind)} {self.name!r} is unavailable: {self.reason}")
        try:
            return self.factory(**kwargs)
        except ImportError as exc:  # a dependency not declared in ``requires``
            raise PluginUnavailableError(
                f"{kind_noun(self.kind)} {self.name!r} (plugin {self.plugin}) failed to import: {exc}"
            ) from exc
        except PluginUnavailableError:
            raise
        except Exception as exc:  # a broken plugin: name it, on one line
            what = f"{type(exc).__name__}: {exc}" if not isinstance(exc, OmniDexError) else str(exc)
            what = " ".join(what.split())
            raise PluginBuildError(f"{kind_noun(self.kind)} plugin {self.name!r} ({self.origin}) failed to build: "
                                   f"{what}") from exc

    @property
    def origin(self) -> str:
        """Where the implementation comes from, for messages: its distribution, else its in-process plugin."""
        if self.distribution:
            return f"distribution {self.distribution}" + (f" {self.version}" if self.version else "")
        return f"in-process plugin {self.plugin}"

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "name": self.name,
            "aliases": list(self.aliases),
            "plugin": self.plugin,
            "distribution": self.distribution,
            "version": self.version,
            "description": self.description,
            "available": self.available,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class LoadFailure:
    """A plugin module that could not be loaded or registered, with the original error."""

    plugin: str
    distribution: str | None
    error: str

    def to_json(self) -> dict[str, Any]:
        return {"plugin": self.plugin, "distribution": self.distribution, "error": self.error}


class PluginRegistry:
    """All plugin entries by kind, plus the failures met while discovering them."""

    def __init__(self, pm: pluggy.PluginManager, sources: dict[str, tuple[str | None, str | None]] | None = None,
                 failures: Iterable[LoadFailure] = ()):
        self.pm = pm
        self.failures: list[LoadFailure] = list(failures)
        self._entries: dict[str, dict[str, PluginEntry]] = {k: {} for k in KINDS}
        self._aliases: dict[str, dict[str, str]] = {k: {} for k in KINDS}
        self._shared: dict[tuple[str, str], Any] = {}
        sources = sources or {}
        for kind, hook_name in KINDS.items():
            caller = getattr(pm.hook, hook_name)
            # Call implementations one by one so each entry knows which plugin registered it.
            for impl in caller.get_hookimpls():  # registration order: the first name registered wins
                dist, ver = sources.get(impl.plugin_name, (None, None))
                register = self._make_register(kind, impl.plugin_name, dist, ver)
                try:
                    impl.function(**{arg: register for arg in impl.argnames})
                except Exception as exc:  # a broken plugin must not break discovery
                    self.failures.append(LoadFailure(impl.plugin_name, dist, f"{hook_name} raised {exc!r}"))

    def _make_register(self, kind: str, plugin: str, dist: str | None, ver: str | None) -> Callable[..., None]:
        def register(name: str, factory: Callable[..., Any], *, requires: Sequence[str] = (),
                     extra: str | None = None, description: str = "", aliases: Sequence[str] = ()) -> None:
            existing = self._entries[kind].get(name) or self._entries[kind].get(self._aliases[kind].get(name, ""))
            if existing is not None:
                self.failures.append(LoadFailure(
                    plugin, dist,
                    f"{kind_noun(kind)} {name!r} already registered by {existing.plugin}; this one is ignored"))
                return
            entry = PluginEntry(kind, name, factory, plugin, dist, ver, tuple(requires), extra, description,
                                tuple(aliases))
            self._entries[kind][name] = entry
            for alias in aliases:
                self._aliases[kind].setdefault(alias, name)

        return register

    # -- queries ---------------------------------------------------------------------------------------------
    @property
    def kinds(self) -> list[str]:
        return list(KINDS)

    def entries(self, kind: str) -> list[PluginEntry]:
        self._check_kind(kind)
        return sorted(self._entries[kind].values(), key=lambda e: e.name)

    def names(self, kind: str) -> list[str]:
        return [e.name for e in self.entries(kind)]

    def has(self, kind: str, name: str) -> bool:
        self._check_kind(kind)
        return name in self._entries[kind] or name in self._aliases[kind]

    def get(self, kind: str, name: str) -> PluginEntry:
        self._check_kind(kind)
        name = self._aliases[kind].get(name, name)
        try:
            return self._entries[kind][name]
        except KeyError:
            raise UnknownNameError(kind_noun(kind), name, self._entries[kind], hint=self.allowlist_hint()) from None

    def allowlist_hint(self) -> str:
        """What ``$OMNIDEX_PLUGINS`` leaves out, when it is set (for messages about a missing name)."""
        allow = _allowlist()
        if allow is None:
            return ""
        return f"${ALLOWLIST_ENV}={os.environ.get(ALLOWLIST_ENV, '')!r} loads only the plugins it names"

    def create(self, kind: str, name: str, **kwargs: Any) -> Any:
        return self.get(kind, name).create(**kwargs)

    def shared(self, kind: str, name: str) -> Any:
        """One instance per (kind, name) for this registry's lifetime (e.g. a hand model reused by a worker)."""
        key = (kind, self.get(kind, name).name)
        if key not in self._shared:
            self._shared[key] = self.create(kind, name)
        return self._shared[key]

    def _check_kind(self, kind: str) -> None:
        if kind not in KINDS:
            raise UnknownNameError("plugin kind", kind, KINDS)

    def to_json(self) -> dict[str, Any]:
        """The documented ``omnidex plugins --json`` shape (see docs/cli-json.md)."""
        return {
            "schema": 1,
            "kinds": {k: [e.to_json() for e in self.entries(k)] for k in KINDS},
            "failures": [f.to_json() for f in self.failures],
        }


def new_plugin_manager() -> pluggy.PluginManager:
    pm = pluggy.PluginManager(PROJECT)
    pm.add_hookspecs(hookspecs)
    return pm


def _allowlist() -> set[str] | None:
    raw = os.environ.get(ALLOWLIST_ENV)
    if raw is None:
        return None
    return {p.strip() for p in raw.split(",") if p.strip()}


def discover(extra_plugins: Iterable[object] = (), *, load_entrypoints: bool = True) -> PluginRegistry:
    """Build a registry from entry points (group ``omnidex``) and, for tests and embedding, extra plugin objects."""
    pm = new_plugin_manager()
    sources: dict[str, tuple[str | None, str | None]] = {}
    failures: list[LoadFailure] = []
    if load_entrypoints:
        allow = _allowlist()
        seen: set[str] = set()
        # Built-in plugins (this distribution) first, so their names win over a third party's duplicates.
        eps = sorted(md.entry_points(group=ENTRY_POINT_GROUP),
                     key=lambda e: (e.dist is None or e.dist.name != "omnidex", e.name))
        for ep in eps:
            dist = ep.dist.name if ep.dist is not None else None
            ver = ep.dist.version if ep.dist is not None else None
            if ep.name in seen or (allow is not None and ep.name not in allow):
                continue
            seen.add(ep.name)
            try:
                module = ep.load()
                pm.register(module, name=ep.name)
            except Exception as exc:  # report, never crash discovery
                failures.append(LoadFailure(ep.name, dist, f"{type(exc).__name__}: {exc}"))
                continue
            sources[ep.name] = (dist, ver)
        if allow:
            known = sorted({ep.name for ep in eps})
            for name in sorted(allow - set(known)):
                failures.append(LoadFailure(name, None, f"${ALLOWLIST_ENV} names {name!r}, which no installed plugin "
                                                        f"has; installed: {', '.join(known) or '(none)'}"))
    for obj in extra_plugins:
        pm.register(obj)
    return PluginRegistry(pm, sources, failures)


_lock = threading.Lock()
_registry: PluginRegistry | None = None


def registry() -> PluginRegistry:
    """The process-wide registry, discovered once on first use."""
    global _registry
    with _lock:
        if _registry is None:
            _registry = discover()
        return _registry


def reset_registry(value: PluginRegistry | None = None) -> None:
    """Forget (or replace, for tests) the process-wide registry."""
    global _registry
    with _lock:
        _registry = value
