"""One paper-scale evaluation (population x 4 goals x steps) in CPython, as JSON.

Used by scripts/bench-browser.mjs to compare against the same call in the worker.
"""

import json
import sys

from pysim import api

population, steps, repeats = (int(a) for a in sys.argv[1:4])
print(json.dumps(api.bench_iteration({"population": population, "steps": steps, "repeats": repeats})))
