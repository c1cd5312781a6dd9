"""The stack config: which plugin fills each role, plus run-wide settings.

Precedence (lowest first): built-in defaults < TOML file < ``--set key=value`` overrides. The file is the
``--config`` path, else ``$OMNIDEX_CONFIG``, else ``./omnidex.toml`` when it exists. Defaults run offline on a
CPU: hand ``leap``, simulator ``mujoco``, reasoner ``offline``, encoders ``pointnet`` + ``minilm``.

Plugin names that a user sets (file or override) are checked against the plugin registry at load time; an
unknown name is an error naming the key and the available names. Defaults are resolved when used.
"""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import ConfigError, validation_message
from .plugins import PluginRegistry, kind_noun

__all__ = ["StackConfig", "EncodersConfig", "load_config", "PLUGIN_KEYS", "CONFIG_ENV", "parse_override",
           "resolve_device", "DEVICES", "SEED_MAX"]

CONFIG_ENV = "OMNIDEX_CONFIG"
DEFAULT_FILE = "omnidex.toml"


#: The largest seed: seeds are stored as 64-bit signed integers (dataset manifests, Parquet columns).
SEED_MAX = 2**63 - 1

#: The ``device`` setting's values (``auto``: CUDA when torch sees one, else the CPU).
Device = Literal["auto", "cpu", "cuda"]
DEVICES: tuple[str, ...] = get_args(Device)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True, validate_by_name=True,
                              serialize_by_alias=True)


class EncodersConfig(_Strict):
    pointcloud: str = Field("pointnet", description="point-cloud encoder plugin")
    text: str = Field("minilm", description="text encoder plugin")


class StackConfig(_Strict):
    """Which plugin plays each role, and run-wide settings."""

    hand: str = Field("leap", description="hand plugin")
    sim: str = Field("mujoco", description="simulator plugin used for validation")
    reasoner: str = Field("offline", description="reasoning (LMM) backend plugin")
    reasoner_model: str | None = Field(None, description="model the reasoning backend asks for (e.g. gpt-4o); "
                                          "None: the backend's default")
    reasoner_api_base: str | None = Field(None, description="base URL of the reasoning backend's server "
                                             "(openai_compatible: vLLM, llama.cpp, Ollama)")
    objects: str = Field("builtin", description="object source plugin")
    encoders: EncodersConfig = Field(default_factory=EncodersConfig)
    seed: int = Field(0, ge=0, le=SEED_MAX, description="global random seed")
    device: Device = Field("auto", description="torch device; auto = cuda if present")
    # job settings: the flags of ``omnidex generate`` / ``validate`` / ``ablate`` by name (cli/job_settings.py);
    # ``validate_`` is the [validate] table (``validate`` is a pydantic method name)
    generate: dict[str, Any] = Field(default_factory=dict, description="omnidex generate's flags (flags win)")
    validate_: dict[str, Any] = Field(default_factory=dict, alias="validate",
                                      description="omnidex validate's flags (flags win)")
    ablate: dict[str, Any] = Field(default_factory=dict, description="omnidex ablate's flags (flags win)")

    def job_table(self, command: str) -> dict[str, Any]:
        """The config table of a job command (``generate``, ``validate``, ``ablate``)."""
        return dict(getattr(self, "validate_" if command == "validate" else command))

    def torch_device(self) -> str:
        """The torch device the ``device`` setting names on this machine (:func:`resolve_device`)."""
        return resolve_device(self.device)

    def plugin_choice(self, key: str) -> str:
        value: Any = self
        for part in key.split("."):
            value = getattr(value, part)
        return value

    def explicitly_set(self, key: str) -> bool:
        """Whether ``key`` (dotted) was given by the user rather than left at its default."""
        node: BaseModel = self
        parts = key.split(".")
        for part in parts[:-1]:
            if part not in node.model_fields_set:
                return False
            node = getattr(node, part)
        return parts[-1] in node.model_fields_set


def resolve_device(device: str) -> str:
    """``auto`` -> ``cuda`` when torch sees a CUDA device, else ``cpu``; ``cpu`` / ``cuda`` as given, except that
    ``cuda`` on a machine without one is an error naming the config key."""
    if device not in DEVICES:
        raise ConfigError(f"device = {device!r}: expected one of {', '.join(DEVICES)}")
    if device == "cpu":
        return "cpu"
    import torch

    if torch.cuda.is_available():
        return "cuda"
    if device == "cuda":
        raise ConfigError("device = 'cuda' (stack config key 'device') but torch sees no CUDA device "
                          f"(torch {torch.__version__}, built for CUDA {torch.version.cuda}); "
                          "use device = 'cpu' or 'auto'")
    return "cpu"


#: Config keys that name a plugin, and the plugin kind each names.
PLUGIN_KEYS: dict[str, str] = {
    "hand": "hands",
    "sim": "sims",
    "reasoner": "llms",
    "objects": "objects",
    "encoders.pointcloud": "encoders",
    "encoders.text": "encoders",
}


def parse_override(text: str) -> tuple[str, Any]:
    """``key=value`` -> (key, value); the value is read as a TOML literal when it is one, else as a string."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} must look like key=value (e.g. hand=leap)")
    key, raw = text.split("=", 1)
    key, raw = key.strip(), raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def _set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    node = data
    parts = key.split(".")
    for part in parts[:-1]:
        nxt = node.setdefault(part, {})
        if not isinstance(nxt, dict):
            raise ConfigError(f"cannot set {key!r}: {part!r} is not a table")
        node = nxt
    node[parts[-1]] = value


def _allowed_keys(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    for part in loc[:-1]:
        field = model.model_fields.get(str(part))
        ann = getattr(field, "annotation", None)
        if not (isinstance(ann, type) and issubclass(ann, BaseModel)):
            return []
        model = ann
    return sorted(f.alias or name for name, f in model.model_fields.items())


def _format_validation_error(err: ValidationError, source: str, override_keys: set[str] = frozenset()) -> str:
    """One line naming, per error, the file or ``--set`` that gave the key, the key and what is allowed."""
    where = lambda loc: "--set" if ".".join(map(str, loc)) in override_keys else source  # noqa: E731
    return validation_message(err, where, lambda loc: _allowed_keys(StackConfig, loc), model=StackConfig)


def resolve_config_path(path: str | os.PathLike[str] | None) -> Path | None:
    if path is not None:
        return Path(path)
    env = os.environ.get(CONFIG_ENV)
    if env:
        return Path(env)
    local = Path(DEFAULT_FILE)
    return local if local.is_file() else None


def load_config(path: str | os.PathLike[str] | None = None, overrides: list[str] | dict[str, Any] | None = None,
                registry: PluginRegistry | None = None) -> tuple[StackConfig, Path | None]:
    """Load the stack config; returns it with the file it came from (None = defaults only).

    With ``registry`` given, every plugin name that the file or the overrides set must be registered.
    """
    file = resolve_config_path(path)
    data: dict[str, Any] = {}
    source = str(file) if file else "config"
    if file is not None:
        named = f"config file {file}" + (f" (${CONFIG_ENV})" if path is None and os.environ.get(CONFIG_ENV) else "")
        try:
            data = tomllib.loads(file.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"{named} does not exist") from None
        except IsADirectoryError:
            raise ConfigError(f"{named} is a directory, not a TOML file") from None
        except UnicodeDecodeError as exc:
            raise ConfigError(f"{named}: not UTF-8 text (byte {exc.start}); save it as UTF-8") from None
        except OSError as exc:
            raise ConfigError(f"{named}: cannot be read: {exc.strerror or exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{file}: not valid TOML: {exc}") from None
    items = list(overrides.items() if isinstance(overrides, dict) else (parse_override(o) for o in overrides or []))
    for key, value in items:
        _set_dotted(data, key, value)
    override_keys = {key for key, _ in items}
    try:
        cfg = StackConfig.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_format_validation_error(exc, source, override_keys)) from None
    if registry is not None:
        check_plugin_names(cfg, registry, source, override_keys)
    return cfg, file


def check_plugin_names(cfg: StackConfig, registry: PluginRegistry, source: str = "config",
                       override_keys: set[str] = frozenset()) -> None:
    """Every plugin name the user set must be registered (the message names the key and the choices)."""
    for key, kind in PLUGIN_KEYS.items():
        if not cfg.explicitly_set(key):
            continue
        name = cfg.plugin_choice(key)
        if not registry.has(kind, name):
            names = ", ".join(registry.names(kind)) or "(none installed)"
            where = "--set" if key in override_keys else source
            raise ConfigError(f"{where}: {key} = {name!r} is not a known {kind_noun(kind)}; available: {names}")
