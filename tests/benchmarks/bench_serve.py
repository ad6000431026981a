"""Load test of `hybridplan serve` on loopback: latency, errors and memory under 4 clients.

Run: python tests/benchmarks/bench_serve.py [--requests 500] [--clients 4] [--deadline 900] [--workers N]
(prints the figures; targets: 0 server errors, p50 under 100 ms for known recipes, the
server's memory growing at most 10% over the run).

The server runs in its own process (`hybridplan serve --port P [--workers N]`, one planning
process per CPU core unless --workers says otherwise), so its memory is its own: the
resident sets of the server and of every process under it (the planning workers) summed.
The requests cycle through a fixed mix: 60% known recipes with their own ingredients, 20%
with a stand-in (one ingredient swapped for a substitute the substitution table names, or
for a name outside the catalogue), 20% bad (no ingredients, an unknown recipe, a wrong
type, a body over the size limit), each client keeping one request in flight. A good
request must answer 200, a bad one 4xx; a 5xx is a server error. Memory is the server's
resident set after the warm-up round (one request of every kind) and after the run. The
host probe (bench_proposer.py's: 100 products of a 1536 by 512 matrix and a vector) is
timed before and after; latencies over it compare across machines.
"""

from __future__ import annotations

import argparse
import itertools
import os
import socket
import statistics
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import httpx
import torch

from domains.cooking.recipes import load_recipes
from domains.cooking.substitutions import ROLES

ROOT = Path(__file__).resolve().parents[2]
START_TIMEOUT_S = 300


@dataclass(frozen=True)
class Shot:
    kind: str            # known | stand-in | bad
    body: dict | bytes   # JSON, or raw bytes sent as they are


@dataclass(frozen=True)
class Hit:
    kind: str
    status: int          # 0: no answer (connection error, timeout)
    seconds: float
    served_s: float      # the report's own stage timings summed; 0 for anything but a plan


def mix() -> list[Shot]:
    """One round of the request mix: 3 known, 1 stand-in and 1 bad in every 5."""
    recipes = [r for r in load_recipes() if r.split == "train"]
    known = [Shot("known", {"recipe": r.name, "ingredients": list(r.ingredients)}) for r in recipes]
    stand_ins = [Shot("stand-in", {"recipe": r.name, "ingredients": with_substitute(r.name, r.ingredients)})
                 for r in recipes if ROLES.get(r.name)]
    # brie is outside the catalogue: typed by its nearest entry, and embedded the first time
    stand_ins.append(Shot("stand-in", {"recipe": "club sandwich", "ingredients": [
        "bread", "turkey", "ham", "bacon", "lettuce", "tomato", "brie", "mayonnaise"]}))
    bad = [Shot("bad", {"recipe": "club sandwich", "ingredients": []}),
           Shot("bad", {"recipe": "quarterly tax filing", "ingredients": ["bread"]}),
           Shot("bad", {"recipe": "club sandwich", "ingredients": ["bread", 7]}),
           Shot("bad", {"recipe": "club sandwich", "ingredients": ["bread"], "beams": "3"}),
           Shot("bad", b'{"recipe": "club sandwich", "ingredients": ["' + b"x" * 200_000 + b'"]}')]
    n = len(known)
    return [shot for i in range(n) for shot in (known[i], known[(i + 7) % n], known[(i + 13) % n],
                                                stand_ins[i % len(stand_ins)], bad[i % len(bad)])]


def with_substitute(recipe: str, ingredients: tuple[str, ...]) -> list[str]:
    """The recipe's ingredients with its first role taken by that role's first substitute."""
    role, substitutes = next(iter(ROLES[recipe].items()))
    return [substitutes[0] if name == role else name for name in ingredients]


def host_probe() -> float:
    weights, vector = torch.randn(1536, 512), torch.randn(1, 512)
    began = time.perf_counter()
    for _ in range(100):
        torch.nn.functional.linear(vector, weights)
    return time.perf_counter() - began


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def rss_mb(pid: int) -> float:
    """The resident set of process `pid` and of every process under it, in MB."""
    return sum(_own_rss_mb(p) for p in [pid, *descendants(pid)])


def _own_rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except FileNotFoundError:  # it ended between listing and reading
        return 0.0
    raise RuntimeError(f"no VmRSS for process {pid}")


def descendants(pid: int) -> list[int]:
    """The processes under `pid` (children, theirs, ...), from /proc."""
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            children = [int(c) for c in (task / "children").read_text().split()]
        except FileNotFoundError:
            continue
        for child in children:
            found += [child, *descendants(child)]
    return found


def send(client: httpx.Client, shot: Shot) -> Hit:
    began = time.perf_counter()
    try:
        if isinstance(shot.body, bytes):
            answer = client.post("/plan", content=shot.body, headers={"content-type": "application/json"})
        else:
            answer = client.post("/plan", json=shot.body)
    except httpx.HTTPError:
        return Hit(shot.kind, 0, time.perf_counter() - began, 0.0)
    seconds = time.perf_counter() - began
    served = sum(answer.json().get("timings", {}).values()) if answer.status_code == 200 else 0.0
    return Hit(shot.kind, answer.status_code, seconds, served)


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))] if ordered else float("nan")


def load(url: str, shots: list[Shot], clients: int, deadline: float) -> list[Hit]:
    """Send `shots` from `clients` threads, each one request at a time, until all are sent
    or time.monotonic() passes `deadline`."""
    queue = iter(shots)
    lock = threading.Lock()
    hits: list[Hit] = []

    def client_loop() -> None:
        with httpx.Client(base_url=url, timeout=120) as client:
            while time.monotonic() < deadline:
                with lock:
                    shot = next(queue, None)
                if shot is None:
                    return
                hit = send(client, shot)
                with lock:
                    hits.append(hit)
    threads = [threading.Thread(target=client_loop) for _ in range(clients)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return hits


def wrong(hit: Hit) -> bool:
    """A good request not answered 200, or a bad one not answered 4xx."""
    return not (400 <= hit.status < 500) if hit.kind == "bad" else hit.status != 200


def summary(hits: list[Hit]) -> dict:
    figures: dict = {}
    for kind in ("known", "stand-in", "bad"):
        times = [h.seconds for h in hits if h.kind == kind]
        served = [h.served_s for h in hits if h.kind == kind and h.served_s]
        figures[kind] = {"n": len(times), "p50_ms": round(1000 * percentile(times, 0.5), 1),
                         "p99_ms": round(1000 * percentile(times, 0.99), 1),
                         "served_p50_ms": round(1000 * statistics.median(served), 1) if served else None}
    figures["server_errors"] = sum(h.status >= 500 for h in hits)
    figures["no_answer"] = sum(h.status == 0 for h in hits)
    figures["wrong_status"] = sum(wrong(h) for h in hits)
    return figures


def main(requests: int = 500, clients: int = 4, deadline_s: float = 900.0,
         workers: int | None = None) -> dict:
    torch.set_num_threads(1)
    port = free_port()
    env = {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    extra = [] if workers is None else ["--workers", str(workers)]
    server = subprocess.Popen([sys.executable, "-m", "hybridplan.cli", "serve", "--port", str(port),
                               "--log-level", "warning", *extra], cwd=ROOT, env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        began = time.monotonic()
        while True:
            if server.poll() is not None or time.monotonic() - began > START_TIMEOUT_S:
                raise RuntimeError(f"the server did not start within {START_TIMEOUT_S} s")
            try:
                if httpx.get(f"{url}/health", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.5)
        start_s = time.monotonic() - began
        rss_started = rss_mb(server.pid)
        shots = mix()
        kinds = {s.kind: s for s in shots}
        load(url, [*kinds.values(), *shots[:20]], clients, time.monotonic() + deadline_s)  # warm-up round
        rss_before = rss_mb(server.pid)
        probe_before = host_probe()
        ran = time.monotonic()
        hits = load(url, list(itertools.islice(itertools.cycle(shots), requests)), clients,
                    time.monotonic() + deadline_s)
        wall = time.monotonic() - ran
        probe_after = host_probe()
        rss_after = rss_mb(server.pid)
        descendants_now = descendants(server.pid)
    finally:
        server.terminate()
        server.wait(30)
    probe = statistics.median([probe_before, probe_after])
    figures = {"requests": len(hits), "clients": clients, "workers": workers or os.cpu_count(),
               "processes": 1 + len(descendants_now), "wall_s": round(wall, 1),
               "per_second": round(len(hits) / wall, 1), "server_start_s": round(start_s, 1),
               **summary(hits),
               "rss_started_mb": round(rss_started), "rss_before_mb": round(rss_before),
               "rss_after_mb": round(rss_after), "rss_growth": round(rss_after / rss_before - 1, 3),
               "host_probe_ms": round(1000 * probe, 1)}
    figures["known_p50_over_probe"] = round(figures["known"]["p50_ms"] / figures["host_probe_ms"], 1)
    figures["passed"] = (len(hits) >= requests and figures["server_errors"] == 0
                         and figures["wrong_status"] == 0 and figures["rss_growth"] <= 0.10)
    print(figures)
    return figures


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=500)
    parser.add_argument("--clients", type=int, default=4)
    parser.add_argument("--deadline", type=float, default=900.0, help="seconds for the run at most")
    parser.add_argument("--workers", type=int, default=None, help="the server's --workers (default: its own)")
    args = parser.parse_args()
    sys.exit(0 if main(args.requests, args.clients, args.deadline, args.workers)["passed"] else 1)
