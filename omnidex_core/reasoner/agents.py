"""The agents' typed I/O: for each agent one pydantic input, one pydantic output (its JSON schema is what a backend
must answer with) and one prompt. The chain follows the paper: hand-object interaction -> taxonomy (scene ->
affordance -> contact type -> coarse -> fine, with retrieval) -> descriptor; ``single`` does it all in one step.

An input holds exactly what the backend is shown: the prompt is the input's JSON under the agent's instructions,
so an ablation that drops an input (``--no-contact``) drops it from both the text and the structured payload the
offline backend reads.
"""

from __future__ import annotations

import json
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from .affordance import AffordanceClass
from .inputs import ContactInfo, HandInfo, ObjectInfo

__all__ = ["InteractionInput", "InteractionOutput", "RetrievedDoc", "TaxonomyInput", "TaxonomyOutput",
           "DescriptorInput", "DescriptorOutput", "SingleInput", "SingleOutput", "AGENTS", "AgentSpec", "prompt_for",
           "TypeChoice"]

Coarse = Literal["power", "intermediate", "precision"]
Opposition = Literal["palm", "pad", "side"]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Out(BaseModel):
    model_config = ConfigDict(extra="forbid")


class TypeChoice(_In):
    """One grasp type the hand can perform, as every taxonomy prompt lists it (the answer's choices)."""

    feix_id: int
    name: str
    coarse: Coarse
    opposition: Opposition


class InteractionInput(_In):
    hand: HandInfo | None = Field(None, description="H (None without finger info)")
    hand_fingers: list[str]
    object: ObjectInfo
    contact: ContactInfo | None = Field(None, description="C (None without contact info)")
    n_views: int = 0


class InteractionOutput(_Out):
    affordance: AffordanceClass
    part: str = Field(description="the object part the hand holds")
    object_description: str
    contact_fingers: list[str]
    contact_links: list[str]
    palm_contact: bool
    flexion: dict[str, float] = Field(description="finger -> 0..1")
    human_like: bool
    contact_check: str = Field(description="whether the computed contact map agrees with what is seen, and why")


class RetrievedDoc(_In):
    doc_id: str
    text: str
    score: float


class TaxonomyInput(_In):
    hand_name: str
    hand_fingers: list[str]
    object: ObjectInfo
    interaction: InteractionOutput
    hand: HandInfo | None = None
    contact: ContactInfo | None = None
    choices: list[TypeChoice]
    retrieved: list[RetrievedDoc] = Field(default_factory=list, description="RAG: knowledge-base documents")
    cot: bool = True
    n_views: int = 0


class TaxonomyOutput(_Out):
    scene: str = ""
    affordance_reasoning: str = ""
    contact_type: Opposition
    coarse: Coarse
    feix_id: int
    feix_name: str
    definition_fit: bool = Field(description="the grasp meets every clause of the chosen type's definition")
    reasoning: str = ""


class DescriptorInput(_In):
    object: ObjectInfo
    interaction: InteractionOutput
    taxonomy: TaxonomyOutput
    n: int = 3


class DescriptorOutput(_Out):
    descriptions: list[str] = Field(min_length=3)


class SingleInput(_In):
    hand_name: str
    hand: HandInfo | None = None
    hand_fingers: list[str]
    object: ObjectInfo
    contact: ContactInfo | None = None
    choices: list[TypeChoice]
    retrieved: list[RetrievedDoc] = Field(default_factory=list)
    n_views: int = 0


class SingleOutput(_Out):
    affordance: AffordanceClass
    part: str
    contact_fingers: list[str]
    contact_links: list[str]
    palm_contact: bool
    flexion: dict[str, float]
    human_like: bool
    coarse: Coarse
    feix_id: int
    feix_name: str
    descriptions: list[str] = Field(min_length=3)


class AgentSpec(BaseModel):
    model_config = ConfigDict(arbitrary_types_allowed=True, frozen=True)
    name: str
    input: Any
    output: Any
    prompt: str

    def schema(self) -> dict[str, Any]:
        return _schema(self.output)


_COMMON = ("You analyse a robot-hand grasp of an object. The inputs are JSON: H (hand: fingers, links, joint "
           "positions, per-finger flexion 0..1, thumb opposition, aperture), O (object: name, category, size, parts "
           "with affordance classes), C (contact: for each hand link the object samples within delta of it, the "
           "fingers, phalanges and surface kinds touching, palm contact, the parts touched and the vote a*), and "
           "possibly images of the scene. Missing inputs are null. Answer with one JSON object that follows the "
           "schema exactly; no prose outside it.")

AGENTS: dict[str, AgentSpec] = {
    "interaction": AgentSpec(name="interaction", input=InteractionInput, output=InteractionOutput, prompt=(
        _COMMON + " Task: hand-object interaction. Give the functional affordance class of the grasp (one of the "
        "16), the part held, a one-sentence object description, the fingers and links in contact, palm contact, "
        "each finger's flexion, whether the grasp is human-like (the thumb or palm opposes the fingers, at least "
        "two digits hold), and check the computed contact map against the scene.")),
    "taxonomy": AgentSpec(name="taxonomy", input=TaxonomyInput, output=TaxonomyOutput, prompt=(
        _COMMON + " Task: grasp taxonomy. Pick the Feix type from `choices`. Use the retrieved knowledge-base "
        "documents (type descriptions, definitions and the rules that tell look-alike types apart). When `cot` is "
        "true, reason step by step in this order and write each step: the scene, the affordance, the contact type "
        "(palm / pad / side opposition), the coarse class, then the fine type.")),
    "descriptor": AgentSpec(name="descriptor", input=DescriptorInput, output=DescriptorOutput, prompt=(
        _COMMON + " Task: write `n` varied one-sentence descriptions of the grasp, each naming the part held, the "
        "fingers used, the grasp type and a task, e.g. 'Two fingertips pinch the narrow handle, a precision grasp "
        "for fine manipulation.'")),
    "single": AgentSpec(name="single", input=SingleInput, output=SingleOutput, prompt=(
        _COMMON + " Task: in one answer give the affordance class, the part held, the contact fingers and links, "
        "palm contact, flexion, human-likeness, the coarse class and the Feix type (from `choices`), and three "
        "varied descriptions.")),
}


_SCHEMAS: dict[type, dict[str, Any]] = {}
_SCHEMA_TEXT: dict[str, str] = {}


def _schema(model: type) -> dict[str, Any]:
    if model not in _SCHEMAS:
        _SCHEMAS[model] = model.model_json_schema()
    return _SCHEMAS[model]


def prompt_for(agent: str, payload: BaseModel) -> tuple[str, str]:
    """(system, user) text of one request."""
    spec = AGENTS[agent]
    if agent not in _SCHEMA_TEXT:
        _SCHEMA_TEXT[agent] = json.dumps(spec.schema(), sort_keys=True, separators=(',', ':'))
    user = (f"Inputs:\n{payload.model_dump_json()}\n\nAnswer schema:\n{_SCHEMA_TEXT[agent]}")
    return spec.prompt, user
