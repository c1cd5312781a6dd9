"""The benchmark suite's protocol (``benchmarks/suite.py``, ``make bench``).

A suite benchmark takes ``--smoke`` (its smallest setting: seconds, the figures meaningless; the tests run it so a
benchmark cannot rot) and ``--suite-json FILE`` (it writes its headline figures there, one object per figure:
``benchmark``, ``figure``, ``value`` as printed, ``target`` and ``met``: true / false, or null where the figure
has no target). It makes the small data it needs itself and prints its own detailed figures as before.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict, dataclass
from pathlib import Path

__all__ = ["Figure", "add_suite_args", "write_figures"]


@dataclass
class Figure:
    benchmark: str
    figure: str
    value: str
    target: str = "reported"
    met: bool | None = None


def add_suite_args(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--smoke", action="store_true", help="the smallest setting (seconds; what the tests run)")
    ap.add_argument("--suite-json", default=None, help="also write the headline figures to this JSON file "
                    "(benchmarks/suite.py reads it)")


def write_figures(args: argparse.Namespace, figures: list[Figure]) -> None:
    if args.suite_json:
        Path(args.suite_json).write_text(json.dumps([asdict(f) for f in figures], indent=1))
