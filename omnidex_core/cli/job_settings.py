"""Job settings in the config file: the ``[generate]``, ``[validate]`` and ``[ablate]`` tables of ``omnidex.toml``
give values to those commands' flags; a flag on the command line wins. One run is then one reviewable file:

    [generate]
    objects = ["mug_000", "bottle_000"]   # --objects mug_000,bottle_000
    per_type = 2                          # --per-type 2
    balance_parts = false                 # --random-parts
    weight = { vote = 1, "pad.normal" = 30 }   # --weight vote=1 --weight pad.normal=30

This module is the one place that maps a flag to its key: the flag's long name without its dashes, ``-`` read as
``_`` (:func:`setting_key`); an on/off pair (``--balance-parts/--random-parts``) is its first name, true or
false. A repeatable ``NAME=VALUE`` flag takes a table or a list of ``"NAME=VALUE"`` strings; a comma-separated flag
takes a list. Values are checked as the flag checks them; an unknown key or a bad value is an error naming the
file, the table and the key. The tables are read through click's ``default_map`` (the commands' defaults).
"""

from __future__ import annotations

from typing import Any

import typer

from ..errors import ConfigError

__all__ = ["JOB_COMMANDS", "setting_key", "job_default_map"]

#: The commands whose flags a table of the config file may set (the table has the command's name).
JOB_COMMANDS: tuple[str, ...] = ("generate", "validate", "ablate")


def setting_key(param) -> str | None:
    """The config key of a command's option (None for arguments and the help option)."""
    longs = [o for o in getattr(param, "opts", ()) if o.startswith("--")]
    if param.param_type_name != "option" or not longs or longs[0] == "--help":
        return None
    return longs[0][2:].replace("-", "_")


def _as_flag_value(param, value: Any) -> Any:
    """A TOML value in the form the flag takes on the command line."""
    def text(v: Any) -> str:
        return ("1" if v else "0") if isinstance(v, bool) else str(v)

    if param.multiple:
        if isinstance(value, dict):
            return [f"{k}={text(v)}" for k, v in value.items()]
        return [text(v) for v in value] if isinstance(value, list) else [text(value)]
    if isinstance(value, list):
        return ",".join(text(v) for v in value)
    return value


def job_default_map(ctx: typer.Context, table: dict[str, Any], command_name: str, source: str
                    ) -> dict[str, Any]:
    """click's ``default_map`` for ``command_name`` (a sub-command of ``ctx``'s group) from its config table:
    option name -> value, every key known and every value valid for its flag."""
    command = ctx.command.get_command(ctx, command_name)
    if command is None or not table:
        return {}
    keys = {k: p for p in command.params if (k := setting_key(p))}
    where = f"{source}: [{command_name}]"
    check_ctx = type(ctx)(command, parent=ctx, info_name=command_name)
    out: dict[str, Any] = {}
    for key, value in table.items():
        param = keys.get(key)
        if param is None:
            raise ConfigError(f"{where} {key} is not a flag of omnidex {command_name}; keys: {', '.join(keys)}")
        value = _as_flag_value(param, value)
        try:
            param.process_value(check_ctx, value)
        except typer.BadParameter as exc:
            raise ConfigError(f"{where} {key} = {value!r}: {exc.format_message()}") from None
        out[param.name] = value
    return out
