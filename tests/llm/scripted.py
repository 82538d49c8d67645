"""A real OpenAI-compatible chat-completions server on loopback that answers from a script.

`ScriptedServer(script)` listens on 127.0.0.1 on a free port in a thread; `script(request, number)` gets the
JSON body of each POST /v1/chat/completions (numbered from 0) and returns a Reply: a status, the assistant's
text or a raw body, headers, a delay before answering and a drip interval between body bytes. Every request
is kept in `requests` with its headers and arrival time, so tests check what was sent and when.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

from app.library.loader import load_templates


@dataclass
class Reply:
    """One scripted answer; `content` becomes a chat completion, `body` is sent as it is."""

    content: str | None = None
    status: int = 200
    body: str | None = None
    headers: dict[str, str] = field(default_factory=dict)
    delay_s: float = 0.0
    drip_s: float | None = None

    def payload(self) -> bytes:
        if self.body is not None:
            return self.body.encode()
        completion = {
            "id": "chatcmpl-scripted",
            "object": "chat.completion",
            "model": "scripted",
            "choices": [
                {"index": 0, "message": {"role": "assistant", "content": self.content}, "finish_reason": "stop"}
            ],
            "usage": {"prompt_tokens": 100, "completion_tokens": 20, "total_tokens": 120},
        }
        return json.dumps(completion).encode()


@dataclass
class Received:
    body: dict[str, Any]
    headers: dict[str, str]
    at: float

    @property
    def user_text(self) -> str:
        return "\n".join(m["content"] for m in self.body["messages"] if m["role"] == "user")

    @property
    def all_text(self) -> str:
        return "\n".join(m["content"] for m in self.body["messages"])


Script = Callable[[dict[str, Any], int], Reply]


class ScriptedServer:
    """Serve `script` until closed; use as a context manager."""

    def __init__(self, script: Script) -> None:
        self.script = script
        self.requests: list[Received] = []
        self._lock = threading.Lock()
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), self._handler())
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(target=self._httpd.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self._httpd.server_address[1]}/v1"

    def __enter__(self) -> ScriptedServer:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=2)

    def _handler(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, format: str, *args: Any) -> None:  # noqa: A002  quiet tests
                return None

            def do_POST(self) -> None:  # noqa: N802  http.server's naming
                try:
                    self._answer()
                except (BrokenPipeError, ConnectionResetError, TimeoutError, OSError):
                    return  # the client gave up (a deadline): that is the point of the test

            def _answer(self) -> None:
                length = int(self.headers.get("Content-Length", "0"))
                body = json.loads(self.rfile.read(length) or b"{}")
                with server._lock:
                    number = len(server.requests)
                    server.requests.append(Received(body, dict(self.headers.items()), time.monotonic()))
                if not self.path.endswith("/chat/completions"):
                    reply = Reply(status=404, body='{"error": {"message": "not found"}}')
                else:
                    reply = server.script(body, number)
                time.sleep(reply.delay_s)
                data = reply.payload()
                self.send_response(reply.status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                for name, value in reply.headers.items():
                    self.send_header(name, value)
                self.end_headers()
                if reply.drip_s is None:
                    self.wfile.write(data)
                    return
                for index in range(len(data)):
                    self.wfile.write(data[index : index + 1])
                    self.wfile.flush()
                    time.sleep(reply.drip_s)

        return Handler


# --- scripted models ------------------------------------------------------------------------------------


def purpose_of(body: dict[str, Any]) -> str:
    """Which question this is, read from the prompt as a real model would: the interpreter's match, fill,
    formulate or repair, the route generator's "routes", or the "self_check" of unverified requirements."""
    system = body["messages"][0]["content"]
    if system.startswith("You plan routes"):
        return "routes"
    if system.startswith("You review a route plan"):
        return "self_check"
    text = "\n".join(m["content"] for m in body["messages"])
    if "Template library:" in text:
        return "match"
    if "not valid" in body["messages"][-1]["content"]:
        return "repair"
    return "formulate" if "No template of the library fits" in text else "fill"


def template_of(body: dict[str, Any]) -> Any:
    """The library template whose example request is quoted in the conversation, the scripted model's 'reading'."""
    conversation = body["messages"][1]["content"].split("<<<", 1)[-1]
    for template in load_templates():
        if template.example_request in conversation:
            return template
    return None


def spec_json(template: Any, drop_last: bool = False) -> str:
    spec = template.example_spec.model_dump(mode="json")
    if drop_last:
        spec["locations"] = spec["locations"][:-1]
    return json.dumps(spec)


def competent(*, prose: bool = False, match: bool = True) -> Script:
    """Picks the template whose example is the request and answers its example spec; `prose` wraps the JSON
    in words (as a server without structured output would); `match=False` always says none fits."""

    def script(body: dict[str, Any], number: int) -> Reply:
        template = template_of(body)
        if purpose_of(body) == "match":
            answer = json.dumps({"template": template.id if match and template else "none", "reason": "scripted"})
        else:
            answer = spec_json(template)
        return Reply(f"Here is the answer:\n```json\n{answer}\n```\nDone." if prose else answer)

    return script


def wrong_counts() -> Script:
    """Matches correctly but leaves the last location out of the spec (the paper's 'missing city')."""

    def script(body: dict[str, Any], number: int) -> Reply:
        template = template_of(body)
        if purpose_of(body) == "match":
            return Reply(json.dumps({"template": template.id}))
        return Reply(spec_json(template, drop_last=True))

    return script


def invalid_json() -> Script:
    return lambda body, number: Reply("Sure! The route is {depot -> A -> B, roughly")


def violation_then_repair() -> Script:
    """The first spec names a start that is not a location; the repair (which quotes the error) is right."""

    def script(body: dict[str, Any], number: int) -> Reply:
        template = template_of(body)
        purpose = purpose_of(body)
        if purpose == "match":
            return Reply(json.dumps({"template": template.id}))
        if purpose == "repair":
            return Reply(spec_json(template))
        spec = json.loads(spec_json(template))
        spec["routes"] = {"count": 1, "start": "Atlantis"}
        return Reply(json.dumps(spec))

    return script


def status(code: int, headers: dict[str, str] | None = None, then: Script | None = None, times: int = 10**9) -> Script:
    """Answer `code` for the first `times` requests, then follow `then`."""

    def script(body: dict[str, Any], number: int) -> Reply:
        if number < times or then is None:
            return Reply(
                status=code, body=json.dumps({"error": {"message": f"scripted {code}"}}), headers=headers or {}
            )
        return then(body, number)

    return script


def no_json_schema(then: Script) -> Script:
    """A server without structured output: 400 naming response_format whenever it is sent."""

    def script(body: dict[str, Any], number: int) -> Reply:
        if "response_format" in body:
            message = "response_format of type json_schema is not supported by this server"
            return Reply(status=400, body=json.dumps({"error": {"message": message, "type": "invalid_request_error"}}))
        return then(body, number)

    return script
