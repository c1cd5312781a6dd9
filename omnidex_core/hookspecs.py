"""Hook specifications: one hook per kind of plugin.

Every hook receives a ``register`` callback; the core (not the plugin) handles names, duplicates and
availability. Built-in plugins use exactly these hooks, through entry points in the group ``omnidex``.

``register(name, factory, *, requires=(), extra=None, description="", aliases=())``
    name: the name users put in the config / on the command line (e.g. ``"leap"``).
    factory: a zero-argument-or-keyword callable returning the implementation; it is called lazily, so import
        heavy libraries inside it, not at module level.
    requires: importable module names the factory needs; if one is missing the plugin is listed as
        unavailable ("pybullet is not installed: pip install omnidex[sims]") instead of breaking discovery.
    extra: the pip extra of ``omnidex`` that installs ``requires`` (used in that message).

Example (a hand plugin module named in ``[project.entry-points.omnidex]``)::

    from omnidex_core.hookspecs import hookimpl

    @hookimpl
    def register_hands(register):
        register("my_hand", make_my_hand, description="My 3-finger gripper")
"""

from __future__ import annotations

import pluggy

PROJECT = "omnidex"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)

__all__ = ["PROJECT", "hookspec", "hookimpl", "KINDS"]

#: Plugin kinds, in display order, and the hook that registers each.
KINDS: dict[str, str] = {
    "hands": "register_hands",
    "sims": "register_sims",
    "llms": "register_llms",
    "encoders": "register_encoders",
    "objects": "register_objects",
}


@hookspec
def register_hands(register):
    """Register hand models. The factory returns an ``omnidex_core.hands.HandModel``."""


@hookspec
def register_sims(register):
    """Register simulator backends. The factory returns an ``omnidex_core.sim.SimBackend``."""


@hookspec
def register_llms(register):
    """Register reasoning backends (LMMs). The factory returns an ``omnidex_core.reasoner.ReasoningBackend``."""


@hookspec
def register_encoders(register):
    """Register encoders. The factory returns a ``PointCloudEncoder`` or a ``TextEncoder``."""


@hookspec
def register_objects(register):
    """Register object sources. The factory returns an ``omnidex_core.objects.ObjectSource``."""


@hookspec
def register_commands(cli):
    """Add commands to the ``omnidex`` CLI. ``cli`` is the root ``typer.Typer``; call ``cli.command()`` or
    ``cli.add_typer()`` on it. Called once per process, when the CLI first needs the plugins' commands (a command
    name that is not a core one, or the list of commands in ``omnidex --help``; a core command loads no plugin)."""
