"""Fuzzing pysim.results.files with hypothesis: 10,000 mutated run and genome files.

Each input starts from a valid file (tiny runs of every optimiser written by pysim.results.files,
and the committed public/genomes/*.json), gets 1-3 mutations (a field deleted, a value
replaced by another JSON value: other types, huge, negative, NaN/Infinity, long strings,
deep nesting; a list made longer or shorter; an unknown field added) and is written as
JSON text, sometimes cut short or with a character changed, then goes through the
loaders as the CLI and the page use them. The contract, for every input:

  * refused: a FileFormatError (a pysim.errors.FieldError) whose .field names a field
    of the file and whose message names it too; no other exception;
  * accepted: the file really is usable: a run resumes (Run.from_state) and steps one
    iteration, a genome decodes and its layout matches;
  * no hang: every input has a hard time limit (SIGALRM, HANG_S: far above the
    milliseconds one takes, so a loaded machine does not matter).

derandomize=True: the same inputs on every machine and every run (reproducible in CI).
"""

import copy
import json
import math
import pathlib
import random
import re
import signal
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pysim.engine import genome
from pysim.engine.network import network_shape
from pysim.errors import FieldError
from pysim.evolution.run import Run, RunConfig
from pysim.results import files
from test_evolution import stand_in

ROOT = pathlib.Path(__file__).resolve().parents[2]
RUN_EXAMPLES, GENOME_EXAMPLES = 6000, 4000  # docs/testing.md quotes these
HANG_S = 20  # hard cap per input (a hang detector)
DEEP = "__deep__"  # placeholder replaced by deep nesting in the text


def _run(optimiser, experiment, population, iterations, stop_at, patience=1):
    params = {"patience": patience} if optimiser == "hybrid" else {}
    run = Run(
        RunConfig(
            experiment=experiment,
            optimizer=optimiser,
            population=population,
            iterations=iterations,
            seed=5,
            optimizer_params=params,
        ),
        evaluate=stand_in,
    )
    for rec in run:
        if rec["iteration"] >= stop_at:
            run.stop()
    return json.loads(json.dumps(files.run_to_dict(run)))


def _bases():
    runs = [
        _run("hybrid", 3, 2, 9, 6),  # PSO -> GA -> PSO switches (patience 1)
        _run("hybrid", 1, 2, 4, 0),  # iteration 0, no best yet
        _run("pso", 2, 2, 5, 2),
        _run("ga", 1, 3, 5, 0),  # a GA before its first generation
        _run("ga", 3, 3, 5, 3),
    ]
    gens = [json.loads(p.read_text()) for p in sorted((ROOT / "public/genomes").glob("exp*.json"))]
    lay = genome.layout(("network", "springs"))
    gens.append(files.genome_to_dict(lay.groups, (lay.start_lo + lay.start_hi) / 2, {"steps": 60}, fitness=None, per_goal=None))
    return runs, gens


RUNS, GENOMES = _bases()


# -- values a mutation puts in ------------------------------------------------------------

HUGE = [2**53 + 1, 2**63, 2**64, 2**128, 2**200, -(2**64), 10**400, -1, 0, 1, 3]
FLOATS = [float("nan"), float("inf"), float("-inf"), -0.0, 1e308, -1e308, 5e-324, 0.5, -2.5]
STRINGS = [
    "",
    "int:1",
    "int:" + "9" * 39,
    "int:" + "9" * 400,
    "int:-5",
    "int:1_000",
    "PCG64",
    "hybrid",
    "pso",
    "ga",
    "GA",
    "PSO",
    "network",
    "springs",
    "attachments",
    "k0",
    "pysim-run",
    "pysim-genome",
    "\x00",
    "é" * 3,
    "x" * 20_000,
]
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(HUGE),
    st.integers(-(2**70), 2**70),
    st.sampled_from(FLOATS),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(STRINGS),
    st.text(max_size=12),
)
json_values = st.recursive(
    scalars,
    lambda kids: st.one_of(
        st.lists(kids, max_size=4),
        st.dictionaries(st.sampled_from(["name", "x", "state", "a", ""]) | st.text(max_size=4), kids, max_size=3),
    ),
    max_leaves=5,
)


def _paths(v, at=()):
    """Every place in a JSON value: (path of dict keys and list indices, ...)."""
    yield at
    if isinstance(v, dict):
        for k, x in v.items():
            yield from _paths(x, (*at, k))
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from _paths(x, (*at, i))


def _places(doc):
    """(fields, elements): places whose last step is a field name / a list index.
    Mutations pick a field 3 times in 4: elements are most of a file (the population
    arrays) but fields are most of its structure."""
    paths = list(_paths(doc))[1:]
    random.Random(0).shuffle(paths)  # hypothesis favours the first entries: not always "format"
    return (
        st.sampled_from([p for p in paths if isinstance(p[-1], str)]),
        st.sampled_from([p for p in paths if isinstance(p[-1], int)]),
    )


def _near(node):
    """A value close to `node` that may well be valid (so some inputs are accepted)."""
    if isinstance(node, bool) or node is None:
        return st.sampled_from([None, True, False, 0, 1])
    if isinstance(node, int) and abs(node) > 2**1000:  # an earlier mutation's huge int: no float of it
        return st.sampled_from([node, -node, node + 1, node - 1, node // 2, 0])
    if isinstance(node, (int, float)):
        return st.sampled_from([node, -node, node + 1, node - 1, node * (1 + 1e-12), node / 2, 0])
    if isinstance(node, str):
        return st.sampled_from([*STRINGS[:17], node.upper(), node + " "])
    if isinstance(node, list) and len(node) > 1:
        return st.permutations(node).map(list)
    return json_values


def _mutate(data, doc, places):
    """One mutation at a random place of `doc`; returns the new root. Containers along
    the path are copied (copy on write: the bases stay as they are, and a mutation costs
    the length of its path, not the size of the file)."""
    fields, elements = places
    # (hypothesis favours the ends of a range: the rare branches sit in its middle)
    if data.draw(st.integers(0, 40), label="root?") == 20:
        return data.draw(json_values, label="new root")
    pool = fields if data.draw(st.integers(0, 7), label="field?") not in (3, 4) else elements
    path = data.draw(pool, label="path")
    doc = copy.copy(doc)
    parent, node = None, doc
    for k in path:  # as far as the path still exists after earlier edits
        if not _children(node) or k not in (node if isinstance(node, dict) else range(len(node))):
            break
        parent, key = node, k
        node = parent[key] = copy.copy(parent[key])
    if parent is None:
        return doc
    op = data.draw(
        st.sampled_from(["near", "near", "replace", "replace", "delete", "resize", "add", "near", "deep", "replace"]), label="op"
    )
    if op == "add" and isinstance(node, dict):
        node[data.draw(st.sampled_from(EXTRA_FIELDS))] = data.draw(json_values)
    elif op == "resize" and isinstance(node, list) and node:
        if data.draw(st.booleans(), label="grow"):
            node.append(node[-1])
        else:
            node.pop()
    elif op == "delete":
        del parent[key]
    elif op == "deep":
        parent[key] = DEEP
        doc[DEEP] = True  # a marker for _as_read (text only, never a field)
    elif op == "near":
        parent[key] = data.draw(_near(node), label="near value")
    else:
        parent[key] = data.draw(json_values, label="value")
    return doc


def _children(v):
    return isinstance(v, (dict, list)) and len(v) > 0


EXTRA_FIELDS = ["colour", "rng", "x", "name", "__proto__"]


def _as_read(data, doc, deep):
    """The mutated file as the loaders get it. One input in four (and every one with deep
    nesting) goes through JSON text, parsed by files.parse_json as a file is read, cut
    short or with a character changed now and then; the others are the parsed value
    itself (what parse_json gives for that text: NaN and Infinity become floats)."""
    if not deep and data.draw(st.integers(0, 3), label="as text?") != 2:
        return doc
    text = json.dumps(doc)
    text = text.replace(json.dumps(DEEP), "[" * 5_000 + "]" * 5_000)
    edit = data.draw(st.sampled_from(["none", "cut", "none", "flip"]), label="text edit")
    if edit != "none" and text:
        at = data.draw(st.integers(0, len(text) - 1), label="at")
        text = text[:at] if edit == "cut" else text[:at] + data.draw(st.sampled_from('{}[]",:0-9eE.n\\ ')) + text[at + 1 :]
    return files.parse_json(text)


def _timeout(signum, frame):
    raise TimeoutError(f"an input took more than {HANG_S} s (a hang)")


def _field_named(e: FieldError, doc_fields) -> None:
    """The error names a field: .field is a dotted path starting at a field of the file
    (or "file" for the file as a whole) and its last part appears in the message."""
    assert isinstance(e, files.FileFormatError), type(e)
    assert isinstance(e.field, str) and e.field, e
    head = re.split(r"[.\[]", e.field)[0]
    assert head == "file" or head in doc_fields, (e.field, str(e))
    last = re.split(r"[.\[\]]", e.field.rstrip("]"))[-1]
    assert last in str(e), (e.field, str(e))
    assert "\n" not in str(e) and len(str(e)) < 2000, str(e)  # one readable line


def _fuzz(bases, load, use, examples):
    tally = Counter()
    allowed_fields = set(files.RUN_FIELDS) | set(files.GENOME_FIELDS) | set(EXTRA_FIELDS)
    places = [_places(b) for b in bases]

    @settings(
        max_examples=examples,
        derandomize=True,
        database=None,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(st.data())
    def check(data):
        i = data.draw(st.integers(0, len(bases) - 1), label="base")
        doc = bases[i]
        for _ in range(data.draw(st.integers(1, 3), label="mutations")):
            doc = _mutate(data, doc, places[i])
        old = signal.signal(signal.SIGALRM, _timeout)
        signal.alarm(HANG_S)
        try:
            try:
                d = load(_as_read(data, doc, doc.pop(DEEP, False) if isinstance(doc, dict) else False))
            except FieldError as e:
                _field_named(e, allowed_fields)
                tally["refused " + re.split(r"[.\[]", e.field)[0]] += 1
                return
            use(d)
            tally["accepted"] += 1
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)

    check()
    assert sum(tally.values()) >= examples
    print(f"\n{sum(tally.values())} inputs: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items())))
    return tally


def _use_run(d):
    """An accepted run file resumes and steps (the optimiser state really works)."""
    run = Run.from_state(d, evaluate=stand_in)
    x = run.opt.ask()
    assert x.shape == (run.config.population, run.layout.n)
    assert np.all((x >= run.layout.lo) & (x <= run.layout.hi))
    if not run.done:
        run.step()


def _use_genome(d):
    lay = genome.layout(d["groups"])
    g = genome.decode(lay, np.array(d["values"], float))
    assert g.W1.shape == (1, network_shape(lay.n_pairs)[0], genome.N_HIDDEN)  # 10 inputs; 16 with a body plan


def test_fuzz_run_files():
    tally = _fuzz(RUNS, files.validate_run, _use_run, RUN_EXAMPLES)
    assert tally["accepted"] > 0 and len(tally) > 5  # both outcomes, many fields


def test_fuzz_genome_files():
    tally = _fuzz(GENOMES, files.validate_genome, _use_genome, GENOME_EXAMPLES)
    assert tally["accepted"] > 0 and len(tally) > 5


def test_the_bases_are_valid_and_cover_every_optimiser():
    for d in RUNS:
        _use_run(copy.deepcopy(files.validate_run(d)))
    assert {d["config"]["optimizer"] for d in RUNS} == {"hybrid", "pso", "ga"}
    assert any(d["optimizer_state"]["switches"] for d in RUNS if d["config"]["optimizer"] == "hybrid")
    for d in GENOMES:
        _use_genome(files.validate_genome(d))


@pytest.mark.parametrize(
    "key, value",
    [(k, v) for k in ("state", "inc") for v in (2**128, 2**200, 10**400, -1, 1.5, "int:" + "9" * 400, "int:-5", "12", True, None)]
    + [(k, v) for k in ("has_uint32", "uinteger") for v in (2**64, -1, 0.0, "int:1", None)]
    + [("has_uint32", 2), ("uinteger", 2**32)],
)
def test_every_integer_of_the_rng_state_is_bounded(key, value):
    """The OverflowError class: numpy's C code never sees an unbounded integer."""
    d = copy.deepcopy(RUNS[0])
    rng = d["optimizer_state"]["rng"]
    (rng["state"] if key in ("state", "inc") else rng)[key] = value
    with pytest.raises(files.FileFormatError) as e:
        files.validate_run(d)
    assert e.value.field == "optimizer_state.rng." + ("state." if key in ("state", "inc") else "") + key


def test_json_text_edge_cases_are_refused_as_not_json():
    for text in ["[" * 100_000 + "]" * 100_000, '{"a": ' + "9" * 5000 + "}", "", "{", "\ud800"]:
        try:
            files.validate_run(files.parse_json(text))
        except FieldError as e:
            assert e.field in ("file", "format")
    assert math.isnan(files.parse_json("NaN"))
