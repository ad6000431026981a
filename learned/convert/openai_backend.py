"""The OpenAI-compatible backend: any chat-completions endpoint (a hosted model, vLLM,
llama.cpp's server, Ollama) through the `openai` client.

The endpoint writes free text; it is returned as it came, and parsing it is the caller's
job (the learning filter discards what does not parse). Every way the call can fail (no
server, an HTTP error, no answer in time, an empty answer) becomes one `ConverterError`
that names the URL and the cause. The time-out bounds the whole call, not only each read:
the request runs on a worker thread that is abandoned when the time is up.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from typing import Any

import openai

from domains.steps import ConversionTask
from learned.convert import ConverterError
from learned.convert.prompt import PROMPT_VERSION, build_messages

API_KEY_ENV = "HYBRIDPLAN_LLM_API_KEY"
# Servers on one's own machine (vLLM, llama.cpp, Ollama) take any key; the client needs one.
NO_KEY = "unused"


class OpenAIConverter:
    """Asks a chat-completions endpoint for step lines; attempt 0 at temperature 0, later
    attempts at `temperature` with `seed=attempt` (servers that honour seeds repeat)."""

    name = "openai"

    def __init__(self, base_url: str, model: str, api_key: str | None = None, timeout: float = 120.0,
                 temperature: float = 0.8, max_tokens: int = 1024,
                 prompt_version: str = PROMPT_VERSION) -> None:
        if timeout <= 0:
            raise ConverterError(f"{base_url}: the time-out must be positive, not {timeout}")
        self.base_url = base_url
        self.model = model
        self.timeout = timeout
        self.temperature = temperature
        self.max_tokens = max_tokens
        self.prompt_version = prompt_version
        key = api_key or os.environ.get(API_KEY_ENV) or NO_KEY
        self.client = openai.OpenAI(base_url=base_url, api_key=key, max_retries=0, timeout=timeout)

    def write_steps(self, task: ConversionTask, attempt: int) -> str:
        sampling: dict[str, Any] = ({"temperature": 0.0} if attempt == 0 else
                                    {"temperature": self.temperature, "seed": attempt})
        messages: Any = build_messages(task, self.prompt_version)

        def ask() -> Any:
            return self.client.chat.completions.create(
                model=self.model, messages=messages, max_tokens=self.max_tokens, **sampling)

        pool = ThreadPoolExecutor(max_workers=1)
        try:
            response = pool.submit(ask).result(timeout=self.timeout + 1.0)
        except FutureTimeout as error:
            raise ConverterError(f"{self.base_url}: no answer within {self.timeout:g} s") from error
        except openai.OpenAIError as error:
            raise self._error(error) from error
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
        return self._content(response)

    def _error(self, error: openai.OpenAIError) -> ConverterError:
        if isinstance(error, openai.APITimeoutError):
            return ConverterError(f"{self.base_url}: no answer within {self.timeout:g} s")
        if isinstance(error, openai.APIStatusError):
            return ConverterError(f"{self.base_url}: HTTP {error.status_code} ({_short(error.message)})")
        if isinstance(error, openai.APIConnectionError):
            cause = error.__cause__ or error
            return ConverterError(f"{self.base_url}: cannot connect ({_short(str(cause))})")
        return ConverterError(f"{self.base_url}: {_short(str(error))}")

    def _content(self, response: Any) -> str:
        choices = getattr(response, "choices", None) or []
        message = getattr(choices[0], "message", None) if choices else None
        content = getattr(message, "content", None)
        if not isinstance(content, str) or not content.strip():
            raise ConverterError(f"{self.base_url}: the model {self.model!r} answered no text")
        return content


def _short(text: str, limit: int = 200) -> str:
    """One line of at most `limit` characters, for an error message."""
    line = " ".join(text.split())
    return line if len(line) <= limit else line[:limit - 3] + "..."
