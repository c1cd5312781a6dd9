"""Errors of the reasoner (re-exported from :mod:`omnidex_core.errors`, where they are defined once)."""

from ..errors import BackendError, ReasonerError, ResponseInvalidError

__all__ = ["ReasonerError", "BackendError", "ResponseInvalidError"]
