"""The planning service: `plan_and_verify` over HTTP, with the model loaded once.

A robot asks for plans many times a minute; a new process per plan spends seconds
importing torch and unified-planning and loading the model. `create_app` builds a FastAPI
application (run it with uvicorn: `hybridplan serve`) whose

- `POST /plan` takes the library call's arguments as a JSON object (`recipe`,
  `ingredients`, `beams`, `repair`, `motion`, `time_limit`, `planner_seconds`) and answers
  the PlanReport's JSON (`PlanReport.to_dict`), whatever its status;
- `GET /health` says the service is up and how many plans are pending;
- `GET /recipes` lists the knowledge base as `hybridplan recipes --json` does;
- `GET /docs` and `GET /openapi.json` are FastAPI's own description of the above.

Bad input never costs a 500: a body over the size limit is a 413, one that is not JSON or
is nested too deeply a 400, and a request of the wrong shape (not an object, an unknown or
missing field, a flag that is not true or false) or one the library refuses a 422 whose
`detail` is one line, for the library's refusals its own message (the one the command
line prints). Requests are bounded
in size (body bytes; the library's limit of ingredients) and in time (`time_limit` at
most the server's cap; a call that overruns it by a grace period is answered 504 while
its stage finishes). Plans run on `workers` planning processes (default: one per CPU
core), each with its own model, caches and unified-planning environment (none of them is
made for threads) and one torch thread, so that concurrent requests do not queue behind
one plan; with `workers=1` plans run one at a time on a thread of the server's own
process. /health answers while slow plans run, and past `max_pending` plans running or
waiting a request is answered 503 at once rather than queued without bound. A worker
process that dies (killed for memory, say) fails the plans it held with a 503, and the
next request starts a new pool.
"""

from __future__ import annotations

import asyncio
import json
import math
import multiprocessing
import os
import threading
import time
from collections.abc import AsyncIterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import asynccontextmanager
from dataclasses import dataclass
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse

from domains.core import MAX_INGREDIENTS
from domains.errors import HybridPlanError, InvalidInputError
from hybridplan.request import MAX_BEAMS, check_limits, normal_request
from hybridplan.workers import one_thread

FIELDS = ("recipe", "ingredients", "beams", "repair", "motion", "time_limit", "planner_seconds")
REQUIRED = ("recipe", "ingredients")


@dataclass(frozen=True)
class ServeOptions:
    max_time_limit: float = 30.0       # seconds; a request's time_limit and planner_seconds at most this
    grace_s: float = 30.0              # past time_limit + this, the answer is 504 (a stage ran over)
    max_body_bytes: int = 64 * 1024    # 500 ingredients of 100 characters fit in about 55 KB
    max_pending: int = 8               # plans running or waiting; one more is answered 503
    warm: bool = True                  # load the model and plan once before accepting requests
    workers: int | None = None         # planning processes; None: os.cpu_count(); 1: a thread in-process
    start_s: float = 300.0             # the most seconds the workers may take to start and warm up

    def worker_count(self) -> int:
        return self.workers if self.workers is not None else max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class PlanCall:
    """One checked request: plan_and_verify's keyword arguments."""

    recipe: str
    ingredients: list[str]
    beams: int = 3
    repair: bool = True
    motion: bool = False
    time_limit: float = 30.0
    planner_seconds: float = 0.0

    def run(self) -> dict:
        from hybridplan.pipeline import plan_and_verify

        return plan_and_verify(self.recipe, self.ingredients, beams=self.beams, repair=self.repair,
                               motion=self.motion, time_limit=self.time_limit,
                               planner_seconds=self.planner_seconds).to_dict()


def plan_call(body: object, options: ServeOptions) -> PlanCall:
    """The request `body` (parsed JSON) as a PlanCall; InvalidInputError naming what is
    wrong with its shape, a flag or a limit. Names, the beam count and the limits are
    checked by plan_and_verify's own checks, so their messages are the library's."""
    if not isinstance(body, dict):
        raise InvalidInputError(f"the body must be a JSON object with {', '.join(REQUIRED)}, "
                                f"got {type(body).__name__}")
    unknown = [key for key in body if key not in FIELDS]
    if unknown:
        raise InvalidInputError(f"unknown field {unknown[0]!r}; the fields are {', '.join(FIELDS)}")
    missing = [key for key in REQUIRED if key not in body]
    if missing:
        raise InvalidInputError(f"{missing[0]} is missing")
    fields: dict[str, Any] = {key: body[key] for key in ("recipe", "ingredients", "beams") if key in body}
    for flag in ("repair", "motion"):
        if flag in body:
            if not isinstance(body[flag], bool):
                raise InvalidInputError(f"{flag} {body[flag]!r}: give true or false")
            fields[flag] = body[flag]
    for limit in ("time_limit", "planner_seconds"):
        if limit not in body:
            continue
        value = body[limit]
        if _number(value) and value > options.max_time_limit:
            raise InvalidInputError(f"{limit} {value!r}: at most {options.max_time_limit:g} s on this server")
        fields[limit] = value
    fields.setdefault("time_limit", min(PlanCall.time_limit, options.max_time_limit))
    call = PlanCall(**fields)
    # checked here as plan_and_verify will check them, so a bad request waits for no plan
    normal_request(call.recipe, call.ingredients)
    check_limits(call.beams, call.time_limit, call.planner_seconds)
    return call


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and not math.isnan(value)


async def read_json(request: Request, limit: int) -> object:
    """The request's body parsed as JSON; BodyError, with the status to answer, for a
    body over `limit` bytes, one that is not JSON, or one nested too deeply to parse."""
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > limit:
        raise BodyError(413, f"the body is {int(declared)} bytes, at most {limit}")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise BodyError(413, f"the body is over {limit} bytes")
        chunks.append(chunk)
    try:
        return json.loads(b"".join(chunks))
    except RecursionError as error:
        raise BodyError(400, "the body is nested too deeply to be a request") from error
    except ValueError as error:  # JSONDecodeError, and bytes that are not UTF-8
        raise BodyError(400, f"the body is not JSON: {str(error).splitlines()[0]}") from error


class BodyError(InvalidInputError):
    """A body the service cannot read, with the status to answer."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


# The request body, for the OpenAPI page: the route reads the body itself, so that the
# library's checks (and their messages) judge names and limits, not a second schema.
PLAN_SCHEMA = {
    "type": "object", "required": list(REQUIRED), "additionalProperties": False,
    "properties": {
        "recipe": {"type": "string", "example": "club sandwich",
                   "description": "a recipe name; an unknown one uses the nearest known recipe"},
        "ingredients": {"type": "array", "items": {"type": "string"}, "minItems": 1,
                        "maxItems": MAX_INGREDIENTS,
                        "example": ["bread", "turkey", "ham", "bacon", "lettuce", "tomato",
                                    "cheddar cheese", "mayonnaise"]},
        "beams": {"type": "integer", "minimum": 1, "maximum": MAX_BEAMS, "default": 3},
        "repair": {"type": "boolean", "default": True},
        "motion": {"type": "boolean", "default": False,
                   "description": "also check every step on the simulated arm (seconds)"},
        "time_limit": {"type": "number", "exclusiveMinimum": 0, "default": 30,
                       "description": "seconds for the whole call, at most the server's cap"},
        "planner_seconds": {"type": "number", "minimum": 0, "default": 0,
                            "description": "let repair call Fast Downward for this long"},
    },
}


def create_app(options: ServeOptions | None = None) -> FastAPI:
    """The service's application; uvicorn runs it (`hybridplan serve`)."""
    options = options or ServeOptions()
    pending = 0  # plans running or waiting; changed on the event loop only

    workers = options.worker_count()
    if workers < 1:
        raise InvalidInputError(f"workers {workers}: give 1 or more")

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        app.state.worker = await start_pool(workers, options)
        try:
            yield
        finally:
            app.state.worker.shutdown(wait=False, cancel_futures=True)

    app = FastAPI(title="hybridplan", lifespan=lifespan,
                  description="Plan a dish from the ingredients at hand, and check the plan.")

    @app.exception_handler(HybridPlanError)
    async def refused(request: Request, error: HybridPlanError) -> JSONResponse:
        return JSONResponse({"detail": str(error)}, status_code=getattr(error, "status", 422))

    def track(job: Future) -> None:
        """Count `job` as pending until its worker is done with it (or it is cancelled)."""
        nonlocal pending
        loop = asyncio.get_running_loop()
        pending += 1

        def finished() -> None:
            nonlocal pending
            pending -= 1
        job.add_done_callback(lambda _: loop.call_soon_threadsafe(finished))

    @app.get("/health")
    async def health() -> dict:
        return {"status": "ok", "pending": pending, "max_pending": options.max_pending, "workers": workers}

    @app.get("/recipes")
    async def recipes() -> dict:
        from hybridplan.commands.recipes import listing

        return listing(check=False, time_limit=None)

    @app.post("/plan", openapi_extra={"requestBody": {
        "required": True, "content": {"application/json": {"schema": PLAN_SCHEMA}}}},
        responses={422: {"description": "the library refused the request; `detail` says why"},
                   503: {"description": "too many plans pending"}})
    async def plan(request: Request) -> JSONResponse:
        """Plan and verify one request; the answer is a PlanReport (schema
        hybridplan.plan_report/1), whatever its status."""
        call = plan_call(await read_json(request, options.max_body_bytes), options)
        if pending >= options.max_pending:
            return JSONResponse({"detail": f"busy: {pending} plans pending; try again"},
                                status_code=503, headers={"Retry-After": "1"})
        pool = request.app.state.worker
        try:
            job = pool.submit(call.run)
            track(job)
            # A plan still waiting when this runs out is cancelled; a running one finishes
            # its stage (and still counts as pending until it does).
            report = await asyncio.wait_for(asyncio.wrap_future(job), call.time_limit + options.grace_s)
        except TimeoutError:
            return JSONResponse({"detail": f"the plan ran over its time limit of {call.time_limit:g} s "
                                           f"by {options.grace_s:g} s"}, status_code=504)
        except BrokenProcessPool:
            if pool is request.app.state.worker:  # the first request to find it broken replaces it
                request.app.state.worker = process_pool(workers, options.warm)  # each warms up as it starts
                pool.shutdown(wait=False, cancel_futures=True)
            return JSONResponse({"detail": "a planning worker died; try again"}, status_code=503,
                                headers={"Retry-After": "5"})
        return JSONResponse(report)

    return app


async def start_pool(workers: int, options: ServeOptions) -> Executor:
    """The planning workers, started and warmed up (when `options.warm`) before this returns:
    a thread of this process for one worker, else `workers` spawned processes."""
    loop = asyncio.get_running_loop()
    if workers == 1:
        one_thread()  # two threads ran 10-60 times slower on a busy two-core host
        thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix="plan")
        if options.warm:
            await loop.run_in_executor(thread, warm_up)
        return thread
    pool = process_pool(workers, options.warm)
    # one job per worker, held at a barrier until all have started: every process then
    # exists and has run its initializer (the warm-up) before the first request
    started = multiprocessing.get_context("spawn").Manager()
    try:
        barrier = started.Barrier(workers)
        jobs = [asyncio.wrap_future(pool.submit(meet, barrier, options.start_s)) for _ in range(workers)]
        await asyncio.wait_for(asyncio.gather(*jobs), options.start_s)
    finally:
        started.shutdown()
    return pool


def process_pool(workers: int, warm: bool = True) -> ProcessPoolExecutor:
    """`workers` spawned planning processes (spawned, not forked: the server runs threads),
    each setting torch to one thread and, when `warm`, warming up as it starts."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=start_worker, initargs=(warm, os.getpid()))


def start_worker(warm: bool, server: int) -> None:
    one_thread()
    threading.Thread(target=exit_with_server, args=(server,), daemon=True, name="server-watch").start()
    if warm:
        warm_up()


def exit_with_server(server: int, every_s: float = 1.0) -> None:
    """End this worker once the server process `server` is no longer its parent. A server
    stopped by a signal exits without waiting for its pool, and its workers would otherwise
    wait for work forever, each holding a loaded model."""
    while os.getppid() == server:
        time.sleep(every_s)
    os._exit(0)


def meet(barrier: Any, timeout: float) -> int:
    """Wait at `barrier` (a worker's first job at start), and name the process."""
    barrier.wait(timeout)
    return os.getpid()


def warm_up() -> None:
    """Load the model and the name resolver and plan one known recipe, so the first
    request costs what every other does (the first plan of a process pays for
    unified-planning's first grounding)."""
    from domains.cooking.recipes import load_recipes
    from hybridplan.pipeline import default_proposer, default_resolver, plan_and_verify

    default_proposer()
    default_resolver()
    recipe = load_recipes()[0]
    plan_and_verify(recipe.name, list(recipe.ingredients))
