"""One error root for the whole project; subpackages derive their own errors from it.

Every error a user can cause (bad config, bad file, unknown name) is an ``OmniDexError`` whose message says what
was wrong, where (file, key, field) and what would be valid. The CLI prints these as one line, no traceback.

Every ``OmniDexError`` survives pickling (an error raised in a worker process reaches the user as itself): the
root's ``__reduce__`` rebuilds the instance without calling the subclass's ``__init__``, from its ``args`` and
attributes, so a subclass with any constructor signature round-trips without code of its own.

:func:`validation_message` is the one formatter of pydantic validation errors: one line per error joined by "; ",
each naming where the value came from (a file, a flag), the key, what is allowed and what was given.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

__all__ = ["OmniDexError", "ConfigError", "UnknownNameError", "PluginUnavailableError", "PluginBuildError",
           "DatasetError", "GraspNetError", "CheckpointError", "ReasonerError", "BackendError",
           "ResponseInvalidError", "validation_message"]


def _rebuild(cls: type, args: tuple, state: dict[str, Any]) -> BaseException:
    exc = cls.__new__(cls, *args)
    BaseException.__init__(exc, *args)
    exc.__dict__.update(state)
    return exc


class OmniDexError(Exception):
    """Root of every error raised on purpose by OmniDex."""

    def __reduce__(self):
        return _rebuild, (type(self), self.args, dict(self.__dict__))

    def __str__(self) -> str:  # one message argument is the message (KeyError subclasses would quote it)
        if len(self.args) == 1 and isinstance(self.args[0], str):
            return self.args[0]
        return super().__str__()


class ConfigError(OmniDexError):
    """A stack config file or override is invalid."""


class UnknownNameError(OmniDexError, KeyError):
    """A plugin (or other named thing) was asked for by a name that is not registered."""

    def __init__(self, kind: str, name: str, available: Iterable[str], hint: str = ""):
        self.kind = kind
        self.name = name
        self.available = sorted(available)
        listed = ", ".join(self.available) if self.available else "(none installed)"
        super().__init__(f"unknown {kind} {name!r}; available: {listed}" + (f" ({hint})" if hint else ""))


class PluginUnavailableError(OmniDexError):
    """A plugin is registered but cannot run here (e.g. its optional dependency is missing)."""


class PluginBuildError(PluginUnavailableError):
    """A plugin's factory raised while building its implementation; the message names the plugin and where it
    comes from."""


class DatasetError(OmniDexError):
    """A dataset directory is missing, malformed, or written by an incompatible schema version."""


class GraspNetError(OmniDexError):
    """GraspNet input is unusable: an empty or non-finite point cloud, an empty instruction, a bad data row."""


class CheckpointError(GraspNetError):
    """A GraspNet checkpoint is missing, unreadable, or made for another hand or pose layout."""


class ReasonerError(OmniDexError):
    """Reasoner input is unusable: a bad option, a dataset without grasps, a labelled set that does not parse."""


class BackendError(ReasonerError):
    """A reasoning backend could not answer (timeouts, HTTP errors, a missing API key) after its retries."""


class ResponseInvalidError(ReasonerError):
    """A backend's answer is not JSON or does not fit the agent's schema (after the one repair request)."""


_BOUNDS = (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<="))


def _field_bounds(model: Any, loc: tuple) -> dict[str, Any]:
    """The numeric bounds (``gt``, ``ge``, ``lt``, ``le``) of the field of pydantic ``model`` at ``loc``."""
    field = None
    for part in loc:
        fields = getattr(model, "model_fields", None)
        if not fields or str(part) not in fields:
            return {}
        field = fields[str(part)]
        model = field.annotation
    out: dict[str, Any] = {}
    for meta in getattr(field, "metadata", []):
        for k, _ in _BOUNDS:
            if getattr(meta, k, None) is not None:
                out[k] = getattr(meta, k)
    return out


def _allowed(error: dict[str, Any], model: Any = None) -> str:
    """What a pydantic error says is allowed, from its context (``ge``, ``gt``, ``le``, ``lt``, ``expected``) and,
    given the ``model``, the field's whole range (pydantic names only the bound that was crossed)."""
    ctx = dict(error.get("ctx") or {})
    if model is not None and any(k in ctx for k, _ in _BOUNDS):
        ctx.update(_field_bounds(model, tuple(error.get("loc", ()))))
    bounds = [f"{sym} {ctx[k]}" for k, sym in _BOUNDS if k in ctx]
    if bounds:
        return "must be " + " and ".join(bounds)
    if "expected" in ctx:
        return f"expected {ctx['expected']}"
    return str(error.get("msg", "invalid")).removeprefix("Value error, ")


def _shown(value: Any, limit: int = 60) -> str:
    """A short repr of a rejected value (an array by its shape, a long value cut)."""
    shape = getattr(value, "shape", None)
    if shape is not None and len(shape) > 0:
        return f"an array of shape {tuple(shape)}"
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def validation_message(exc: Any, source: Any, allowed_keys: Any = None, model: Any = None) -> str:
    """One line for a pydantic ``ValidationError``: ``SOURCE: KEY: WHAT IS ALLOWED (got VALUE)`` per error,
    joined by "; ".

    ``source`` names where the values came from (a file, a flag such as ``--optim``), or is a function of an
    error's location giving that; ``allowed_keys(loc)``, when given, lists the keys valid at an unknown key's
    place (``loc`` the error's location); ``model``, the pydantic model validated, lets a bound error name the
    field's whole range."""
    lines = []
    where = source if callable(source) else (lambda loc: source)
    for e in exc.errors():
        key = ".".join(str(p) for p in e.get("loc", ())) or "value"
        source = where(tuple(e.get("loc", ())))
        if e.get("type") == "extra_forbidden":
            keys = allowed_keys(tuple(e["loc"])) if allowed_keys else []
            lines.append(f"{source}: unknown key {key!r}" + (f"; allowed keys: {', '.join(keys)}" if keys else ""))
        elif e.get("type") == "missing":
            lines.append(f"{source}: {key}: a value is required")
        else:
            lines.append(f"{source}: {key}: {_allowed(e, model)} (got {_shown(e.get('input'))})")
    return "; ".join(lines) if lines else f"{source}: invalid"
