"""``omnidex report DIR --out report.html``: one self-contained HTML page about a dataset.

The page holds the job (manifest), the dataset metrics (the columns of ``omnidex metrics``), the paper's three
distributions (grasp types, contact fingers, affordances; planned and realised), success per grasp type, object
and part, and a gallery of rendered grasps. Plots are inline SVG, pictures inline base64 PNG; nothing is fetched.
"""

from __future__ import annotations

import base64
import html
import io
import os
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import numpy as np

__all__ = ["build_report", "gallery_grasps"]

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:24px auto;max-width:1100px;color:#222;
padding:0 16px}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ddd;padding:3px 8px;text-align:left}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.plots{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}.plots svg{max-width:100%;height:auto}
.gallery{display:flex;flex-wrap:wrap;gap:16px}.gallery figure{margin:0;max-width:520px}
.gallery img{max-width:100%;border:1px solid #ddd}.gallery figcaption{font-size:.8em;white-space:pre-wrap}
.note{color:#666;font-size:.85em}
"""

# Marks the page as rendered (for the headless-browser test) and reports a picture that does not decode.
_SCRIPT = """
window.addEventListener("load", function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) { ok++; } else { console.error("report: picture " + i +
      " did not decode"); }
  }
  document.body.setAttribute("data-pictures-decoded", String(ok));
});
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _png_data_uri(img: np.ndarray) -> str:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(img, dtype=np.uint8)).save(buf, format="PNG", optimize=True)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _metrics_table(metrics) -> str:
    from ..datagen.report import DATASET_COLUMNS, format_cell

    rows = "".join(f"<tr><th>{_e(f'{h} {a}'.rstrip())}</th>"
                   f"<td class='num'>{_e(format_cell(metrics, f, fmt))}</td></tr>"
                   for h, f, a, fmt in DATASET_COLUMNS)
    return f"<table>{rows}</table>"


def _job_table(store) -> str:
    m = store.manifest
    p = dict(m.params)
    items = [("dataset", store.root), ("created", m.created), ("seed", m.seed),
             ("stack", ", ".join(f"{k}={v}" for k, v in sorted(m.stack.items())) or "-")]
    for key in ("hand", "method", "per_type", "batch", "sim", "protocol"):
        if key in p:
            items.append((key, p[key]))
    if "objects" in p:
        items.append(("objects", f"{len(p['objects'])}: {', '.join(map(str, p['objects']))}"))
    if "types" in p:
        items.append(("grasp types", f"{len(p['types'])}: {', '.join(map(str, p['types']))}"))
    return "<table>" + "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in items) + "</table>"


def _distributions(tables) -> list[str]:
    """The paper's figure: grasp types, contact fingers and affordances, as planned and as realised."""
    from ..taxonomy import get_grasp_type
    from .plots import grouped_bar_svg

    g = tables.grasps
    ids = sorted({int(v) for v in g["feix_id"].dropna()})
    planned = Counter(int(v) for v in g["feix_id"].dropna())
    out = [grouped_bar_svg([f"{i} {get_grasp_type(i).name}" for i in ids], {"planned": [planned[i] for i in ids]},
                           title="Grasp types (Feix)", ylabel="grasps")]

    def finger_counts(col: str, palm: Callable[[object], bool]) -> Counter:
        c: Counter = Counter()
        for fingers, row_palm in zip(g[col], g["palm_contact"]):
            c.update(list(fingers) if fingers is not None and not isinstance(fingers, float) else [])
            c["palm"] += int(palm(row_palm))
        return c

    intended = finger_counts("intended_fingers", lambda _: False)
    realised = finger_counts("contact_fingers", lambda v: bool(v) if v is not None and v == v else False)
    names = sorted(set(intended) | set(realised), key=lambda n: (n == "palm", n))
    out.append(grouped_bar_svg(names, {"intended": [intended[n] for n in names],
                                       "in contact": [realised[n] for n in names]},
                               title="Contact semantics: fingers (and palm) per grasp", ylabel="grasps"))

    def affordance(obj: str, part: str) -> str | None:
        asset = tables.assets.get(obj)
        for p in getattr(asset, "parts", ()):
            if p.name == part:
                return str(getattr(p.affordance, "value", p.affordance))
        return None

    aff_planned = Counter(str(a) for a in g["intended_affordance"] if isinstance(a, str) and a)
    aff_real = Counter(a for a in (affordance(o, v) for o, v in zip(g["object"], g["affordance_vote"])
                                   if isinstance(v, str) and v) if a)
    classes = sorted(set(aff_planned) | set(aff_real))
    out.append(grouped_bar_svg(classes, {"planned": [aff_planned[c] for c in classes],
                                         "voted by contacts": [aff_real[c] for c in classes]},
                               title="Functional affordances", ylabel="grasps"))
    return out


def _success_plots(tables) -> list[str]:
    from ..datagen.success import breakdown
    from .plots import bar_svg

    if tables.validation is None:
        return []
    out = []
    for by, title in (("type", "grasp type"), ("object", "object"), ("part", "object / intended part")):
        groups = breakdown(tables.grasps, tables.validation, by)
        out.append(bar_svg([g.group for g in groups], [g.success_rate for g in groups], percent=True,
                           notes=[f"n={g.n_validated}" for g in groups], title=f"Success by {title}",
                           xlabel="held in simulation (%)"))
    return out


def gallery_grasps(grasps, n: int) -> list:
    """Up to ``n`` records for the gallery: round-robin over grasp types (in id order), each type's grasps a
    simulator held first, then the rest, in grasp id order."""
    by_type: dict = {}
    for rec in grasps.records:
        by_type.setdefault(rec.feix_id if rec.feix_id is not None else -1, []).append(rec)
    queues = []
    for t in sorted(by_type):
        recs = by_type[t]
        held, rest = [], []
        for r in recs:
            (held if grasps.held(r) else rest).append(r)
        queues.append(held + rest)
    out = []
    while len(out) < n and any(queues):
        for q in queues:
            if q and len(out) < n:
                out.append(q.pop(0))
    return out


def build_report(path: str | os.PathLike[str], out: str | os.PathLike[str], *, gallery: int = 8, views: int = 4,
                 width: int = 240, height: int = 180,
                 progress: Callable[[str], None] | None = None) -> Path:
    """Write the report of dataset ``path`` to ``out`` (atomically); returns the path."""
    from ..datagen.metrics import load_dataset_tables, metrics_for_dataset
    from ..objects.paths import atomic_write_bytes
    from ..render.dataset import DatasetGrasps
    from ..render.grasp import compose_views

    say = progress or (lambda _: None)
    say("reading the dataset")
    tables = load_dataset_tables(path)
    grasps = DatasetGrasps.open(path)
    say("measuring the metrics")
    metrics = metrics_for_dataset(path, tables=tables)
    say("plotting")
    dists = _distributions(tables)
    success = _success_plots(tables)
    figures = []
    for i, rec in enumerate(gallery_grasps(grasps, gallery)):
        say(f"rendering grasp {i + 1} of {min(gallery, len(grasps.records))}")
        uri = _png_data_uri(compose_views(grasps.views(rec, n_views=views, width=width, height=height), ""))
        figures.append(f"<figure><img alt='{_e(rec.grasp_id)}' src='{uri}'>"
                       f"<figcaption>{_e(grasps.caption(rec))}</figcaption></figure>")
    n_obj = len(set(tables.grasps["object"]))
    title = f"OmniDex dataset {Path(path).name}: {len(tables.grasps)} grasps of {tables.hand} on {n_obj} object(s)"
    val_note = ("" if tables.validation is not None else
                "<p class='note'>No validation table: run <code>omnidex validate DIR</code> for success rates.</p>")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>{_e(title)}</title><style>{_CSS}</style></head>
<body>
<h1>{_e(title)}</h1>
<h2>Job</h2>{_job_table(grasps.store)}
<h2>Metrics</h2>{_metrics_table(metrics)}
<p class="note">The columns of <code>omnidex metrics</code>; arrows say which direction is better.</p>
<h2>Distributions</h2><div class="plots">{''.join(dists)}</div>
<h2>Success</h2>{val_note}<div class="plots">{''.join(success)}</div>
<h2>Gallery</h2>
<p class="note">Each grasp at its grasp state from {views} views: contact links highlighted, fingers in their own
colours, object parts in their part colours.</p>
<div class="gallery">{''.join(figures)}</div>
<script>{_SCRIPT}</script>
</body></html>
"""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out, page.encode("utf-8"))
    return out

