"""The local converter's cost with the packaged SmolLM2-135M on one thread: loading the GGUF
file the first time (dequantising, writing the cache) and from the cache, and converting a
typical recipe (8 ingredients, 10 instructions) at attempt 0 and one sampled attempt.

Run: PYTHONPATH=.:tests python tests/benchmarks/bench_convert_local.py  (prints the figures; the first load
goes to a fresh temporary cache, so it always measures the conversion). Times on a shared
machine move a lot: the host probe (100 fp32 matrix-vector products) is printed beside them.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import torch

from convert_samples import OMELETTE
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.motions import LEXICON
from domains.steps import ConversionTask, parse_steps
from learned.convert.constrained import DecodeOptions
from learned.convert.local_backend import LocalConverter
from learned.convert.model_files import load_causal_lm, packaged_model

FRIED_RICE = ConversionTask(
    title="vegetable fried rice",
    ingredients=("rice", "water", "egg", "onion", "carrot", "peas", "soy sauce", "oil"),
    instructions=("Rinse the rice.", "Boil the rice in water in a pot.", "Chop the onion and the carrot.",
                  "Heat oil in a frying pan.", "Fry the onion and carrot.", "Add the peas.",
                  "Crack the egg into the pan and scramble it.", "Add the rice.",
                  "Stir in the soy sauce.", "Serve on a plate."),
    kitchen=tuple(o.name for o in DEFAULT_KITCHEN.objects),
    verbs=tuple(LEXICON),
    examples=(OMELETTE,),
)


def probe() -> float:
    weights, vector = torch.randn(1536, 512), torch.randn(1, 512)
    began = time.perf_counter()
    for _ in range(100):
        torch.nn.functional.linear(vector, weights)
    return time.perf_counter() - began


def main() -> None:
    torch.set_num_threads(1)
    gguf = packaged_model()
    with tempfile.TemporaryDirectory() as cache:
        began = time.perf_counter()
        load_causal_lm(gguf, root=Path(cache))
        first = time.perf_counter() - began
        began = time.perf_counter()
        converter = LocalConverter(gguf, options=DecodeOptions(time_limit=900.0),
                                   cache_root=Path(cache))
        converter.load()
        cached = time.perf_counter() - began
        print(f"load: first {first:.1f} s (dequantise + write cache), cached {cached:.1f} s; "
              f"probe {probe() * 1000:.0f} ms")
        for attempt in (0, 1):
            began = time.perf_counter()
            text = converter.write_steps(FRIED_RICE, attempt)
            seconds = time.perf_counter() - began
            stats = converter.stats
            steps = parse_steps(text)
            print(f"attempt {attempt}: {seconds:.1f} s, {len(steps)} step lines, prompt "
                  f"{stats.prompt_tokens} tokens, {stats.output_tokens} output tokens in "
                  f"{stats.forward_passes} forward passes ({stats.output_tokens / seconds:.1f} tokens/s); "
                  f"probe {probe() * 1000:.0f} ms")
            print(text)


if __name__ == "__main__":
    main()
