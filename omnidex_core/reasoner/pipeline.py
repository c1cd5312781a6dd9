"""The reasoning chain for one grasp: inputs -> agents -> one ``reasoning`` row.

``multi`` (the default) runs the interaction agent, then the taxonomy agent (retrieval over the knowledge base when
``rag``, step-by-step reasoning when ``cot``), then the descriptor; ``single`` asks everything in one request (the
paper's pi_single). The ablation switches (``vision``, ``fingers``, ``contact``, ``affordance``) drop an input from
every request: without ``affordance`` the object's part labels and the vote a* are not shown; without ``contact``
the contact map; without ``fingers`` the joint configuration, flexion and aperture; without ``vision`` the views.

Faults: a backend that cannot answer (after its retries) or an answer that is not JSON / does not fit the schema
after one repair request ends the grasp as failed, its reason in the row's ``error``; nothing is defaulted.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import BackendError, ResponseInvalidError
from .agents import (AGENTS, DescriptorInput, InteractionInput, RetrievedDoc, SingleInput, TaxonomyInput, TypeChoice,
                     prompt_for)
from .backend import AgentReply, AgentRequest, ReasoningBackend, Usage
from .cache import ResponseCache, request_key
from .inputs import GraspInputs
from .kb import KnowledgeBase, knowledge_base

__all__ = ["ReasonOptions", "GraspReasoning", "Reasoner", "retrieval_query"]


class ReasonOptions(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    agents: Literal["multi", "single"] = "multi"
    vision: bool = True
    fingers: bool = True
    contact: bool = True
    affordance: bool = True
    cot: bool = True
    rag: bool = True
    k: int = Field(24, ge=1, description="documents retrieved (RAG)")

    def label(self) -> str:
        if self.agents == "single":
            return "single"
        off = [n for n in ("vision", "fingers", "contact", "affordance") if not getattr(self, n)]
        extras = [n for n, on in (("cot", self.cot), ("rag", self.rag)) if on]
        return "multi" + "".join(f"-no-{n}" for n in off) + "".join(f"+{e}" for e in extras)


class GraspReasoning(BaseModel):
    """One row of the ``reasoning`` table (see :mod:`.dataset` for the Parquet schema)."""

    grasp_id: str
    backend: str
    model: str
    agents: str
    coarse: str | None = None
    feix_id: int | None = None
    feix_name: str | None = None
    contact_fingers: list[str] = Field(default_factory=list)
    contact_links: list[str] = Field(default_factory=list)
    palm_contact: bool | None = None
    flexion: list[float] = Field(default_factory=list)
    affordance: str | None = None
    part: str | None = None
    human_like: bool | None = None
    descriptions: list[str] = Field(default_factory=list)
    latency_s: float = 0.0
    error: str | None = None
    chain: dict[str, Any] = Field(default_factory=dict, exclude=True)


@dataclass
class Reasoner:
    backend: ReasoningBackend
    options: ReasonOptions = field(default_factory=ReasonOptions)
    cache: ResponseCache | None = None
    views: Callable[[GraspInputs], list[bytes]] | None = None
    usage: Usage = field(default_factory=Usage)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    # -- one request with cache, validation and one repair -------------------------------------------------------
    def _ask(self, agent: str, payload: BaseModel, images: list[bytes], chain: dict[str, Any]) -> BaseModel:
        spec = AGENTS[agent]
        system, user = prompt_for(agent, payload)
        req = AgentRequest(agent, system, user, payload, spec.schema(), images)
        reply = self._complete(req)
        try:
            return self._validate(spec, reply)
        except ResponseInvalidError as exc:
            if not self.backend.repairable:
                raise
            fix = AgentRequest(agent, system, user + f"\n\nYour previous answer was invalid ({exc}). Answer again "
                               "with one JSON object that follows the schema exactly.", payload, spec.schema(), images,
                               repair_of=reply.text)
            chain.setdefault("repairs", []).append({"agent": agent, "reason": str(exc)})
            try:
                return self._validate(spec, self._complete(fix))
            except ResponseInvalidError as exc2:
                raise ResponseInvalidError(f"{agent}: invalid answer after one repair request: {exc2}") from None

    def _complete(self, req: AgentRequest) -> AgentReply:
        key = None
        if self.cache is not None and self.backend.cacheable:
            key = request_key(self.backend, req)
            hit = self.cache.get(key)
            if hit is not None:
                with self._lock:
                    self.usage.cached += 1
                return hit
        reply = self.backend.complete(req)
        with self._lock:  # --workers: requests of one unit run in threads
            self.usage.add(reply.usage)
        if key is not None and reply.data is not None:
            self.cache.put(key, reply)
        return reply

    @staticmethod
    def _validate(spec, reply: AgentReply) -> BaseModel:
        if reply.data is None:
            raise ResponseInvalidError(f"not a JSON object: {reply.text[:120]!r}")
        try:
            return spec.output.model_validate(reply.data)
        except ValidationError as exc:
            first = exc.errors()[0]
            where = ".".join(str(x) for x in first.get("loc", ())) or "(root)"
            raise ResponseInvalidError(f"schema mismatch at {where}: {first.get('msg')}") from None

    # -- the chain -------------------------------------------------------------------------------------------------
    def reason(self, inputs: GraspInputs) -> GraspReasoning:
        o = self.options
        t0 = time.perf_counter()
        row = GraspReasoning(grasp_id=inputs.grasp_id, backend=self.backend.name, model=self.backend.model,
                             agents=o.label())
        chain: dict[str, Any] = {}
        try:
            images = self.views(inputs) if (self.views and o.vision and self.backend.vision) else []
            obj = inputs.object if o.affordance else inputs.object.model_copy(update={"parts": []})
            contact = None
            if o.contact:
                contact = inputs.contact if o.affordance else inputs.contact.model_copy(update={
                    "part_points": {}, "link_parts": {}, "vote_part": "", "vote_affordance": "None"})
            hand = inputs.hand if o.fingers else None
            kb = knowledge_base(inputs.hand.name, inputs.hand.fingers)
            choices = [TypeChoice(feix_id=d.type.id, name=d.type.name, coarse=d.type.coarse,
                                  opposition=d.type.opposition) for d in kb.definitions]
            if o.agents == "single":
                retrieved = self._retrieve(kb, inputs, hand, contact, None) if o.rag else []
                pay = SingleInput(hand_name=inputs.hand.name, hand=hand, hand_fingers=inputs.hand.fingers, object=obj, contact=contact,
                                  choices=choices, retrieved=retrieved, n_views=len(images))
                out = self._ask("single", pay, images, chain)
                chain["single"] = out.model_dump()
                self._fill(row, out, out, out.descriptions, inputs)
            else:
                ia = self._ask("interaction", InteractionInput(hand=hand, hand_fingers=inputs.hand.fingers, object=obj,
                                                               contact=contact, n_views=len(images)), images, chain)
                chain["interaction"] = ia.model_dump()
                retrieved = self._retrieve(kb, inputs, hand, contact, ia) if o.rag else []
                chain["retrieved"] = [r.model_dump() for r in retrieved]
                ta = self._ask("taxonomy", TaxonomyInput(hand_name=inputs.hand.name,
                                                         hand_fingers=inputs.hand.fingers, object=obj, interaction=ia, hand=hand, contact=contact,
                                                         choices=choices, retrieved=retrieved, cot=o.cot,
                                                         n_views=len(images)), images, chain)
                chain["taxonomy"] = ta.model_dump()
                da = self._ask("descriptor", DescriptorInput(object=obj, interaction=ia, taxonomy=ta), [], chain)
                chain["descriptor"] = da.model_dump()
                self._fill(row, ia, ta, da.descriptions, inputs)
                row.human_like = bool(ia.human_like and ta.definition_fit)
        except (BackendError, ResponseInvalidError) as exc:
            row.error = str(exc) or type(exc).__name__
        row.latency_s = time.perf_counter() - t0
        row.chain = chain
        return row

    @staticmethod
    def _fill(row: GraspReasoning, ia, ta, descriptions: list[str], inputs: GraspInputs) -> None:
        row.coarse, row.feix_id, row.feix_name = ta.coarse, int(ta.feix_id), ta.feix_name
        row.contact_fingers = [f for f in inputs.hand.fingers if f in set(ia.contact_fingers)]
        row.contact_links = list(dict.fromkeys(ia.contact_links))
        row.palm_contact = bool(ia.palm_contact)
        row.flexion = [float(ia.flexion.get(f, 0.0)) for f in inputs.hand.fingers]
        row.affordance, row.part = ia.affordance, ia.part
        row.human_like = bool(ia.human_like)
        row.descriptions = list(descriptions)

    def _retrieve(self, kb: KnowledgeBase, inputs: GraspInputs, hand, contact, ia) -> list[RetrievedDoc]:
        sims = kb.similarities(retrieval_query(inputs, hand, contact, ia))
        palm = ia.palm_contact if ia is not None else (contact.palm_contact if contact is not None else None)
        digits = set(ia.contact_fingers) if ia is not None else (set(contact.fingers) if contact is not None else None)
        types = kb.retrieve(sims, k=self.options.k, kinds=("type",),
                            where=lambda d: kb.type_mismatches(d, palm, digits))
        got = {d.feix_ids[0] for d, _ in types}
        rules = [(d, s) for d, s in kb.retrieve(sims, k=len(kb.documents), kinds=("rule",))
                 if set(d.feix_ids) <= got][: self.options.k]
        return [RetrievedDoc(doc_id=d.doc_id, text=d.text, score=round(s, 4)) for d, s in types + rules]


def retrieval_query(inputs: GraspInputs, hand, contact, ia) -> str:
    """The query q built from what the agents were shown, in the documents' own words."""
    parts = []
    palm = ia.palm_contact if ia is not None else (contact.palm_contact if contact else None)
    fingers = ia.contact_fingers if ia is not None else (contact.fingers if contact else [])
    if palm is not None:
        parts.append("palm in contact" if palm else "no palm contact")
    if contact is not None:
        parts.append("Contacts: " + "; ".join(f"{f}: {'/'.join(contact.roles.get(f, []))} "
                                              f"{'/'.join(contact.regions.get(f, []))}" for f in fingers))
    elif fingers:
        parts.append("Contacts: " + ", ".join(fingers))
    if hand is not None:
        fl = [hand.flexion[f] for f in fingers if f != "thumb" and f in hand.flexion]
        if fl:
            m = sum(fl) / len(fl)
            level = "extended" if m < 0.2 else "slight" if m < 0.4 else "medium" if m < 0.65 else "strong"
            parts.append(f"fingers {level}ly flexed")
        parts.append(f"thumb {'abducted' if hand.thumb_abducted else 'adducted'}")
    size = inputs.object.size_mm
    if contact is not None and contact.vote_part:
        size = next((p.size_mm for p in inputs.object.parts if p.name == contact.vote_part), size)
    parts.append(f"Object {inputs.object.category} part size {size[0]:.0f} mm")
    return ". ".join(parts)
