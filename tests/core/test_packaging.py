"""What a built wheel holds: every source folder is a package the setup's finder ships, and DataGen's public API.

An editable install imports from the source tree, so a folder without ``__init__.py`` still imports there; a wheel
(a Ray worker's, the GPU check's) leaves it out. The full wheel round trip (build, install in a fresh venv, import
every subpackage, a tiny ``omnidex generate``) is ``scripts/check_wheel.sh``, which CI runs.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _source_packages() -> set[str]:
    """Dotted names of the folders under omnidex_core/ and plugins/ that hold .py files, as they are installed."""
    out = set()
    for top, name in (("omnidex_core", "omnidex_core"), ("plugins", "omnidex_plugins")):
        for py in (ROOT / top).rglob("*.py"):
            rel = py.parent.relative_to(ROOT / top)
            if "__pycache__" in rel.parts:
                continue
            out.add(".".join((name, *rel.parts)))
    return out


def _setup_packages() -> tuple[list[str], dict[str, str]]:
    """The packages and package_dir that setup.py hands to setuptools (its finder run as a build runs it)."""
    code = ("import json, setuptools, distutils.core as dc; d = dc.run_setup('setup.py', stop_after='init'); "
            "print(json.dumps([d.packages, d.package_dir]))")
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    import json

    packages, package_dir = json.loads(res.stdout.strip().splitlines()[-1])
    return packages, package_dir


def test_every_source_folder_is_a_shipped_package():
    packages, package_dir = _setup_packages()
    missing = sorted(_source_packages() - set(packages))
    assert not missing, f"folders with .py files that a wheel would leave out (add an __init__.py): {missing}"
    assert package_dir.get("omnidex_plugins") == "plugins"
    for pkg in packages:  # each shipped package is a real folder with an __init__.py
        parts = pkg.split(".")
        folder = ROOT / (package_dir["omnidex_plugins"] if parts[0] == "omnidex_plugins" else parts[0])
        assert (folder.joinpath(*parts[1:]) / "__init__.py").is_file(), pkg


def test_datagen_public_api_resolves():
    import omnidex_core.datagen as datagen

    assert "GenerateConfig" in datagen.__all__ and "run_generate" in datagen.__all__
    for name in datagen.__all__:
        assert getattr(datagen, name) is not None, name
    from omnidex_core.datagen.pipeline import run_generate
    from omnidex_core.datagen.settings import GenerateConfig

    assert datagen.GenerateConfig is GenerateConfig and datagen.run_generate is run_generate


def test_datagen_settings_import_light():
    """The settings (what the CLI, a manifest check and the later stages read), the work units and the report
    formatting load no torch, mesh or simulator library, and the settings validate a job the way generation does."""
    code = ("import sys; from omnidex_core.datagen import GenerateConfig; "
            "from omnidex_core.datagen.settings import OptimConfig, StatesConfig; "
            "from omnidex_core.datagen.units import plan_units; from omnidex_core.datagen.report import format_table; "
            "c = GenerateConfig(objects=['mug'], types=[1], states={'squeeze_force': 4}); "
            "heavy = [m for m in ('torch', 'trimesh', 'mujoco', 'pyarrow', 'pandas') if m in sys.modules]; "
            "print(c.method, OptimConfig().steps, StatesConfig().squeeze_force, heavy)")
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["omnidex", "300", "8.0", "[]"]
    bad = subprocess.run([sys.executable, "-c", "from omnidex_core.datagen import GenerateConfig; "
                          "GenerateConfig(objects=['mug'], types=[1], states={'squeez_force': 4})"],
                         cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and "squeez_force" in bad.stderr
