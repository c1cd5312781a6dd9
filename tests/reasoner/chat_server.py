"""A real HTTP server on 127.0.0.1 that speaks the OpenAI chat-completions protocol (stdlib ``http.server``), for
the litellm backends' tests. It answers each agent's request with the offline backend's reasoning on the request's
own inputs, unless the test scripted a fault for that request: ``timeout`` (sleeps past the client's timeout),
``500``, ``429``, ``malformed`` (a reply that is not JSON), ``schema`` (JSON that breaks the agent's schema)."""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

from omnidex_core.reasoner.agents import AGENTS
from omnidex_core.reasoner.backend import AgentRequest


class ChatServer:
    def __init__(self, sleep_s: float = 2.0):
        self.actions: list[str] = []
        self.requests: list[dict] = []
        self.headers: list[dict] = []
        self.sleep_s = sleep_s
        self.lock = threading.Lock()
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):  # quiet
                pass

            def do_POST(self):
                body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", 0))) or b"{}")
                with outer.lock:
                    outer.requests.append(body)
                    outer.headers.append(dict(self.headers))
                    action = outer.actions.pop(0) if outer.actions else "ok"
                if action == "timeout":
                    time.sleep(outer.sleep_s)
                    action = "ok"
                if action in ("500", "429"):
                    self._send(int(action), {"error": {"message": f"injected {action}", "type": "server_error"}})
                    return
                if action == "malformed":
                    content = "Sure! Here is the grasp: {not json"
                elif action == "schema":
                    content = json.dumps({"answer": "power grasp"})
                else:
                    content = json.dumps(outer.answer(body))
                self._send(200, {"id": "chatcmpl-test", "object": "chat.completion", "created": 0,
                                 "model": body.get("model", "test"),
                                 "choices": [{"index": 0, "finish_reason": "stop",
                                              "message": {"role": "assistant", "content": content}}],
                                 "usage": {"prompt_tokens": 100, "completion_tokens": 20, "total_tokens": 120}})

            def _send(self, code, doc):
                data = json.dumps(doc).encode()
                try:
                    self.send_response(code)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout)
                    pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"

    @staticmethod
    def answer(body: dict) -> dict:
        from omnidex_plugins.llms.offline.classifier import OfflineBackend

        agent = body["response_format"]["json_schema"]["name"]
        texts = []
        for m in body["messages"]:
            c = m["content"]
            texts += [c] if isinstance(c, str) else [p.get("text", "") for p in c if p.get("type") == "text"]
        user = next(t for t in texts if t.startswith("Inputs:\n"))
        payload = AGENTS[agent].input.model_validate_json(user.split("\n", 1)[1].split("\n\nAnswer schema:", 1)[0])
        return OfflineBackend().complete(AgentRequest(agent, "", "", payload, {})).data

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()
