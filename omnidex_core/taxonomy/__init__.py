"""Grasp-taxonomy knowledge base: the 33 Feix grasp types with what generation and reasoning need.

Public API::

    from omnidex_core.taxonomy import load_taxonomy, get_grasp_type, feasible_types

    kb = load_taxonomy()                 # validated, cached; data/feix.yaml inside the package
    t = kb.get("prismatic 3 finger")     # or kb.get(7), kb.get("7_Prismatic_3_Finger")
    print(kb.card(7))                    # retrieval text card
    for ft in feasible_types(["thumb", "index", "middle", "ring"], "leap"):
        print(ft.type.id, ft.mapping.vf2)

See docs/taxonomy.md for the data model, the disputed-row decisions and per-hand feasibility.
"""

from __future__ import annotations

from .card import render_card
from .errors import TaxonomyDataError, TaxonomyError, UnknownGraspTypeError, UnknownHandFingersError
from .feasibility import (FeasibleType, TypeFeasibility, VFMapping, assess_types, check_hand_fingers,
                          feasible_types, infeasible_types)
from .hand_fingers import HandFingers, hand_finger_names
from .kb import TaxonomyKB, normalise_name, type_to_json
from .loader import DEFAULT_PATH, N_TYPES, clear_cache, load_taxonomy, parse_taxonomy
from .models import DigitContact, GraspType, HandProfile, LookAlike, PoseHints, SizeRange, TaxonomyFile
from .vocab import FINGERS, LINK_ROLES, PALM, REGION_KINDS, format_digits, parse_digit_range

__all__ = [
    "load_taxonomy", "parse_taxonomy", "clear_cache", "DEFAULT_PATH", "N_TYPES", "get_grasp_type",
    "TaxonomyKB", "GraspType", "DigitContact", "SizeRange", "PoseHints", "LookAlike", "HandProfile",
    "TaxonomyFile", "normalise_name", "type_to_json", "render_card",
    "VFMapping", "FeasibleType", "TypeFeasibility", "assess_types", "feasible_types", "infeasible_types",
    "check_hand_fingers", "HandFingers", "hand_finger_names",
    "TaxonomyError", "TaxonomyDataError", "UnknownGraspTypeError", "UnknownHandFingersError",
    "FINGERS", "LINK_ROLES", "REGION_KINDS", "PALM", "parse_digit_range", "format_digits",
]


def get_grasp_type(key: int | str) -> GraspType:
    """A type from the packaged knowledge base by id or name (see :meth:`TaxonomyKB.get`)."""
    return load_taxonomy().get(key)
