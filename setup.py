"""Package layout only (metadata lives in pyproject.toml).

The repository keeps built-in plugins under ``plugins/`` (hands, sims, llms, encoders, objects); they are
installed as the importable package ``omnidex_plugins``.
"""

from setuptools import find_packages, setup

core = find_packages(include=["omnidex_core", "omnidex_core.*"])
plugins = ["omnidex_plugins"] + [f"omnidex_plugins.{p}" for p in find_packages("plugins")]

setup(packages=core + plugins, package_dir={"omnidex_plugins": "plugins"})
