"""The offline backend's reasoning, one method per agent, from the request's payload only.

Interaction: contact fingers and links from C (the links within delta of the object's collision surface); without
C, fingers guessed from their flexion. The affordance is the class of the part touched (the part most links touch
at their contact points, ties: the deepest contact's; :func:`omnidex_core.reasoner.contacts.touched_part`, the
labeller's rule too), the vote a* when no link touches; without affordance info, the object's main body's class.
Human-likeness: the thumb or palm opposes, two digits hold.

Taxonomy (chain of thought in the paper's order): the contact type from C (palm contact -> palm opposition; the
thumb adducted against an index touching with its side -> side; else pad), the coarse class from it, then the fine
type: each candidate whose knowledge-base document was retrieved is scored by a soft cost of how far the
observations are from its document (palm, digits, thumb, phalanges, flexion band, size range, part shape); the two
best are then compared by the look-alike rule between them (when retrieved) on that rule's criteria only.
Candidates without a retrieved document are known by their name, coarse class and opposition only. Without CoT
there is no contact-type / coarse step: one flat choice over every candidate. This is not the labeller
(:mod:`omnidex_core.reasoner.labeller`): the labeller applies the definitions' hard clauses to the simulator's
contacts after the squeeze; this reads the contact map of the stored state and scores softly.
"""

from __future__ import annotations

import hashlib
import math

from omnidex_core.reasoner.affordance import AFFORDANCE_TASKS, category_prior
from omnidex_core.reasoner.agents import (DescriptorInput, DescriptorOutput, InteractionInput, InteractionOutput,
                                          SingleInput, SingleOutput, TaxonomyInput, TaxonomyOutput)
from omnidex_core.reasoner.backend import AgentReply, AgentRequest, ReasoningBackend
from omnidex_core.reasoner.contacts import touched_part
from omnidex_core.reasoner.definitions import FLEXION_BANDS, TypeDefinition, part_shape
from omnidex_core.reasoner.kb import knowledge_base

__all__ = ["OfflineBackend"]

_SPHERES, _DISCS, _CYLINDERS = {11, 13, 26, 28}, {10, 12}, {1, 2, 3}


class OfflineBackend(ReasoningBackend):
    name = "offline"
    model = "rules+minilm-rag"
    vision = False
    cacheable = False
    repairable = False

    def __init__(self, **_: object):
        pass

    def complete(self, request: AgentRequest) -> AgentReply:
        p = request.payload
        if isinstance(p, InteractionInput):
            out = self.interaction(p)
        elif isinstance(p, TaxonomyInput):
            out = self.taxonomy(p)
        elif isinstance(p, DescriptorInput):
            out = self.descriptor(p)
        elif isinstance(p, SingleInput):
            out = self.single(p)
        else:  # pragma: no cover - the pipeline sends only these
            raise TypeError(f"offline backend: no answer for {type(p).__name__}")
        return AgentReply(out.model_dump(mode="json"), "")

    # -- interaction ---------------------------------------------------------------------------------------------
    def interaction(self, p: InteractionInput) -> InteractionOutput:
        c, h = p.contact, p.hand
        if c is not None:  # C's contacts: the links within delta of the object's collision surface
            links = list(c.links)
            fingers = [f for f in p.hand_fingers if f in set(c.fingers)]
            palm = c.palm_contact
            check = f"{len(links)} links within {c.delta_mm:g} mm of the object's collision surface; the contact " \
                    f"map has samples within {c.delta_mm:g} mm of {len(c.link_points)}"
        else:
            fl = h.flexion if h else {}
            fingers = [f for f in p.hand_fingers if fl.get(f, 0.5) >= 0.45]
            palm = bool(h) and sum(fl.get(f, 0) for f in fingers) / max(len(fingers), 1) > 0.55
            links = [h.links[f][-1] for f in fingers] if h else []
            check = "no contact map given: contacts guessed from finger flexion"
        part = ""
        if c is not None:  # the part most links touch at their contact points; ties: the deepest contact's
            part = touched_part({ln: c.link_parts[ln] for ln in links if ln in c.link_parts}, c.link_distance_mm) \
                or c.vote_part
        classes = {q.name: q.affordance for q in p.object.parts}
        aff = classes.get(part, "None") if part else "None"
        if aff == "None" and not part:
            aff = category_prior([q.name for q in p.object.parts])
        if not part and p.object.parts:
            part = p.object.parts[0].name
        flexion = dict(h.flexion) if h else {f: (0.6 if f in fingers else 0.2) for f in p.hand_fingers}
        human = ("thumb" in fingers and len(fingers) >= 2) or (palm and len(fingers) >= 1)
        desc = (f"a {p.object.category or p.object.name} about {p.object.size_mm[-1]:.0f} mm long with "
                f"{', '.join(q.name for q in p.object.parts) or 'no labelled parts'}")
        return InteractionOutput(affordance=aff, part=part, object_description=desc, contact_fingers=fingers,
                                 contact_links=links, palm_contact=bool(palm), flexion=flexion, human_like=human,
                                 contact_check=check)

    # -- taxonomy -----------------------------------------------------------------------------------------------
    def taxonomy(self, p: TaxonomyInput) -> TaxonomyOutput:
        ia, c = p.interaction, p.contact
        kb = knowledge_base(p.hand_name, p.hand_fingers)
        order = [int(r.doc_id.split(":")[1]) for r in p.retrieved if r.doc_id.startswith("type:")]
        known = set(order)
        rank = {fid: i for i, fid in enumerate(order)}
        rules = {tuple(int(x) for x in r.doc_id.split(":")[1].split("-")) for r in p.retrieved
                 if r.doc_id.startswith("rule:")}
        obs = _observe(p)
        ctype = _contact_type(obs, c)
        coarse_guess = {"palm": "power", "side": "intermediate", "pad": "precision"}[ctype]
        steps = []
        if p.cot:
            steps += [f"scene: {p.object.category or p.object.name}, part {ia.part or '?'}",
                      f"affordance: {ia.affordance}",
                      f"contact type: {ctype} opposition ({'palm touches' if obs['palm'] else 'no palm'}, digits "
                      f"{', '.join(sorted(obs['digits'])) or 'none'})"]
        scored = []
        for t in p.choices:
            d = kb.by_id.get(t.feix_id)
            if d is not None and t.feix_id in known:
                costs = _costs(d, obs)
                cost, tie = sum(costs.values()), _size_distance(d, obs)
            else:  # only the choice's name, coarse class and opposition are known
                cost = 6.0 + (0.0 if (t.opposition == "palm") == obs["palm"] else 3.0) + \
                    (0.0 if t.coarse == coarse_guess else 1.0)
                tie = 9.0
            # with CoT ties go by the definitions' written tie rule (size nearest the range's centre); without,
            # by retrieval rank
            scored.append((round(cost, 6), tie if p.cot else rank.get(t.feix_id, 99), t.feix_id, t))
        scored.sort(key=lambda x: x[:3])
        best = scored[0]
        if p.cot and len(scored) > 1:  # a look-alike rule decides between the two best when they are close
            a, b = scored[0], scored[1]
            pair = tuple(sorted((a[2], b[2])))
            if pair in rules and b[0] - a[0] < 1e-9:
                da, db = kb.by_id[a[2]], kb.by_id[b[2]]
                rule = next((la for la in da.type.look_alikes if la.id == b[2]), None) or \
                    next((la for la in db.type.look_alikes if la.id == a[2]), None)
                if rule is not None:
                    keys = {_CRITERION.get(x) for x in rule.by} - {None}
                    ca = sum(v for k, v in _costs(da, obs).items() if k in keys)
                    cb = sum(v for k, v in _costs(db, obs).items() if k in keys)
                    if cb < ca:
                        best = b
                    steps.append(f"rule {pair[0]} vs {pair[1]} by {', '.join(rule.by)}: {best[3].name}")
        t = best[3]
        fit = best[0] == 0 and t.feix_id in known
        # with CoT the coarse class follows from the chosen type (one consistent chain); without, it is read off
        # the contact type alone
        coarse = t.coarse if p.cot else coarse_guess
        if p.cot:
            steps += [f"coarse: {coarse}", f"fine: {t.feix_id} {t.name}"]
        return TaxonomyOutput(scene=steps[0] if steps else "", affordance_reasoning=steps[1] if len(steps) > 1 else "",
                              contact_type=ctype, coarse=coarse, feix_id=t.feix_id, feix_name=t.name,
                              definition_fit=fit, reasoning="; ".join(steps))

    # -- descriptor --------------------------------------------------------------------------------------------
    def descriptor(self, p: DescriptorInput) -> DescriptorOutput:
        return DescriptorOutput(descriptions=_describe(p.object.category or p.object.name, p.interaction.part,
                                                       p.interaction.contact_fingers, p.interaction.palm_contact,
                                                       p.taxonomy.feix_name, p.taxonomy.coarse,
                                                       p.interaction.affordance, p.n))

    # -- single agent ---------------------------------------------------------------------------------------------
    def single(self, p: SingleInput) -> SingleOutput:
        """One pass: the interaction's reading, then one flat nearest-document choice (no contact-type step, no
        look-alike rules)."""
        ia = self.interaction(InteractionInput(hand=p.hand, hand_fingers=p.hand_fingers, object=p.object,
                                               contact=p.contact))
        ta = self.taxonomy(TaxonomyInput(hand_name=p.hand_name, hand_fingers=p.hand_fingers, object=p.object, interaction=ia, hand=p.hand, contact=p.contact,
                                         choices=p.choices, retrieved=[r for r in p.retrieved
                                                                       if r.doc_id.startswith("type:")], cot=False))
        return SingleOutput(affordance=ia.affordance, part=ia.part, contact_fingers=ia.contact_fingers,
                            contact_links=ia.contact_links, palm_contact=ia.palm_contact, flexion=ia.flexion,
                            human_like=ia.human_like, coarse=ta.coarse, feix_id=ta.feix_id, feix_name=ta.feix_name,
                            descriptions=_describe(p.object.category or p.object.name, ia.part, ia.contact_fingers,
                                                   ia.palm_contact, ta.feix_name, ta.coarse, ia.affordance, 3))


_CRITERION = {"object_size": "size", "flexion": "flexion", "digit_count": "digits", "thumb_position": "thumb",
              "palm_contact": "palm", "object_shape": "shape", "contact_location": "phalanges",
              "finger_role": "phalanges", "opposition": "palm", "coarse_class": "palm"}
_CRITERION["contact_location"] = "regions"


def _observe(p: TaxonomyInput) -> dict:
    ia, c, h = p.interaction, p.contact, p.hand
    digits = set(ia.contact_fingers)
    roles = {f: set(c.roles.get(f, [])) for f in digits} if c is not None else {f: {"distal"} for f in digits}
    fingers = [d for d in digits if d != "thumb"]
    flex = [ia.flexion.get(d, 0.5) for d in fingers]
    size = p.object.size_mm
    if ia.part:
        size = next((q.size_mm for q in p.object.parts if q.name == ia.part), size)
    return dict(palm=bool(ia.palm_contact), digits=digits, roles=roles,
                thumb_abducted=(h.thumb_abducted if h is not None else True),
                flexion=(sum(flex) / len(flex) if flex else 0.0), size=list(size),
                aperture=(h.aperture_mm if h is not None else float(size[0])),
                regions={f: set(v) for f, v in (c.regions.items() if c is not None else [])},
                roles_wrap=any(roles.get(d, set()) & {"proximal"} for d in fingers))


def _contact_type(obs: dict, c) -> str:
    if obs["palm"]:
        return "palm"
    if "thumb" in obs["digits"] and not obs["thumb_abducted"] and "side" in obs["regions"].get("index", set()):
        return "side"
    return "pad"


# The written definitions' clause weights, as the type documents state them.
_W = {"palm": 3.0, "digits": 3.0, "thumb": 2.0, "phalanges": 1.0, "flexion": 1.0, "size": 1.0, "shape": 1.0,
      "regions": 1.0}


def _size_value(d: TypeDefinition, obs: dict) -> float:
    return obs["aperture"] if d.type.object_size_mm.dimension == "width" else obs["size"][0]


def _size_distance(d: TypeDefinition, obs: dict) -> float:
    r = d.type.object_size_mm
    return abs(math.log(max(_size_value(d, obs), 0.1) / math.sqrt(r.min * r.max)))


def _costs(d: TypeDefinition, obs: dict) -> dict[str, float]:
    """How far the observations are from a type's document, clause by clause (0 = the clause holds)."""
    t, dig = d.type, obs["digits"]
    out = {"palm": _W["palm"] * (obs["palm"] != t.palm_contact),
           "digits": _W["digits"] * (not (d.required <= dig <= d.allowed))}
    if "thumb" in t.contacts:
        out["thumb"] = _W["thumb"] * ("thumb" in dig and obs["thumb_abducted"] != (t.thumb == "abducted"))
    else:
        out["thumb"] = _W["thumb"] * ("thumb" in dig)
    fingers = [x for x in dig if x != "thumb"]
    links = {ln for x, c in t.contacts.items() if x != "thumb" for ln in c.links}
    touched = set().union(*(obs["roles"].get(x, set()) for x in fingers)) if fingers else set()
    if not fingers:
        bad = False
    elif "proximal" in links:  # a wrap: the fingers' inner phalanges touch
        bad = not touched & {"proximal", "middle"}
    elif "middle" in links:
        bad = "proximal" in touched or "middle" not in touched
    else:
        bad = bool(touched & {"proximal", "middle"})
    out["phalanges"] = _W["phalanges"] * bad
    lo, hi = FLEXION_BANDS[t.pose.flexion]
    out["flexion"] = _W["flexion"] * (not lo <= obs["flexion"] <= hi)
    r, v = t.object_size_mm, _size_value(d, obs)
    out["size"] = _W["size"] * (not r.min * 0.8 <= v <= r.max * 1.2)
    shape = part_shape(obs["size"]) if len(obs["size"]) >= 3 else "elongated"
    out["shape"] = _W["shape"] * ((t.id in _SPHERES and shape != "ball") or (t.id in _DISCS and shape != "disc")
                                  or (t.id in _CYLINDERS and shape != "elongated"))
    special = [(x, c.regions[0]) for x, c in t.contacts.items() if len(c.regions) == 1 and c.regions[0] != "pad"
               and x in d.allowed]
    out["regions"] = _W["regions"] * any(x in dig and k not in obs["regions"].get(x, set()) for x, k in special)
    return {k: float(v) for k, v in out.items()}


# -- descriptions ------------------------------------------------------------------------------------------------
_COUNT = {1: "One", 2: "Two", 3: "Three", 4: "Four", 5: "Five"}
_TEMPLATES = (
    "{Count} {digits_word} {verb} the {part} of the {obj}, {a_coarse} {type} grasp for {task}.",
    "{A_type} grasp: the {fingers} {hold} the {obj}'s {part}{palm_clause}, suited to {task}.",
    "{Palm_start}the hand takes the {part} of the {obj} with the {fingers} in {a_type} ({coarse}) grasp, ready for "
    "{task}.",
    "For {task}, the {fingers} close on the {part} of the {obj}: {a_coarse} {type} grasp.",
    "The {obj} is held by its {part} in {a_type} grasp, {fingers} in contact{palm_clause}.",
    "{Count} {digits_word} and {palm_word} grip the {part}; this {coarse} {type} grasp is made for {task}.",
    "Grasp the {obj} at the {part} with the {fingers} ({type}, {a_coarse} grasp) for {task}.",
    "Using the {fingers}, the hand forms {a_type} on the {obj}'s {part}{palm_clause} for {task}.",
)


def _a(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def _join(names: list[str]) -> str:
    names = [n if n == "thumb" else f"{n} finger" for n in names]
    if not names:
        return "fingers"
    if len(names) == 1:
        return f"{names[0]}"
    return ", ".join(names[:-1]) + " and " + names[-1]


def _describe(obj: str, part: str, fingers: list[str], palm: bool, type_name: str, coarse: str, affordance: str,
              n: int) -> list[str]:
    n = max(3, n)
    task = AFFORDANCE_TASKS.get(affordance, "holding it")
    k = len(fingers)
    vals = dict(Count=_COUNT.get(k, str(k)), digits_word="fingertips" if not palm else "fingers",
                verb="pinch" if k <= 2 and not palm else "wrap" if palm else "hold", part=part or "body",
                obj=obj.replace("_", " "), coarse=coarse, type=type_name, task=task, fingers=_join(fingers),
                hold="wrap round" if palm else "hold", palm_clause=" against the palm" if palm else "",
                Palm_start="With the palm against it, " if palm else "", palm_word="the palm" if palm else "no palm",
                a_coarse=_a(coarse) + " " + coarse, a_type=_a(type_name) + " " + type_name,
                A_type=_a(type_name).capitalize() + " " + type_name)
    seed = int(hashlib.sha256(f"{obj}|{part}|{','.join(fingers)}|{type_name}|{palm}".encode()).hexdigest(), 16)
    order = sorted(range(len(_TEMPLATES)), key=lambda i: (seed >> (i * 3)) % 97 + i * 1e-3)
    out = []
    for i in order:
        if "{palm_word}" in _TEMPLATES[i] and not palm:
            continue
        s = _TEMPLATES[i].format(**vals)
        out.append(s[0].upper() + s[1:])
        if len(out) == n:
            break
    return out
