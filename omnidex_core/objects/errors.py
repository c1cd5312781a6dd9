"""Errors of the objects subpackage (all derive from ``OmniDexError``)."""

from __future__ import annotations

from ..errors import OmniDexError

__all__ = ["ObjectError", "ObjectImportError", "ObjectNotFoundError"]


class ObjectError(OmniDexError):
    """An object asset is malformed (shapes, labels, parts) or an operation on it cannot be done."""


class ObjectImportError(ObjectError):
    """A user mesh or label file cannot be imported; the message names the file and what is wrong."""


class ObjectNotFoundError(ObjectError, KeyError):
    """No object source has an object of that name."""

    def __str__(self) -> str:  # KeyError would quote the message
        return self.args[0]
