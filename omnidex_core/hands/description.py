"""A hand description = URDF + annotation, loaded and cross-checked (every named link/joint exists).

This is the single source of truth from which the torch model (``HandModel``) and the simulator assets
(``generate_assets``) are both built.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .annotation import HandAnnotation, load_annotation
from .errors import AnnotationError
from .urdf import URDFInfo, parse_urdf

__all__ = ["HandDescription", "load_description"]


@dataclass(frozen=True)
class HandDescription:
    annotation: HandAnnotation
    annotation_path: Path
    urdf: URDFInfo

    @property
    def urdf_path(self) -> Path:
        return self.urdf.path

    @property
    def name(self) -> str:
        return self.annotation.name

    def content_hash(self) -> str:
        """Hash of the annotation, the URDF and any mesh files it names (keys the asset cache)."""
        h = hashlib.sha256()
        h.update(self.annotation_path.read_bytes())
        h.update(self.urdf.path.read_bytes())
        for link in self.urdf.links.values():
            for g in link.collisions:
                if g.mesh:
                    h.update(Path(g.mesh).read_bytes())
        return h.hexdigest()[:16]

    def joint_limits(self) -> dict[str, tuple[float, float]]:
        """Limits of every movable URDF joint, with the annotation's overrides applied."""
        out = {n: (j.lower, j.upper) for n, j in self.urdf.joints.items() if j.movable}
        out.update({n: tuple(v) for n, v in self.annotation.limits.items()})  # type: ignore[misc]
        return out

    def couplings(self) -> dict[str, tuple[str, float, float]]:
        """joint -> (driver, multiplier, offset) for every non-actuated movable joint."""
        return {c.joint: (c.driver, c.multiplier, c.offset) for c in self.annotation.couplings}


def _check(ann: HandAnnotation, urdf: URDFInfo, src: Path) -> None:
    links, joints = list(urdf.links), urdf.movable_joints()
    for fld, name in ann.link_names():
        if name not in urdf.links:
            raise AnnotationError(f"{src}: {fld}: link {name!r} is not in {urdf.path.name}; links: {', '.join(links)}")
    for fld, name in ann.joint_names():
        if name not in urdf.joints or not urdf.joints[name].movable:
            raise AnnotationError(f"{src}: {fld}: joint {name!r} is not a movable joint of {urdf.path.name}; "
                                  f"movable joints: {', '.join(joints)}")
    if ann.base_link != urdf.root:
        raise AnnotationError(f"{src}: base_link: {ann.base_link!r} must be the URDF's root link {urdf.root!r}")
    covered = set(ann.actuated_joints) | {c.joint for c in ann.couplings}
    loose = [j for j in joints if j not in covered]
    if loose:
        raise AnnotationError(f"{src}: actuated_joints/couplings: movable joint(s) {', '.join(loose)} of "
                              f"{urdf.path.name} are neither actuated nor coupled")
    # The palm link must be the base or rigidly attached to it.
    if any(j.movable for j in urdf.chain_to(ann.palm.link)):
        raise AnnotationError(f"{src}: palm.link: {ann.palm.link!r} must be fixed to the base link")
    # Finger links must form a chain from the palm outward.
    for fname, f in ann.fingers.items():
        for i in range(1, len(f.links)):
            chain = [j.child for j in urdf.chain_to(f.links[i])]
            if f.links[i - 1] not in chain:
                raise AnnotationError(f"{src}: fingers.{fname}.links[{i}]: {f.links[i]!r} is not a descendant of "
                                      f"{f.links[i - 1]!r}")
    # Canonical poses within limits (after overrides).
    limits = {n: (j.lower, j.upper) for n, j in urdf.joints.items() if j.movable}
    limits.update({n: tuple(v) for n, v in ann.limits.items()})
    for pname in ann.poses:
        vec = ann.pose_vector(pname)
        for jn, v in zip(ann.actuated_joints, vec):
            lo, hi = limits[jn]
            if not lo - 1e-9 <= v <= hi + 1e-9:
                raise AnnotationError(f"{src}: poses.{pname}.{jn}: {v} is outside the joint limits [{lo}, {hi}]")
    for i, r in enumerate(ann.contact_regions):
        p, n = r.sample()
        if not (np.isfinite(p).all() and np.isfinite(n).all()):
            raise AnnotationError(f"{src}: contact_regions[{i}]: non-finite points or normals")


def load_description(annotation_path: str | Path, urdf: str | Path | None = None) -> HandDescription:
    """Load an annotation, the URDF it names, and check one against the other.

    ``urdf`` (absolute, or relative to the annotation file) replaces the annotation's ``urdf`` field, for hands
    whose URDF ships in another package and is found at run time.
    """
    annotation_path = Path(annotation_path).resolve()
    ann = load_annotation(annotation_path)
    given = str(urdf) if urdf is not None else ann.urdf
    urdf_path = (annotation_path.parent / given).resolve()
    if not urdf_path.is_file():
        raise AnnotationError(f"{annotation_path}: urdf: file {given!r} not found (looked at {urdf_path})")
    urdf = parse_urdf(urdf_path)
    _check(ann, urdf, annotation_path)
    return HandDescription(ann, annotation_path, urdf)
