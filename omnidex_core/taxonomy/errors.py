"""Errors of the taxonomy knowledge base; all derive from ``OmniDexError``."""

from __future__ import annotations

from collections.abc import Iterable

from ..errors import OmniDexError, UnknownNameError

__all__ = ["TaxonomyError", "TaxonomyDataError", "UnknownGraspTypeError", "UnknownHandFingersError"]


class TaxonomyError(OmniDexError):
    """Root of the taxonomy subpackage's errors."""


class TaxonomyDataError(TaxonomyError):
    """The knowledge-base data file is malformed; the message names the file and the field path."""

    def __init__(self, path: object, problems: Iterable[str]):
        self.path = str(path)
        self.problems = list(problems)
        listed = "; ".join(self.problems)
        super().__init__(f"{self.path}: {listed}")


class UnknownGraspTypeError(TaxonomyError, UnknownNameError):
    """A grasp type asked for by an id or name that the knowledge base does not have."""

    def __init__(self, name: object, available: Iterable[str]):
        self.kind = "grasp type"
        self.name = str(name)
        self.available = list(available)  # kept in id order, not sorted
        Exception.__init__(self, f"unknown grasp type {str(name)!r}; valid ids and names: "
                                 + ", ".join(self.available))


class UnknownHandFingersError(TaxonomyError):
    """A hand's finger list uses names outside the vocabulary, or a hand name has no known finger list."""
