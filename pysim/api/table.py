"""The one table of worker functions: per name its function, the keys of its argument
and of its result (TypedDicts, in the protocol's camelCase names), its transport, and
whether the page may re-send it to a new worker after a crash and interrupt it.

web/src/worker/functions.ts is the page's row for each name; the worker compares the two
at start-up through `table_json()`, and tests/e2e/worker-results.unit.spec.ts does in CI.
Values are checked by the functions themselves (pysim.api.checks): a TypedDict here says
which keys there are, not which values are allowed.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal, NotRequired, TypedDict, is_typeddict

from .. import __version__
from .code import code_bench, code_check, code_drive
from .describe import describe, layouts_by_groups
from .exports import export_statistics, export_trajectory
from .files import evaluate_genomes_riding, file_check, genome_analyse, genome_file, genome_view
from .race import race_score, race_trajectory
from .runs import (
    evolution_ask,
    evolution_best,
    evolution_check,
    evolution_checkpoint,
    evolution_restore,
    evolution_start,
    evolution_step,
    evolution_stop,
    evolution_tell,
)
from .simulate import bench_iteration, simulate

Transport = Literal["json", "arrays"]
Overrides = dict[str, float | str | bool]
Wire = list[float | str]  # float64 values; the non-finite ones as "NaN", "Infinity", "-Infinity"
Array = Any  # a 1-D numpy array (a typed array on the page)

# ---------------------------------------------------------------- arguments


class Config(TypedDict):
    optimiser: str
    groups: list[str]
    population: int
    iterations: int
    seed: int
    params: NotRequired[Overrides]
    optimiserParams: NotRequired[dict[str, Any]]
    fitnessCode: NotRequired[str]


class SimulateArgs(TypedDict):
    source: dict[str, Any]  # {kind: "drive", drive} or {kind: "genome", genome, groups, goals?}
    params: NotRequired[Overrides]
    steps: NotRequired[int]


class RunRef(TypedDict):
    runId: str


class EvaluateArgs(TypedDict):
    runId: NotRequired[str]  # a run in this worker, or
    config: NotRequired[Config]  # a configuration (any worker)
    genomes: Wire
    population: int
    views: NotRequired[list[GenomeArgs]]  # with runId: genome_view requests riding in the batch


class TellArgs(TypedDict):
    runId: str
    fitness: Wire
    perGoal: Wire
    flags: Wire


class BenchArgs(TypedDict, total=False):
    population: int
    steps: int
    repeats: int


class FileArgs(TypedDict):
    file: dict[str, Any]


class GenomeArgs(TypedDict):
    groups: list[str]
    genome: list[float]
    params: NotRequired[Overrides]
    fitness: NotRequired[float | None]


class GenomeFileArgs(GenomeArgs):
    perGoal: NotRequired[list[float] | None]
    fitnessCode: NotRequired[str]


class ExportStatisticsArgs(TypedDict):
    file: dict[str, Any]
    bestPerGoal: list[list[float] | None] | None
    source: str


class ExportTrajectoryArgs(TypedDict):
    groups: list[str]
    genome: list[float]
    params: NotRequired[Overrides]
    source: str


class RaceArgs(TypedDict):
    racers: list[GenomeArgs]
    goal: NotRequired[int]


class CodeCheckArgs(TypedDict):
    entry: Literal["drive", "fitness"]
    code: str


class CodeDriveArgs(TypedDict):
    code: str
    goals: NotRequired[list[int]]
    steps: NotRequired[int]
    params: NotRequired[Overrides]


class CodeBenchArgs(TypedDict):
    code: str
    population: NotRequired[int]
    steps: NotRequired[int]
    repeats: NotRequired[int]
    params: NotRequired[Overrides]


# ---------------------------------------------------------------- results
# Results of many keys (describe's nested tables, a genome's analysis, file summaries)
# are None below: their keys are checked where they are made, by the unit test that
# passes every function's real result through the page's strict schema.


class Description(TypedDict):
    pysimVersion: str
    model: dict[str, Any]
    params: list[dict[str, Any]]
    drives: list[dict[str, Any]]
    config: list[dict[str, Any]]  # RunConfig's population, iterations, seed (pysim.spec)
    network: dict[str, Any]
    networks: dict[str, Any]  # the network of each number of pair slots ("3", "6")
    genomeLayouts: dict[str, Any]
    genomeLayoutsByGroups: dict[str, Any]
    optimisers: dict[str, Any]
    solvers: list[dict[str, Any]]
    code: dict[str, Any]


class Trajectory(TypedDict):
    dt: float
    frames: int
    fish: int
    bodies: int
    springs: int
    pairs: int  # spring pair slots: 3, or 6 with a body plan (z, output: one per pair)
    inputs: int  # the network's inputs per frame (obs): 10, or 16 with a body plan
    springOn: list[bool]  # fish x springs: the spring exists (a body plan's absent ones: False)
    springBodies: list[int]  # fish x springs x 2: the bodies each spring joins [front, back]
    pose: Array
    depth: Array
    head: Array
    tail: Array
    springEnds: Array
    springForce: Array
    goals: Array
    fitness: Array
    springLength: Array
    jointAngle: Array
    z: Array
    obs: Array
    hidden: Array
    output: Array


class GenomeView(TypedDict):
    trajectory: Trajectory  # simulate's, towards the 4 goals
    analysis: dict[str, Any]  # genome_analyse's (its keys: see the note above)


class RunStarted(TypedDict):
    runId: str
    genomeLength: int


class ProgressRecord(TypedDict):
    iteration: int
    phase: str
    best: float
    iterationBest: float
    mean: float
    seconds: float
    done: bool
    genome: list[float]
    perGoal: list[float]
    customFitness: bool
    codeOutput: NotRequired[dict[str, Any]]
    raw: dict[str, Any]


class Asked(TypedDict):
    genomes: Array
    population: int
    genomeLength: int
    iteration: int
    config: Config


class Evaluated(TypedDict):
    fitness: Array
    perGoal: Array
    flags: Array
    views: NotRequired[list[GenomeView | None]]  # each riding request's genome_view answer


class BestOf(TypedDict):
    genome: list[float]
    fitness: float
    groups: list[str]


class Stopped(TypedDict):
    state: Literal["stopped"]


class BenchResult(TypedDict):
    seconds: list[float]
    fishSteps: int


class Checked(TypedDict):
    config: Config
    genomeLength: int
    experiment: int | None


class CsvFile(TypedDict):
    text: str
    filename: str
    columns: list[str]
    rows: int


class RaceScore(TypedDict):
    goal: int
    racers: list[dict[str, Any]]
    problems: list[dict[str, Any]]
    rank: list[int]
    order: list[int]


class CodeChecked(TypedDict):
    entry: str
    chars: int
    lines: int
    line: int
    linkable: bool
    maxChars: int
    maxLinkChars: int


class CodeDrive(Trajectory):
    stdout: str
    stderr: str
    notes: list[str]
    vectorised: bool


class CodeBench(TypedDict):
    population: int
    builtinSeconds: float
    customSeconds: float
    slowdown: float
    vectorised: bool
    parts: dict[str, float]


class Version(TypedDict):
    pysim: str
    protocol: str


# ---------------------------------------------------------------- the table


@dataclass(frozen=True)
class Function:
    """One worker function. `args`/`result`: a TypedDict of the keys, or None for a value
    that is not an object of fixed keys (a dict by name, a list, null)."""

    fn: Callable[[Any], Any]
    args: type | None
    result: type | None
    transport: Transport = "json"
    resendable: bool = False  # asks nothing of a worker's memory: safe to send to a new one
    interruptible: bool = False  # runs a student's code: Stop may interrupt it


def version(_arg: None = None) -> Version:
    """pysim's version, and the protocol's: the first 12 hex digits of table_json()'s
    sha256 (any change of a name, a flag or a key changes it)."""
    return {"pysim": __version__, "protocol": hashlib.sha256(table_json().encode()).hexdigest()[:12]}


def _layouts(_arg: None = None) -> dict[str, Any]:
    """layouts_by_groups, as a worker function (its argument is null)."""
    return layouts_by_groups()


FUNCTIONS: dict[str, Function] = {
    "describe": Function(describe, None, Description, resendable=True),
    "simulate": Function(simulate, SimulateArgs, Trajectory, "arrays", resendable=True),
    "evolution_start": Function(evolution_start, Config, RunStarted),
    "evolution_step": Function(evolution_step, RunRef, ProgressRecord),
    "evolution_ask": Function(evolution_ask, RunRef, Asked, "arrays"),
    "evaluate_genomes": Function(evaluate_genomes_riding, EvaluateArgs, Evaluated, "arrays"),
    "evolution_tell": Function(evolution_tell, TellArgs, ProgressRecord),
    "evolution_best": Function(evolution_best, RunRef, BestOf),
    "evolution_stop": Function(evolution_stop, RunRef, Stopped),
    "bench_iteration": Function(bench_iteration, BenchArgs, BenchResult),
    "evolution_check": Function(evolution_check, Config, Checked, resendable=True),
    "evolution_checkpoint": Function(evolution_checkpoint, RunRef, None),
    "file_check": Function(file_check, FileArgs, None, resendable=True),
    "evolution_restore": Function(evolution_restore, FileArgs, None),
    "genome_file": Function(genome_file, GenomeFileArgs, None, resendable=True),
    "layouts_by_groups": Function(_layouts, None, None),
    "genome_analyse": Function(genome_analyse, GenomeArgs, None, resendable=True),
    "genome_view": Function(genome_view, GenomeArgs, GenomeView, "arrays", resendable=True),
    "export_statistics": Function(export_statistics, ExportStatisticsArgs, CsvFile, resendable=True),
    "export_trajectory": Function(export_trajectory, ExportTrajectoryArgs, CsvFile, resendable=True),
    "race_score": Function(race_score, RaceArgs, RaceScore, resendable=True),
    "race_trajectory": Function(race_trajectory, RaceArgs, Trajectory, "arrays", resendable=True),
    "code_check": Function(code_check, CodeCheckArgs, CodeChecked, interruptible=True),
    "code_drive": Function(code_drive, CodeDriveArgs, CodeDrive, "arrays", interruptible=True),
    "code_bench": Function(code_bench, CodeBenchArgs, CodeBench, interruptible=True),
    "version": Function(version, None, Version, resendable=True),
}


def keys(spec: type | None) -> list[str]:
    """A TypedDict's keys, sorted ([] for None)."""
    if spec is None or not is_typeddict(spec):
        return []
    return sorted(spec.__required_keys__ | spec.__optional_keys__)  # type: ignore[attr-defined]


def table_json() -> str:
    """The table as the page compares it: name -> transport, resendable, interruptible,
    and the keys of argument and result."""
    return json.dumps(
        {
            name: {
                "transport": f.transport,
                "resendable": f.resendable,
                "interruptible": f.interruptible,
                "args": keys(f.args),
                "result": keys(f.result),
            }
            for name, f in FUNCTIONS.items()
        }
    )
