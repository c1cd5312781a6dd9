"""The ``ReasoningBackend`` interface: one chat request (text + images + a JSON schema) -> one JSON answer.

Backends are ``llms`` plugins (``register_llms`` hook; built-in ``offline`` and, through litellm, ``openai``,
``qwen`` and ``openai_compatible``). A backend returns the answer's JSON (a dict); the pipeline validates it into
the agent's output model and, for backends that talk to a model, asks once for a repair when it does not fit.

    class MyBackend(ReasoningBackend):
        name = "mine"
        def complete(self, request: AgentRequest) -> AgentReply: ...
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel

__all__ = ["AgentRequest", "AgentReply", "Usage", "ReasoningBackend"]


@dataclass
class Usage:
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cost_usd: float = 0.0
    requests: int = 0
    cached: int = 0

    def add(self, other: "Usage") -> None:
        self.prompt_tokens += other.prompt_tokens
        self.completion_tokens += other.completion_tokens
        self.cost_usd += other.cost_usd
        self.requests += other.requests
        self.cached += other.cached

    def to_json(self) -> dict[str, Any]:
        return dict(prompt_tokens=self.prompt_tokens, completion_tokens=self.completion_tokens,
                    cost_usd=round(self.cost_usd, 6), requests=self.requests, cached=self.cached)


@dataclass
class AgentRequest:
    """One agent step. ``payload`` is the agent's input model (what the text shows, structured); ``images`` PNG
    bytes of the views (empty without vision); ``schema`` the output model's JSON schema."""

    agent: str
    system: str
    user: str
    payload: BaseModel
    schema: dict[str, Any]
    images: list[bytes] = field(default_factory=list)
    repair_of: str | None = None  # the invalid answer a repair request follows up, with the reason in ``user``


@dataclass
class AgentReply:
    data: dict[str, Any] | None  # the parsed JSON object, None when the text was not JSON
    text: str = ""
    usage: Usage = field(default_factory=Usage)


class ReasoningBackend(ABC):
    """A model that answers agent requests. ``vision``: whether it takes images; ``cacheable``: whether answers
    go through the on-disk response cache (a model over a network: yes; the deterministic offline one: no)."""

    name: str = ""
    model: str = ""
    vision: bool = False
    cacheable: bool = True
    repairable: bool = True

    @abstractmethod
    def complete(self, request: AgentRequest) -> AgentReply:
        """Answer one request; raise :class:`omnidex_core.reasoner.errors.BackendError` when it cannot be had
        (after the backend's own retries)."""

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "model": self.model, "vision": self.vision}
