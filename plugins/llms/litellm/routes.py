"""The provider routes: default model, base URL, the environment variable holding the key, and which models see
images. Adding a provider that speaks the OpenAI protocol is one more entry here."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Route", "ROUTES"]


@dataclass(frozen=True)
class Route:
    name: str
    default_model: str | None
    api_base: str | None
    key_env: str
    key_required: bool
    vision_models: tuple[str, ...]  # model-name fragments of vision models (lower case)
    description: str


ROUTES: dict[str, Route] = {
    "openai": Route("openai", "gpt-4o", None, "OPENAI_API_KEY", True, ("gpt-4o", "gpt-4.1", "gpt-5", "o4"),
                    "OpenAI chat models through litellm (gpt-4o, gpt-4o-mini); key in OPENAI_API_KEY"),
    "qwen": Route("qwen", "qwen2.5-vl-72b-instruct", "https://dashscope-intl.aliyuncs.com/compatible-mode/v1",
                  "DASHSCOPE_API_KEY", True, ("-vl", "vl-"),
                  "Qwen through DashScope's OpenAI-compatible endpoint (qwen2.5-vl-7b/72b-instruct); key in "
                  "DASHSCOPE_API_KEY"),
    "openai_compatible": Route("openai_compatible", None, None, "OPENAI_COMPATIBLE_API_KEY", False,
                               ("-vl", "vl-", "vision", "llava", "gpt-4o"),
                               "any OpenAI-compatible server (vLLM, llama.cpp server, Ollama): --api-base URL "
                               "--model NAME; optional key in OPENAI_COMPATIBLE_API_KEY"),
}
