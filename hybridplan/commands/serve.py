"""`hybridplan serve`: plan over HTTP on this machine, with the model loaded once.

POST /plan takes plan_and_verify's arguments as JSON and answers the PlanReport; GET
/health, GET /recipes, and the OpenAPI page at /docs. It listens on 127.0.0.1 unless
--host says otherwise: it has no authentication, so open it wider only on a network you
trust. See hybridplan/serve.py for the limits.
"""

from __future__ import annotations

import argparse
import sys

from domains.errors import InvalidInputError

LOOPBACK = ("127.0.0.1", "localhost", "::1")


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan serve` to its parser."""
    p.description = __doc__
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8000, help="port to listen on (default 8000; 0: any free)")
    p.add_argument("--max-time-limit", type=float, default=30.0, metavar="S",
                   help="the most seconds a request's time_limit may ask for (default 30)")
    p.add_argument("--max-pending", type=int, default=8, metavar="N",
                   help="plans running or waiting at once; one more is answered 503 (default 8)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="planning processes, each with its own model (default: one per CPU core; "
                        "1: plan on a thread of the server's process)")
    p.add_argument("--max-body-kb", type=int, default=64, metavar="KB",
                   help="the largest request body, in KB (default 64)")
    p.add_argument("--log-level", choices=("critical", "error", "warning", "info", "debug"),
                   default="info", help="uvicorn's log level (default info: a line per request)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.port <= 65535:
        raise InvalidInputError(f"--port {args.port}: give 0 to 65535")
    options = serve_options(args)
    if args.host not in LOOPBACK:
        print(f"notice: listening on {args.host}: anyone who can reach it can ask for plans",
              file=sys.stderr)
    # Imported here: FastAPI and uvicorn load only when serving.
    import uvicorn

    from hybridplan.serve import create_app

    # limit_concurrency bounds open connections beyond the plans pending: /health and
    # /recipes stay cheap, and past it uvicorn answers 503 itself.
    uvicorn.run(create_app(options), host=args.host, port=args.port, log_level=args.log_level,
                limit_concurrency=max(32, 4 * options.max_pending), timeout_keep_alive=5)
    return 0


def serve_options(args: argparse.Namespace):
    """The ServeOptions the flags ask for; InvalidInputError naming a flag out of range."""
    from hybridplan.serve import ServeOptions

    if not 0 < args.max_time_limit < float("inf"):
        raise InvalidInputError(f"--max-time-limit {args.max_time_limit:g}: give a positive number of "
                                "seconds")
    if args.max_pending < 1:
        raise InvalidInputError(f"--max-pending {args.max_pending}: give 1 or more")
    if args.workers is not None and args.workers < 1:
        raise InvalidInputError(f"--workers {args.workers}: give 1 or more")
    if args.max_body_kb < 1:
        raise InvalidInputError(f"--max-body-kb {args.max_body_kb}: give 1 or more")
    return ServeOptions(max_time_limit=args.max_time_limit, max_pending=args.max_pending,
                        max_body_bytes=args.max_body_kb * 1024, workers=args.workers)
