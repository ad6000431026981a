"""`hybridplan serve`: the HTTP service answers what the library call answers, and bad
input is a 4xx with the library's one-line message, never a 500."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import threading
import time
from collections.abc import Iterator

import httpx
import pytest
import uvicorn
from fastapi.testclient import TestClient

from domains.errors import HybridPlanError
from hybridplan.cli import main
from hybridplan.commands.recipes import listing
from hybridplan.pipeline import plan_and_verify
from hybridplan.serve import PlanCall, ServeOptions, create_app

CLUB = ["bread", "turkey", "ham", "bacon", "lettuce", "tomato", "cheddar cheese", "mayonnaise"]
# shallot is no ingredient of the soup: it stands in for the onion
SOUP = ["butter", "shallot", "carrot", "celery", "chicken", "chicken broth", "egg noodles", "salt",
        "pepper", "parsley"]


@pytest.fixture(scope="module")
def client():
    options = ServeOptions(max_time_limit=60.0, max_body_bytes=16 * 1024, workers=1)
    with TestClient(create_app(options)) as client:
        yield client


def without_timings(report: dict) -> dict:
    return {key: value for key, value in report.items() if key != "timings"}


def library_error(*args, **kwargs) -> str:
    with pytest.raises(HybridPlanError) as caught:
        plan_and_verify(*args, **kwargs)
    return str(caught.value)


def test_health_and_the_openapi_page(client):
    health = client.get("/health")
    assert health.status_code == 200 and health.json()["status"] == "ok"
    paths = client.get("/openapi.json").json()["paths"]
    assert {"/plan", "/health", "/recipes"} <= set(paths)
    body = paths["/plan"]["post"]["requestBody"]["content"]["application/json"]["schema"]
    assert body["required"] == ["recipe", "ingredients"]
    assert client.get("/docs").status_code == 200


def test_recipes_lists_what_the_command_line_lists(client):
    answer = client.get("/recipes")
    assert answer.status_code == 200
    assert answer.json() == listing(check=False, time_limit=None)
    assert "club sandwich" in {r["name"] for r in answer.json()["recipes"]}


@pytest.mark.parametrize("request_body", [
    {"recipe": "club sandwich", "ingredients": CLUB},
    {"recipe": "chicken noodle soup", "ingredients": SOUP, "beams": 1, "repair": False},
], ids=["known", "stand-in"])
def test_a_plan_is_the_library_calls_report(client, request_body):
    answer = client.post("/plan", json=request_body)
    assert answer.status_code == 200
    report = answer.json()
    expected = plan_and_verify(request_body["recipe"], request_body["ingredients"],
                               beams=request_body.get("beams", 3), repair=request_body.get("repair", True))
    assert without_timings(report) == without_timings(expected.to_dict())
    assert report["schema"] == "hybridplan.plan_report/1" and report["steps"]
    assert set(report["timings"]) >= {"resolve", "propose", "validate"}


def test_the_stand_in_is_reported(client):
    report = client.post("/plan", json={"recipe": "chicken noodle soup", "ingredients": SOUP}).json()
    assert report["resolved"]["stand_ins"] == {"shallot": "onion"}
    assert report["status"] in ("verified", "repaired")


# Each bad request, and the library call that refuses it with the same message.
LIBRARY_REFUSALS = [
    ({"recipe": "quarterly tax filing", "ingredients": ["bread"]},
     lambda: library_error("quarterly tax filing", ["bread"])),
    ({"recipe": "club sandwich", "ingredients": []}, lambda: library_error("club sandwich", [])),
    ({"recipe": "club sandwich", "ingredients": "bread, ham"},
     lambda: library_error("club sandwich", "bread, ham")),
    ({"recipe": "club sandwich", "ingredients": ["bread", 7]},
     lambda: library_error("club sandwich", ["bread", 7])),
    ({"recipe": 3, "ingredients": ["bread"]}, lambda: library_error(3, ["bread"])),
    ({"recipe": "club sandwich", "ingredients": ["bread", "Bread"]},
     lambda: library_error("club sandwich", ["bread", "Bread"])),
    ({"recipe": "club sandwich", "ingredients": [f"thing {i}" for i in range(501)]},
     lambda: library_error("club sandwich", [f"thing {i}" for i in range(501)])),
    ({"recipe": "club sandwich", "ingredients": CLUB, "beams": "3"},
     lambda: library_error("club sandwich", CLUB, beams="3")),
    ({"recipe": "club sandwich", "ingredients": CLUB, "beams": 0},
     lambda: library_error("club sandwich", CLUB, beams=0)),
    ({"recipe": "club sandwich", "ingredients": CLUB, "time_limit": -1},
     lambda: library_error("club sandwich", CLUB, time_limit=-1)),
]


@pytest.mark.parametrize("body, message", LIBRARY_REFUSALS,
                         ids=["unknown recipe", "no ingredients", "a string of names", "a number",
                              "recipe not a string", "given twice", "too many", "beams a string",
                              "no beams", "negative time"])
def test_a_request_the_library_refuses_is_a_422_with_its_message(client, body, message):
    answer = client.post("/plan", json=body)
    assert answer.status_code == 422, answer.text
    assert answer.json() == {"detail": message()}
    assert "\n" not in message()


@pytest.mark.parametrize("body, status, words", [
    ({"recipe": "club sandwich", "ingredient": CLUB}, 422, "unknown field 'ingredient'"),
    ({"ingredients": CLUB}, 422, "recipe is missing"),
    ({"recipe": "club sandwich", "ingredients": CLUB, "repair": "yes"}, 422, "repair 'yes': give true"),
    ({"recipe": "club sandwich", "ingredients": CLUB, "time_limit": 1e9}, 422, "at most 60 s"),
    ({"recipe": "club sandwich", "ingredients": CLUB, "planner_seconds": 61}, 422, "at most 60 s"),
    (["club sandwich", CLUB], 422, "must be a JSON object"),
], ids=["unknown field", "missing recipe", "flag not a boolean", "time over the cap",
        "planner over the cap", "not an object"])
def test_a_request_of_the_wrong_shape_is_a_422_naming_it(client, body, status, words):
    answer = client.post("/plan", json=body)
    assert answer.status_code == status and words in answer.json()["detail"]


@pytest.mark.parametrize("content, status, words", [
    (b'{"recipe": "club sandwich", ', 400, "not JSON"),
    (b"", 400, "not JSON"),
    (b"\xff\xfe\x00", 400, "not JSON"),
    (b"[" * 7000 + b"]" * 7000, 400, "nested too deeply"),
    (json.dumps({"recipe": "club sandwich", "ingredients": ["bread"] * 5000}).encode(), 413, "bytes"),
], ids=["cut short", "empty", "not text", "deep", "huge"])
def test_a_body_that_cannot_be_read_is_a_4xx_not_a_500(client, content, status, words):
    answer = client.post("/plan", content=content, headers={"content-type": "application/json"})
    assert answer.status_code == status and words in answer.json()["detail"]
    assert client.get("/health").status_code == 200


def test_a_huge_body_without_a_length_is_cut_off(client):
    chunks = (b"x" * 4096 for _ in range(100))  # streamed: no Content-Length to refuse it by
    answer = client.post("/plan", content=chunks, headers={"content-type": "application/json"})
    assert answer.status_code == 413


def test_the_message_is_the_command_lines(client, capsys):
    assert main(["plan", "club sandwich", "-i", "bread", "-i", "bread"]) == 2
    line = capsys.readouterr().err.strip()
    detail = client.post("/plan", json={"recipe": "club sandwich", "ingredients": ["bread", "bread"]}).json()
    assert line == f"hybridplan plan: error: {detail['detail']}"


class Gate:
    """A PlanCall.run stand-in that holds every plan until it is opened."""

    def __init__(self) -> None:
        self.opened, self.entered = threading.Event(), threading.Event()

    def __call__(self, call: PlanCall) -> dict:
        self.entered.set()
        self.opened.wait(10)
        return {"status": "held", "recipe": call.recipe}


@pytest.fixture
def served(monkeypatch):
    """A real uvicorn on a free loopback port, planning through a Gate, at most one plan
    pending, with a one-second grace."""
    gate = Gate()
    monkeypatch.setattr(PlanCall, "run", lambda call: gate(call))
    app = create_app(ServeOptions(max_pending=1, warm=False, grace_s=1.0, max_time_limit=2.0, workers=1))
    with running(app, start_s=20) as url:
        yield url, gate
        gate.opened.set()


@contextlib.contextmanager
def running(app, start_s: float) -> Iterator[str]:
    """`app` served by a real uvicorn on a free loopback port (waiting at most `start_s`
    for it to start), as its URL; stopped on leaving."""
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=0, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + start_s
    while not server.started and time.monotonic() < deadline:
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{server.servers[0].sockets[0].getsockname()[1]}"
    finally:
        server.should_exit = True
        thread.join(30)


def test_a_slow_plan_blocks_neither_health_nor_refusals(served):
    url, gate = served
    body = {"recipe": "club sandwich", "ingredients": CLUB, "time_limit": 2}
    answers: list[httpx.Response] = []
    slow = threading.Thread(target=lambda: answers.append(httpx.post(f"{url}/plan", json=body, timeout=20)))
    slow.start()
    assert gate.entered.wait(10)
    began = time.monotonic()
    health = httpx.get(f"{url}/health", timeout=5)
    assert health.status_code == 200 and health.json()["pending"] == 1
    assert time.monotonic() - began < 1.0
    busy = httpx.post(f"{url}/plan", json=body, timeout=5)
    assert busy.status_code == 503 and "busy" in busy.json()["detail"]
    bad = httpx.post(f"{url}/plan", json={"recipe": "club sandwich", "ingredients": []}, timeout=5)
    assert bad.status_code == 422  # refused before it waits for the worker
    gate.opened.set()
    slow.join(10)
    assert answers[0].status_code == 200 and answers[0].json()["status"] == "held"


def test_a_plan_past_its_time_limit_is_a_504(served):
    url, _ = served  # the gate stays shut: the plan outlasts its 1 s limit and the 1 s grace
    answer = httpx.post(f"{url}/plan", json={"recipe": "club sandwich", "ingredients": CLUB,
                                             "time_limit": 1}, timeout=20)
    assert answer.status_code == 504 and "time limit of 1 s" in answer.json()["detail"]


def test_planning_processes_answer_as_the_library_and_outlive_a_dead_worker():
    """Two spawned planning workers: concurrent plans are the library's reports; a worker
    killed under the pool fails its request with a 503, and the next request is planned by
    a new pool."""
    app = create_app(ServeOptions(warm=False, workers=2, max_time_limit=60.0))
    body = {"recipe": "club sandwich", "ingredients": CLUB, "beams": 1, "repair": False}
    with running(app, start_s=120) as url:
        assert httpx.get(f"{url}/health", timeout=5).json()["workers"] == 2
        answers: list[httpx.Response] = []
        def post() -> None:
            answers.append(httpx.post(f"{url}/plan", json=body, timeout=120))
        posts = [threading.Thread(target=post) for _ in range(2)]
        for post in posts:
            post.start()
        for post in posts:
            post.join(150)
        expected = without_timings(plan_and_verify("club sandwich", CLUB, beams=1, repair=False).to_dict())
        assert [a.status_code for a in answers] == [200, 200]
        assert all(without_timings(a.json()) == expected for a in answers)
        pool = app.state.worker
        os.kill(next(iter(pool._processes)), signal.SIGKILL)  # the pool's own processes, by id
        time.sleep(1.0)  # the pool notices a dead process within milliseconds
        dead = httpx.post(f"{url}/plan", json=body, timeout=120)
        assert dead.status_code == 503 and "worker died" in dead.json()["detail"]
        assert app.state.worker is not pool
        again = httpx.post(f"{url}/plan", json=body, timeout=120)
        assert again.status_code == 200 and without_timings(again.json()) == expected


def _watch_a_server_that_is_not_the_parent() -> None:
    from hybridplan.serve import exit_with_server

    exit_with_server(os.getppid() + 10**6, every_s=0.05)  # no such parent: the server is gone
    raise AssertionError("exit_with_server returned")


def test_a_worker_whose_server_is_gone_exits():
    """A server stopped by a signal exits without waiting for its pool; each worker watches
    its parent and ends once the server is no longer it (they were found waiting, each with a
    model loaded, an hour after their load test ended)."""
    import multiprocessing

    child = multiprocessing.get_context("spawn").Process(target=_watch_a_server_that_is_not_the_parent)
    child.start()
    child.join(30)
    assert child.exitcode == 0
