"""Built-in reasoning backends through litellm (pinned in the ``llm`` extra): ``openai`` (GPT-4o, GPT-4o-mini),
``qwen`` (DashScope's OpenAI-compatible endpoint; Qwen2.5-VL 7B / 72B) and ``openai_compatible`` (any base URL:
vLLM, a llama.cpp server, Ollama). One module per provider route (:mod:`.routes`), one client (:mod:`.client`).
API keys come only from environment variables (``OPENAI_API_KEY``, ``DASHSCOPE_API_KEY``,
``OPENAI_COMPATIBLE_API_KEY``); they are never logged or stored."""

from __future__ import annotations

from omnidex_core.hookspecs import hookimpl

from .routes import ROUTES


def _factory(route: str):
    def make(**kwargs):
        from .client import LiteLLMBackend

        return LiteLLMBackend(ROUTES[route], **kwargs)

    make.__name__ = f"make_{route}"
    return make


@hookimpl
def register_llms(register):
    for name, route in ROUTES.items():
        register(name, _factory(name), requires=["litellm"], extra="llm", description=route.description)
