"""The reasoner benchmark: the paper's table on the labelled set shipped with the package.

    rows = run_bench(backend="offline", ablate=True)
    print(format_bench(rows))

Each row: ACC_coarse, ACC_fine, ACC_human, ACC_contact (the exact set of contacting fingers), the contact-link
F1 (mean over grasps) and ACC_func (the affordance class), each accuracy with its 95 % Wilson interval, plus the
milliseconds per grasp (inputs excluded; rendering excluded) and failed grasps. A failed grasp counts as wrong.
The set's labels come from the definitions applied to the simulator's realised state (``labeller``); rows with a
person's labels from renders (``human``) are also compared with the definitions (:func:`human_agreement`).

The set is split by object into a fixed ``dev`` half (tune while looking at it) and a ``test`` half (report it,
never tune on it): an object is in ``dev`` when the first byte of the SHA-256 of its name is even
(:func:`split_of`). Every row of the table carries the figures of both halves (``by_split``); ``split=`` scores
one half only.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections import defaultdict
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from ..errors import ReasonerError
from ..stats import wilson
from .backend import ReasoningBackend
from .cache import ResponseCache
from .inputs import GraspInputs, compute_inputs
from .kb import clear_query_cache
from .pipeline import Reasoner, ReasonOptions

__all__ = ["BENCH_FILE", "SPLITS", "split_of", "select_split", "load_bench", "bench_inputs", "ABLATIONS", "BenchRow",
           "run_bench", "format_bench", "human_agreement", "ERROR_FIELDS", "bench_errors"]

BENCH_FILE = "bench_labels.jsonl"

#: The halves of the labelled set, split by object (see the module doc); ``all`` is both.
SPLITS: tuple[str, ...] = ("dev", "test")


def split_of(object_name: str) -> str:
    """``dev`` or ``test``: the half of the labelled set an object's grasps are in (even first byte of the SHA-256
    of its name: dev). Fixed by the name alone, so adding objects never moves another one."""
    return "dev" if hashlib.sha256(object_name.encode()).digest()[0] % 2 == 0 else "test"


def select_split(rows: list[dict[str, Any]], split: str) -> list[dict[str, Any]]:
    """The rows of one half (``dev`` / ``test``), or all of them (``all``)."""
    if split == "all":
        return list(rows)
    if split not in SPLITS:
        raise ReasonerError(f"--split {split!r}: must be one of all, {', '.join(SPLITS)}")
    return [r for r in rows if split_of(r["object"]) == split]

#: The paper's rows: name -> options. The paper removes an input from the plain multi-agent chain; here each
#: removal is taken from the full chain (CoT + RAG), where every input has something to feed (without retrieval
#: the offline backend knows the types by name only, so finger info would have nothing to change).
ABLATIONS: dict[str, ReasonOptions] = {
    "single agent": ReasonOptions(agents="single", cot=False, rag=False),
    "multi agent": ReasonOptions(cot=False, rag=False),
    "multi + CoT": ReasonOptions(cot=True, rag=False),
    "multi + RAG": ReasonOptions(cot=False, rag=True),
    "multi + CoT + RAG": ReasonOptions(cot=True, rag=True),
    "  no vision": ReasonOptions(vision=False),
    "  no finger info": ReasonOptions(fingers=False),
    "  no contact info": ReasonOptions(contact=False),
    "  no affordance info": ReasonOptions(affordance=False),
}
DEFAULT_ROW = "multi + CoT + RAG"


def load_bench(path: str | Path | None = None) -> list[dict[str, Any]]:
    if path is None:
        text = resources.files("omnidex_core.reasoner").joinpath("data", BENCH_FILE).read_text()
        where = f"omnidex_core/reasoner/data/{BENCH_FILE}"
    else:
        p = Path(path)
        if not p.is_file():
            raise ReasonerError(f"--set {p}: no such file")
        text, where = p.read_text(), str(p)
    rows = []
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ReasonerError(f"{where}:{i}: not JSON: {exc}") from None
        for key in ("id", "hand", "object", "realised_qpos", "coarse", "feix_id", "contact_fingers", "affordance"):
            if key not in r:
                raise ReasonerError(f"{where}:{i}: missing field {key!r}")
        rows.append(r)
    if not rows:
        raise ReasonerError(f"{where}: the labelled set is empty")
    return rows


def bench_inputs(rows: list[dict[str, Any]]) -> list[GraspInputs]:
    """H/O/C of every labelled grasp at its realised state (computed once; shared by every row of the table)."""
    from ..objects.source import find_object
    from ..plugins import registry

    groups: dict[tuple[str, str], list[int]] = defaultdict(list)
    for i, r in enumerate(rows):
        groups[(r["hand"], r["object"])].append(i)
    out: list[GraspInputs | None] = [None] * len(rows)
    hands: dict[str, Any] = {}
    for (hand_name, obj), idx in groups.items():
        hand = hands.get(hand_name) or hands.setdefault(hand_name, registry().create("hands", hand_name))
        asset = find_object(obj)
        xs = compute_inputs(hand, asset, np.array([rows[i]["realised_qpos"] for i in idx]),
                            grasp_ids=[rows[i]["id"] for i in idx])
        for i, x in zip(idx, xs):
            out[i] = x
    return out  # type: ignore[return-value]


class Metric(BaseModel):
    value: float
    lo: float
    hi: float
    n: int


class Scores(BaseModel):
    acc_coarse: Metric
    acc_fine: Metric
    acc_human: Metric
    acc_contact: Metric
    link_f1: float
    acc_func: Metric


class BenchRow(Scores):
    name: str
    backend: str
    model: str
    options: dict[str, Any]
    ms_per_grasp: float
    failed: int
    by_split: dict[str, Scores] = {}  # the same figures on each half of the rows scored (dev / test)


def _metric(flags: list[bool]) -> Metric:
    k, n = sum(flags), len(flags)
    lo, hi = wilson(k, n)
    return Metric(value=k / n if n else 0.0, lo=lo, hi=hi, n=n)


def _f1(a: set[str], b: set[str]) -> float:
    if not a and not b:
        return 1.0
    tp = len(a & b)
    return 2 * tp / (len(a) + len(b)) if (a or b) else 1.0


def score(rows: list[dict[str, Any]], preds) -> dict[str, Any]:
    c, f, h, ct, fn, f1 = [], [], [], [], [], []
    for r, p in zip(rows, preds):
        ok = p.error is None
        c.append(ok and p.coarse == r["coarse"])
        f.append(ok and p.feix_id == r["feix_id"])
        h.append(ok and p.human_like == r["human_like"])
        ct.append(ok and set(p.contact_fingers) == set(r["contact_fingers"]))
        fn.append(ok and p.affordance == r["affordance"])
        f1.append(_f1(set(p.contact_links), set(r["contact_links"])) if ok else 0.0)
    return dict(acc_coarse=_metric(c), acc_fine=_metric(f), acc_human=_metric(h), acc_contact=_metric(ct),
                link_f1=float(np.mean(f1)) if f1 else 0.0, acc_func=_metric(fn))


def score_by_split(rows: list[dict[str, Any]], preds) -> dict[str, Scores]:
    """:func:`score` on each half (dev / test) present among ``rows``."""
    out = {}
    for split in SPLITS:
        idx = [i for i, r in enumerate(rows) if split_of(r["object"]) == split]
        if idx:
            out[split] = Scores(**score([rows[i] for i in idx], [preds[i] for i in idx]))
    return out


def run_bench(backend: str | ReasoningBackend = "offline", *, ablate: bool = False, rows=None, inputs=None,
              model: str | None = None, api_base: str | None = None, cache: ResponseCache | None = None,
              views=None, names: list[str] | None = None, split: str = "all") -> list[BenchRow]:
    """The table's rows (``ablate``: all of :data:`ABLATIONS`, else the default chain; ``names``: those rows) on
    ``rows`` (default: the packaged set), restricted to one half with ``split`` (``dev`` / ``test``)."""
    from .dataset import make_backend

    rows = rows if rows is not None else load_bench()
    if split != "all":
        keep = {id(r) for r in select_split(rows, split)}
        idx = [i for i, r in enumerate(rows) if id(r) in keep]
        if not idx:
            raise ReasonerError(f"--split {split}: no grasps of the labelled set are in that half")
        rows, inputs = [rows[i] for i in idx], (None if inputs is None else [inputs[i] for i in idx])
    be = backend if isinstance(backend, ReasoningBackend) else make_backend(backend, model=model, api_base=api_base)
    inputs = inputs if inputs is not None else bench_inputs(rows)
    todo = names or (list(ABLATIONS) if ablate else [DEFAULT_ROW])
    out = []
    for name in todo:
        opts = ABLATIONS[name]
        reasoner = Reasoner(be, opts, cache, views)
        reasoner.reason(inputs[0])  # warm-up (model load) outside the timing
        clear_query_cache()  # every grasp's query is embedded inside the timing
        t0 = time.perf_counter()
        preds = [reasoner.reason(x) for x in inputs]
        ms = (time.perf_counter() - t0) * 1000 / len(inputs)
        out.append(BenchRow(name=name, backend=be.name, model=be.model, options=opts.model_dump(), ms_per_grasp=ms,
                            failed=sum(p.error is not None for p in preds), by_split=score_by_split(rows, preds),
                            **score(rows, preds)))
    return out


def format_bench(rows: list[BenchRow], split: str = "all"):
    from rich.table import Table

    which = "the labelled set" if split == "all" else f"the labelled set's {split} half"
    t = Table(title=f"OmniDexReasoner on {which} ({rows[0].acc_fine.n if rows else 0} grasps)")
    for col in ("row", "coarse", "fine", "human", "contact", "link F1", "func", "ms/grasp", "failed"):
        t.add_column(col, justify="left" if col == "row" else "right")

    def m(x: Metric) -> str:
        return f"{x.value:.2f} [{x.lo:.2f}, {x.hi:.2f}]"

    for r in rows:
        t.add_row(r.name, m(r.acc_coarse), m(r.acc_fine), m(r.acc_human), m(r.acc_contact), f"{r.link_f1:.2f}",
                  m(r.acc_func), f"{r.ms_per_grasp:.1f}", str(r.failed))
    return t


def format_splits(row: BenchRow) -> str:
    """One line per half of a row's figures (coarse / fine / human / contact / link F1 / func)."""
    return "\n".join(f"{row.name.strip()}, {split} ({s.acc_fine.n} grasps): coarse {s.acc_coarse.value:.3f}, fine "
                     f"{s.acc_fine.value:.3f}, human {s.acc_human.value:.3f}, contact {s.acc_contact.value:.3f}, link F1 "
                     f"{s.link_f1:.3f}, func {s.acc_func.value:.3f}" for split, s in row.by_split.items())


def human_agreement(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """How far the definitions' labels agree with a person's labels from renders (rows with ``human``)."""
    hs = [r for r in rows if r.get("human")]
    out: dict[str, Any] = {"n": len(hs)}
    if not hs:
        return out
    for key, fn in (("coarse", lambda r: r["human"].get("coarse") == r["coarse"]),
                    ("fine_first", lambda r: r["human"].get("feix_id") == r["feix_id"]),
                    ("fine_candidates", lambda r: r["feix_id"] in (r["human"].get("candidates") or
                                                                    [r["human"].get("feix_id")])),
                    ("contact_fingers", lambda r: set(r["human"].get("contact_fingers", [])) ==
                     set(r["contact_fingers"])),
                    ("intended_coarse", lambda r: r["human"].get("coarse") == r.get("intended_coarse")),
                    ("intended_fine", lambda r: r["human"].get("feix_id") == r.get("intended_feix_id"))):
        k = sum(bool(fn(r)) for r in hs)
        lo, hi = wilson(k, len(hs))
        out[key] = {"value": k / len(hs), "lo": lo, "hi": hi}
    return out


#: What ``bench_errors`` compares: field -> (the label's value, the answer's value) of a grasp.
ERROR_FIELDS: dict[str, Any] = {
    "coarse": lambda r, p: (r["coarse"], p.coarse),
    "fine": lambda r, p: (r["feix_id"], p.feix_id),
    "contact": lambda r, p: (sorted(r["contact_fingers"]), sorted(p.contact_fingers)),
    "func": lambda r, p: (r["affordance"], p.affordance),
}


def bench_errors(field: str, backend: str | ReasoningBackend = "offline", *, rows=None, split: str = "all",
                 inputs=None) -> list[dict[str, Any]]:
    """The grasps the default chain gets wrong on one field (``ERROR_FIELDS``), each with what decided it: the
    label and the answer, what C showed (links in contact with their distances, the parts at their contact points)
    against what the labeller read from the simulator, and the taxonomy agent's reasoning. For studying confusions
    on the dev half."""
    from .dataset import make_backend

    if field not in ERROR_FIELDS:
        raise ReasonerError(f"--errors {field!r}: must be one of {', '.join(ERROR_FIELDS)}")
    rows = rows if rows is not None else load_bench()
    keep = {id(r) for r in select_split(rows, split)}
    idx = [i for i, r in enumerate(rows) if id(r) in keep]
    rows = [rows[i] for i in idx]
    inputs = [inputs[i] for i in idx] if inputs is not None else bench_inputs(rows)
    be = backend if isinstance(backend, ReasoningBackend) else make_backend(backend)
    reasoner = Reasoner(be, ABLATIONS[DEFAULT_ROW])
    out = []
    for r, x in zip(rows, inputs):
        p = reasoner.reason(x)
        label, answer = ERROR_FIELDS[field](r, p)
        if p.error is None and label == answer:
            continue
        c = x.contact
        out.append({"id": r["id"], "split": split_of(r["object"]), "label": label, "answer": answer,
                    "error": p.error, "labeller": {"links": r["contact_links"], "part": r["part"],
                                                   "type": f"{r['feix_id']} {r.get('feix_name', '')}".strip(),
                                                   "violated": r.get("violated", [])},
                    "inputs": {"links": c.links, "distance_mm": c.link_distance_mm, "link_parts": c.link_parts,
                               "vote_part": c.vote_part, "palm_contact": c.palm_contact, "roles": c.roles,
                               "flexion": x.hand.flexion, "thumb_abducted": x.hand.thumb_abducted},
                    "answer_type": f"{p.feix_id} {p.feix_name}", "answer_part": p.part,
                    "reasoning": p.chain.get("taxonomy", {}).get("reasoning", "")})
    return out
