"""The OpenAI-compatible backend against a loopback stub server the tests start themselves:
what it sends (model, prompt, sampling per attempt, key) and how each kind of answer ends."""

from __future__ import annotations

import json
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from convert_samples import TOAST
from domains.errors import HybridPlanError
from learned.convert import ConverterError
from learned.convert.backends import make_converter
from learned.convert.openai_backend import API_KEY_ENV, OpenAIConverter

STEPS = "toast | bread | in | toaster => toast\nspread | butter, jam | on | toast\n"


class Stub(ThreadingHTTPServer):
    """Answers POST /v1/chat/completions with `self.reply` (status, body, delay) and keeps
    every request it was sent."""

    daemon_threads = True

    def __init__(self) -> None:
        super().__init__(("127.0.0.1", 0), Handler)
        self.requests: list[dict] = []
        self.reply: tuple[int, object, float] = (200, completion(STEPS), 0.0)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.server_address[1]}/v1"


class Handler(BaseHTTPRequestHandler):
    server: Stub

    def do_POST(self) -> None:  # noqa: N802 - the name http.server calls
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        self.server.requests.append({"path": self.path, "body": body,
                                     "authorization": self.headers.get("Authorization")})
        try:
            self._answer(*self.server.reply)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up first, as a time-out test wants

    def _answer(self, status: int, answer: object, delay: float) -> None:
        data = answer if isinstance(answer, bytes) else json.dumps(answer).encode()
        if delay < 0:  # dribble: headers at once, then a byte every -delay seconds
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            for byte in data:
                time.sleep(-delay)
                self.wfile.write(bytes([byte]))
                self.wfile.flush()
            return
        time.sleep(delay)
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, *args) -> None:  # keep the test output clean
        pass


def completion(content: str | None) -> dict:
    return {"id": "stub-1", "object": "chat.completion", "created": 0, "model": "stub-model",
            "choices": [{"index": 0, "finish_reason": "stop",
                         "message": {"role": "assistant", "content": content}}]}


@pytest.fixture
def stub():
    server = Stub()
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server
    server.shutdown()
    server.server_close()


def converter(stub: Stub, **options) -> OpenAIConverter:
    return OpenAIConverter(stub.url, "stub-model", api_key=options.pop("api_key", "secret"),
                           timeout=options.pop("timeout", 5.0), **options)


def test_a_well_formed_answer_comes_back_and_the_request_carries_the_prompt(stub):
    assert converter(stub).write_steps(TOAST, 0) == STEPS
    request = stub.requests[0]
    assert request["path"] == "/v1/chat/completions"
    assert request["authorization"] == "Bearer secret"
    body = request["body"]
    assert body["model"] == "stub-model"
    assert body["temperature"] == 0 and "seed" not in body
    roles = [m["role"] for m in body["messages"]]
    assert roles == ["system", "user", "assistant", "user"]  # one worked example, then the task
    system, last = body["messages"][0]["content"], body["messages"][-1]["content"]
    assert "pick-and-place" in system and "spread" in system
    assert "verb | object[, object ...] | relation | target [=> product]" in system
    assert "buttered toast with jam" in last and "bread, butter, jam" in last
    assert "Kitchen: toaster, knife, plate, cutting board" in last  # steps-v2: the kitchen a turn
    assert body["messages"][2]["content"].startswith("crack | egg | in | mixing bowl")


def test_later_attempts_sample_with_the_attempt_as_seed(stub):
    backend = converter(stub, temperature=0.7)
    backend.write_steps(TOAST, 1)
    backend.write_steps(TOAST, 3)
    sampled = [r["body"] for r in stub.requests]
    assert [(b["temperature"], b["seed"]) for b in sampled] == [(0.7, 1), (0.7, 3)]


def test_the_key_comes_from_the_environment_when_not_given(stub, monkeypatch):
    monkeypatch.setenv(API_KEY_ENV, "from-env")
    OpenAIConverter(stub.url, "stub-model", timeout=5.0).write_steps(TOAST, 0)
    assert stub.requests[-1]["authorization"] == "Bearer from-env"


def test_a_malformed_answer_is_returned_as_text_for_the_caller_to_judge(stub):
    stub.reply = (200, completion("Sure! First toast the bread, then spread the butter."), 0.0)
    assert converter(stub).write_steps(TOAST, 0).startswith("Sure! First toast")


@pytest.mark.parametrize("content", ["", "   \n", None])
def test_an_empty_answer_is_an_error(stub, content):
    stub.reply = (200, completion(content), 0.0)
    with pytest.raises(ConverterError, match=r"127\.0\.0\.1.*answered no text"):
        converter(stub).write_steps(TOAST, 0)


def test_an_answer_without_choices_is_an_error(stub):
    stub.reply = (200, {"id": "x", "object": "chat.completion", "created": 0, "model": "m",
                        "choices": []}, 0.0)
    with pytest.raises(ConverterError, match="answered no text"):
        converter(stub).write_steps(TOAST, 0)


@pytest.mark.parametrize("status", [500, 401])
def test_an_http_error_names_the_url_and_the_status(stub, status):
    stub.reply = (status, {"error": {"message": "stub refuses", "type": "x"}}, 0.0)
    with pytest.raises(ConverterError, match=rf"{stub.url}: HTTP {status} \(.*stub refuses"):
        converter(stub).write_steps(TOAST, 0)
    assert len(stub.requests) == 1  # no retries


@pytest.mark.parametrize("delay", [3.0, -0.05])  # silent for 3 s; a byte every 50 ms
def test_a_slow_server_is_abandoned_within_the_time_out(stub, delay):
    stub.reply = (200, completion(STEPS * 4), delay)
    began = time.monotonic()
    with pytest.raises(ConverterError, match="no answer within 0.5 s"):
        converter(stub, timeout=0.5).write_steps(TOAST, 0)
    assert time.monotonic() - began < 2.5


def test_no_server_is_an_error_naming_the_url():
    with socket.socket() as free:
        free.bind(("127.0.0.1", 0))
        port = free.getsockname()[1]
    url = f"http://127.0.0.1:{port}/v1"
    with pytest.raises(ConverterError, match=rf"{url}: cannot connect"):
        OpenAIConverter(url, "m", timeout=2.0).write_steps(TOAST, 0)


def test_the_factory_builds_it_and_refuses_unknown_backends_and_options(stub):
    backend = make_converter("openai", base_url=stub.url, model="stub-model", timeout=5.0)
    assert backend.name == "openai" and backend.write_steps(TOAST, 0) == STEPS
    with pytest.raises(HybridPlanError, match="unknown converter backend 'gpt'"):
        make_converter("gpt")
    with pytest.raises(HybridPlanError, match="backend 'openai'"):
        make_converter("openai", base_url=stub.url)
