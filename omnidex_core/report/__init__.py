"""Reports about datasets: ``build_report`` writes one self-contained HTML page (``omnidex report``)."""

from .html import build_report, gallery_grasps

__all__ = ["build_report", "gallery_grasps"]
