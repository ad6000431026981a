"""Independent tasks on a local process pool or on Ray, their results as they finish.

A study's grid and a large verification suite are both many independent calls of one
function. `Workers` runs them:

- `process`: a local pool of `workers` processes (spawned, each with one torch thread);
  one worker runs the calls in this process, with no pool;
- `ray`: Ray tasks, on the cluster at `address`, or on a local Ray started with
  `workers` CPUs and shut down after.

The function must be importable by name (a module's top-level function) and its
arguments and result picklable, as either backend sends them to another process.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from domains.errors import InvalidInputError

BACKENDS = ("process", "ray")

# Runs `function(*arguments)` for each tuple of `calls`, yielding the results as they finish.
Runner = Callable[[Callable[..., Any], Sequence[tuple]], Iterator[Any]]


@dataclass(frozen=True)
class WorkerOptions:
    backend: str = "process"
    workers: int = 1
    address: str | None = None  # a Ray cluster's; None starts a local one

    def __post_init__(self) -> None:
        if self.backend not in BACKENDS:
            raise InvalidInputError(f"backend {self.backend!r} is not one of {', '.join(BACKENDS)}")
        if self.workers < 1:
            raise InvalidInputError(f"workers must be at least 1, not {self.workers}")


class Workers:
    """A context whose value is a `Runner` on the backend of `options`."""

    def __init__(self, options: WorkerOptions) -> None:
        self.options = options
        self.close: Callable[[], None] = lambda: None

    def __enter__(self) -> Runner:
        if self.options.backend == "ray":
            return self._ray()
        if self.options.workers == 1:
            return lambda function, calls: (function(*arguments) for arguments in calls)
        return self._pool()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _pool(self) -> Runner:
        import concurrent.futures
        import multiprocessing

        pool = concurrent.futures.ProcessPoolExecutor(
            self.options.workers, mp_context=multiprocessing.get_context("spawn"), initializer=one_thread)
        self.close = lambda: pool.shutdown(wait=True, cancel_futures=True)

        def run(function: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
            futures = [pool.submit(function, *arguments) for arguments in calls]
            for future in concurrent.futures.as_completed(futures):
                yield future.result()
        return run

    def _ray(self) -> Runner:
        import ray

        started = not ray.is_initialized()
        if started:
            if self.options.address:
                ray.init(address=self.options.address)
            else:
                ray.init(num_cpus=self.options.workers, include_dashboard=False, log_to_driver=False)
        self.close = ray.shutdown if started else (lambda: None)
        remote = ray.remote(num_cpus=1)(_call_with_one_thread)

        def run(function: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
            pending = [remote.remote(function, arguments) for arguments in calls]
            while pending:
                finished, pending = ray.wait(pending, num_returns=1)
                yield ray.get(finished[0])
        return run


def one_thread() -> None:
    """A worker's start: one torch thread, as the workers share the machine's cores."""
    import torch

    torch.set_num_threads(1)


def _call_with_one_thread(function: Callable[..., Any], arguments: tuple) -> Any:
    one_thread()
    return function(*arguments)
