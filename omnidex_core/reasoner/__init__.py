"""OmniDexReasoner: multi-agent grasp-semantics reasoning with swappable LMM backends.

Public API::

    from omnidex_core.reasoner import reason_dataset, classify_state, label_grasp

    run = reason_dataset("out/demo", backend="offline")        # writes the dataset's `reasoning` table
    t = classify_state(hand, asset, qpos)                       # a realised state -> coarse / Feix type (definitions)

Pieces: inputs H/O/C (:mod:`.inputs`, the contact map and vote reused from DataGen), views V (:mod:`.views`), the
affordance table (:mod:`.affordance`), the knowledge base with MiniLM retrieval (:mod:`.kb`), the written type
definitions (:mod:`.definitions`), the agents' typed I/O (:mod:`.agents`), the chain (:mod:`.pipeline`), the
backend interface (:mod:`.backend`), the response cache (:mod:`.cache`), the table (:mod:`.dataset`), the labeller
of the benchmark set (:mod:`.labeller`), the benchmark (:mod:`.bench`) and the metrics (:mod:`.metrics`).
See docs/reasoner.md.
"""

from __future__ import annotations

from .affordance import AFFORDANCE_CLASSES, PART_LABEL_AFFORDANCE, part_affordance
from .backend import AgentReply, AgentRequest, ReasoningBackend, Usage
from .cache import ResponseCache
from .dataset import REASONING_TABLE, make_backend, reason_dataset, reasoning_schema
from .definitions import DefinitionLabel, GraspState, apply_definitions, type_definitions
from .errors import BackendError, ReasonerError, ResponseInvalidError
from .inputs import GraspInputs, compute_inputs
from .pipeline import GraspReasoning, Reasoner, ReasonOptions

__all__ = ["reason_dataset", "classify_state", "classify_states", "label_grasp", "compute_inputs", "GraspInputs",
           "Reasoner", "ReasonOptions", "GraspReasoning", "ReasoningBackend", "AgentRequest", "AgentReply", "Usage",
           "ResponseCache", "REASONING_TABLE", "reasoning_schema", "make_backend", "AFFORDANCE_CLASSES",
           "PART_LABEL_AFFORDANCE", "part_affordance", "GraspState", "DefinitionLabel", "apply_definitions",
           "type_definitions", "ReasonerError", "BackendError", "ResponseInvalidError"]


def classify_states(hand, asset, qpos, chunk: int = 64) -> list[DefinitionLabel]:
    """Coarse class and Feix type of B realised hand states (qpos (B, 7 + n_dof), object frame) by the knowledge
    base's written definitions, contacts from the contact semantic map (no simulator), the inputs computed in
    batches of ``chunk``; GraspNet's ACC_GT and its refinement use it."""
    from .labeller import state_from_inputs

    qpos = [list(map(float, q)) for q in qpos]
    if not qpos:
        return []
    defs = type_definitions(hand.meta.name, hand.fingers)
    return [apply_definitions(state_from_inputs(inputs), defs)
            for i in range(0, len(qpos), chunk) for inputs in compute_inputs(hand, asset, qpos[i:i + chunk])]


def classify_state(hand, asset, qpos) -> DefinitionLabel:
    """:func:`classify_states` of one state (qpos (7 + n_dof,))."""
    return classify_states(hand, asset, [qpos])[0]


def label_grasp(hand, asset, states, sim: str = "mujoco"):
    """The labeller: close the hand in the simulator (the fc protocol's squeeze), then label the realised state by
    the definitions (:func:`omnidex_core.reasoner.labeller.label_realised`)."""
    from .labeller import label_realised

    return label_realised(hand, asset, [states], sim=sim)[0]
