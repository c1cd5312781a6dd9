"""Errors raised while loading or using a hand description. All derive from ``OmniDexError``."""

from __future__ import annotations

from ..errors import OmniDexError

__all__ = ["HandError", "HandDescriptionError", "AnnotationError", "HandShapeError"]


class HandError(OmniDexError):
    """Root of hand errors."""


class HandDescriptionError(HandError):
    """The hand's URDF is missing or malformed; the message names the file, the element and its line."""


class AnnotationError(HandError):
    """The semantic annotation is invalid or names links/joints the URDF does not have; the message names the
    annotation file, the field path and the valid names."""


class HandShapeError(HandError, ValueError):
    """A tensor or joint vector given to a hand has the wrong shape (e.g. ``--q`` of the wrong length)."""
