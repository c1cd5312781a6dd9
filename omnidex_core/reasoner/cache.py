"""Content-addressed on-disk cache of backend answers: the key hashes the backend and model, the messages, the
images and the schema, so a rerun or a benchmark replays what a model said, offline and at no cost.

    cache = ResponseCache(cache_dir() / "reasoner" / "responses")
    key = cache.key(backend, request)
    reply = cache.get(key) or backend.complete(request)
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from ..fileio import atomic_write_text
from .backend import AgentReply, AgentRequest, ReasoningBackend

__all__ = ["ResponseCache", "request_key"]


def request_key(backend: ReasoningBackend, request: AgentRequest) -> str:
    h = hashlib.sha256()
    for part in (backend.name, backend.model, request.agent, request.system, request.user,
                 json.dumps(request.schema, sort_keys=True), request.repair_of or ""):
        h.update(part.encode())
        h.update(b"\0")
    for img in request.images:
        h.update(hashlib.sha256(img).digest())
    return h.hexdigest()


class ResponseCache:
    def __init__(self, root: str | os.PathLike[str]):
        self.root = Path(root)

    def _path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> AgentReply | None:
        p = self._path(key)
        if not p.is_file():
            return None
        try:
            doc = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            return None
        return AgentReply(doc.get("data"), doc.get("text", ""))

    def put(self, key: str, reply: AgentReply) -> None:
        p = self._path(key)
        atomic_write_text(p, json.dumps({"data": reply.data, "text": reply.text}))
