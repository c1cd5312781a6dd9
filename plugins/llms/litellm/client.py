"""One litellm client for every route: chat completions with a JSON-schema response format, images as base64
data URLs for vision models, bounded retries, usage and cost.

Faults: a timeout, a connection error, HTTP 429 or a 5xx is retried up to ``max_retries`` times with exponential
backoff (``backoff_s`` doubling, at most ``backoff_max_s``); after that, or on any other error (401, 400), the
request raises :class:`BackendError` with the reason (the grasp is then recorded as failed). A reply that is not a
JSON object comes back as ``data=None`` and the pipeline asks once for a repair.
"""

from __future__ import annotations

import base64
import json
import os
import re
import time
import warnings
from typing import Any

from omnidex_core.errors import BackendError, ReasonerError
from omnidex_core.reasoner.backend import AgentReply, AgentRequest, ReasoningBackend, Usage

from .routes import Route

__all__ = ["LiteLLMBackend", "parse_json"]

_FENCE = re.compile(r"^\s*```(?:json)?\s*(.*?)\s*```\s*$", re.S)


def parse_json(text: str) -> dict[str, Any] | None:
    """The JSON object in a reply (a fenced block allowed), None when there is none."""
    m = _FENCE.match(text or "")
    body = m.group(1) if m else (text or "")
    try:
        data = json.loads(body)
    except (json.JSONDecodeError, TypeError):
        return None
    return data if isinstance(data, dict) else None


class LiteLLMBackend(ReasoningBackend):
    cacheable = True
    repairable = True

    def __init__(self, route: Route, model: str | None = None, api_base: str | None = None, timeout_s: float = 60.0,
                 max_retries: int = 3, backoff_s: float = 1.0, backoff_max_s: float = 8.0,
                 vision: bool | None = None, temperature: float = 0.0, **_: Any):
        self.route = route
        self.name = route.name
        self.model = model or route.default_model or ""
        if not self.model:
            raise ReasonerError(f"--model: backend {route.name!r} needs a model name (e.g. --model qwen2.5-vl-7b)")
        self.api_base = api_base or route.api_base
        if route.name == "openai_compatible" and not self.api_base:
            raise ReasonerError("--api-base: backend 'openai_compatible' needs the server's base URL "
                                "(e.g. --api-base http://127.0.0.1:8000/v1)")
        self.timeout_s, self.max_retries = float(timeout_s), int(max_retries)
        self.backoff_s, self.backoff_max_s = float(backoff_s), float(backoff_max_s)
        self.temperature = temperature
        known = any(frag in self.model.lower() for frag in route.vision_models)
        self.vision = known if vision is None else bool(vision)
        self._warned = False

    # -- helpers -----------------------------------------------------------------------------------------------
    def _key(self) -> str | None:
        key = os.environ.get(self.route.key_env)
        if not key and self.route.key_required:
            raise BackendError(f"backend {self.name!r}: set the API key in the environment variable "
                               f"{self.route.key_env}")
        return key or "none"

    def _messages(self, request: AgentRequest) -> list[dict[str, Any]]:
        content: Any = request.user
        if request.images:
            if self.vision:
                content = [{"type": "text", "text": request.user}] + [
                    {"type": "image_url", "image_url": {"url": "data:image/png;base64," +
                                                        base64.b64encode(img).decode()}} for img in request.images]
            elif not self._warned:
                warnings.warn(f"model {self.model!r} takes no images: sending text only", stacklevel=2)
                self._warned = True
        msgs = [{"role": "system", "content": request.system}, {"role": "user", "content": content}]
        if request.repair_of is not None:
            msgs.insert(2, {"role": "assistant", "content": request.repair_of})
            msgs.append({"role": "user", "content": request.user.rsplit("\n\n", 1)[-1]})
            msgs[1] = {"role": "user", "content": content if not isinstance(content, str)
                       else request.user.rsplit("\n\nYour previous answer", 1)[0]}
        return msgs

    @staticmethod
    def _retryable(exc: Exception) -> bool:
        import litellm

        retry_types = tuple(t for t in (getattr(litellm, n, None) for n in (
            "Timeout", "APIConnectionError", "RateLimitError", "InternalServerError", "ServiceUnavailableError"))
            if isinstance(t, type))
        if isinstance(exc, retry_types):
            return True
        status = getattr(exc, "status_code", None)
        return isinstance(status, int) and (status == 429 or status >= 500)

    # -- the request -------------------------------------------------------------------------------------------
    def complete(self, request: AgentRequest) -> AgentReply:
        os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")  # prices from the wheel, not the network
        import litellm

        key = self._key()
        kwargs = dict(model=f"openai/{self.model}", messages=self._messages(request), api_key=key,
                      timeout=self.timeout_s, temperature=self.temperature, max_retries=0,
                      response_format={"type": "json_schema",
                                       "json_schema": {"name": request.agent, "schema": request.schema}})
        if self.api_base:
            kwargs["api_base"] = self.api_base
        last = ""
        for attempt in range(self.max_retries + 1):
            try:
                with warnings.catch_warnings():  # litellm's own pydantic serializer noise
                    warnings.filterwarnings("ignore", message="Pydantic serializer warnings")
                    resp = litellm.completion(**kwargs)
            except Exception as exc:  # litellm maps every provider error onto its exception types
                last = f"{type(exc).__name__}: {_clean(str(exc), key)}"
                if not self._retryable(exc) or attempt == self.max_retries:
                    break
                time.sleep(min(self.backoff_max_s, self.backoff_s * 2 ** attempt))
                continue
            text = (resp.choices[0].message.content or "") if resp.choices else ""
            u = getattr(resp, "usage", None)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    cost = float(litellm.completion_cost(completion_response=resp) or 0.0)
            except Exception:  # unknown model prices
                cost = 0.0
            usage = Usage(prompt_tokens=int(getattr(u, "prompt_tokens", 0) or 0),
                          completion_tokens=int(getattr(u, "completion_tokens", 0) or 0), cost_usd=cost, requests=1)
            return AgentReply(parse_json(text), text, usage)
        raise BackendError(f"{self.name} ({self.model}): no answer after {attempt + 1} attempt(s): {last[:300]}")


def _clean(text: str, key: str | None) -> str:
    """An error message with the key (if it appears) masked."""
    if key and key != "none" and key in text:
        text = text.replace(key, "***")
    return text.splitlines()[0] if text else text
