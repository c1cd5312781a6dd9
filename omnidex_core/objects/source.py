"""``ObjectSource``: the interface an objects plugin implements (list names, load one by name)."""

from __future__ import annotations

from abc import ABC, abstractmethod

from .asset import ObjectAsset
from .errors import ObjectNotFoundError

__all__ = ["ObjectSource", "find_object"]


class ObjectSource(ABC):
    """A collection of named objects. Loading a name always gives the same object."""

    #: the plugin name it is registered under (set by the plugin)
    name: str = ""

    @abstractmethod
    def names(self) -> list[str]:
        """The names this source lists (sorted)."""

    @abstractmethod
    def load(self, name: str) -> ObjectAsset:
        """The object called ``name``; raises ``ObjectNotFoundError`` (listing some valid names) if unknown."""

    def has(self, name: str) -> bool:
        return name in self.names()

    def __iter__(self):
        for n in self.names():
            yield self.load(n)

    def _not_found(self, name: str) -> ObjectNotFoundError:
        names = self.names()
        shown = ", ".join(names[:12]) + (f", ... ({len(names)} in all)" if len(names) > 12 else "")
        return ObjectNotFoundError(f"object source {self.name!r} has no object {name!r}; available: "
                                   f"{shown or '(none)'}")


def find_object(name: str, source: str | None = None, registry=None, preferred: str | None = None) -> ObjectAsset:
    """Load ``name`` from object source ``source`` (a plugin name), else from the first source that has it.

    Sources are searched in the order: ``preferred`` (e.g. the config's ``objects``), then the others by name.
    """
    from ..plugins import registry as _registry

    reg = registry or _registry()
    if source is not None:
        return reg.create("objects", source).load(name)
    order = reg.names("objects")
    if preferred in order:
        order.remove(preferred)
        order.insert(0, preferred)
    tried = []
    for src_name in order:
        entry = reg.get("objects", src_name)
        if not entry.available:
            continue
        src = entry.create()
        if src.has(name):
            return src.load(name)
        tried.append(src_name)
    raise ObjectNotFoundError(f"no object {name!r} in object sources {', '.join(tried) or '(none)'}; "
                              f"see `omnidex objects list`")
