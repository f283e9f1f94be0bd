"""Keep freed memory in the process (glibc), for the command line's long runs.

A sub-step allocates and frees a few dozen numpy temporaries of 10–60 kB at batch 200.
glibc's malloc gives memory back to the system whenever more than 128 kB lie free at the
top of its heap (and maps anything larger than 128 kB afresh), so, depending on how the
heap happens to lie, the next sub-step page-faults it back in: 82 minor faults per
control step in one layout (between 1 and 210 in others), ~10 % of the time at batch 200
(three paired runs: 134 k, 127 k, 128 k fish-steps/s plain against 150 k, 138 k, 143 k;
`python -c "from pysim.tools.bench import time_batch; from pysim.engine.model import build_model;
m = build_model(); time_batch(m, 200, 10, 1); f = {}; print(time_batch(m, 200, 60, 7, f), f)"`,
with `from pysim.tools.allocator import keep_freed_memory; keep_freed_memory()` first for the
second of each pair).
Raising both thresholds once makes the faults go (0 per step; `python -m pysim bench`
prints the count). Only `python -m pysim` calls this: a library should not change its
host's allocator, and Pyodide's allocator never gives memory back.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

M_TRIM_THRESHOLD = -1  # glibc <malloc.h>
M_MMAP_THRESHOLD = -3
KEEP = 256 << 20  # bytes free at the heap's top before glibc trims
MMAP = 32 << 20  # allocations above this are mapped (glibc's largest allowed value)


def keep_freed_memory() -> bool:
    """Raise glibc's trim and mmap thresholds; True if it took effect (False elsewhere)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        return bool(libc.mallopt(M_TRIM_THRESHOLD, KEEP)) and bool(libc.mallopt(M_MMAP_THRESHOLD, MMAP))
    except (OSError, AttributeError):  # not glibc (musl has no mallopt)
        return False
