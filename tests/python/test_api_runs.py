"""pysim.api's run files: check, checkpoint, restore, imported files, layouts, optimisers."""

import json

import numpy as np
import pytest

from pysim import api
from pysim.engine import genome
from pysim.errors import FieldError
from pysim.results import claims

CFG = {
    "optimiser": "hybrid",
    "groups": ["network", "springs"],
    "population": 4,
    "iterations": 4,
    "seed": 3,
    "params": {"k": 6000},
}


def test_describe_has_every_group_mix_and_the_optimisers_table2():
    d = api.describe()
    json.dumps(d)
    by = d["genomeLayoutsByGroups"]
    assert {k: v["n"] for k, v in by.items()} == {
        "network": 126,
        "network,springs": 132,
        "network,attachments": 138,
        "network,springs,attachments": 144,
        # the body plan (experiment 4): 6 pair slots, a 16-8-6 network
        "network,bodyplan": 222,
        "network,springs,bodyplan": 234,
        "network,attachments,bodyplan": 246,
        "network,springs,attachments,bodyplan": 258,
    }
    assert by["network,springs,attachments"] == d["genomeLayouts"]["3"]
    assert by["network,springs,attachments,bodyplan"] == d["genomeLayouts"]["4"]
    assert by["network,bodyplan"]["network"] == {"inputs": 16, "hidden": 8, "outputs": 6}
    assert by["network,springs"]["network"] == {"inputs": 10, "hidden": 8, "outputs": 3}
    opt = d["optimisers"]
    assert opt["defaults"]["pso"]["w"] == 0.9 and opt["defaults"]["ga"]["elite_frac"] == 0.2
    assert opt["defaults"]["hybrid"]["pso"]["c1"] == 2.0
    assert opt["sources"]["w"] == "paper" and opt["sources"]["patience"] == "choice"


def test_check_normalises_and_names_bad_fields():
    out = api.evolution_check(CFG)
    assert out["genomeLength"] == 132 and out["experiment"] == 2
    c = out["config"]
    assert c["params"] == {"k": 6000.0}  # overrides only
    assert c["optimiserParams"]["patience"] == 10  # every optimiser parameter
    for bad, field in [
        ({"population": 1}, "config.population"),
        ({"iterations": 0}, "config.iterations"),
        ({"seed": -1}, "config.seed"),
        ({"seed": 2**53}, "config.seed"),  # JavaScript's exact integers
        ({"optimiser": "sgd"}, "config.optimiser"),  # the protocol's name
        ({"groups": ["legs"]}, "config.groups"),
        ({"groups": "network"}, "config.groups"),  # not a list of letters
        ({"params": {"sigma": 9}}, "config.params.sigma"),
        ({"optimiserParams": {"patience": 0}}, "config.optimiserParams.patience"),
        ({"optimiserParams": {"pso": {"w": 11}}}, "config.optimiserParams.pso.w"),
        ({"colour": "red"}, "config.colour"),
    ]:
        for check in (api.evolution_check, api.evolution_start):  # one parser for both
            with pytest.raises(FieldError) as e:
                check({**CFG, **bad})
            assert e.value.field == field, (bad, e.value)


def test_checkpoint_restore_continues_identically():
    a = api.evolution_start(CFG)
    for _ in range(2):
        api.evolution_step(a)
    ck = api.evolution_checkpoint(a)
    json.dumps(ck, allow_nan=False)  # strict JSON, what IndexedDB stores
    assert ck["format"] == "pysim-run" and ck["iteration"] == 2
    straight = [api.evolution_step(a)["best"] for _ in range(2)]
    b = api.evolution_restore({"file": json.loads(json.dumps(ck))})
    assert b["iteration"] == 2 and b["config"]["seed"] == 3 and len(b["history"]["best"]) == 2
    assert b["best"]["genome"] and len(b["best"]["perGoal"]) == 4
    resumed = [api.evolution_step(b)["best"] for _ in range(2)]
    assert resumed == straight
    api.evolution_stop(a), api.evolution_stop(b)


def test_file_check_of_run_and_genome_files_and_bad_files():
    a = api.evolution_start(CFG)
    api.evolution_step(a)
    ck = api.evolution_checkpoint(a)
    s = api.file_check({"file": ck})
    assert s["kind"] == "run" and s["iteration"] == 1
    best = s["best"]
    g = api.genome_file(
        {
            "groups": CFG["groups"],
            "genome": best["genome"],
            "params": {"k": 6000},
            "fitness": best["fitness"],
            "perGoal": best["perGoal"],
        }
    )
    gs = api.file_check({"file": g})
    assert gs["kind"] == "genome" and gs["genome"] == best["genome"] and gs["params"] == {"k": 6000.0}
    bad = json.loads(json.dumps(ck))
    bad["best"]["values"][130] = 25000.0
    msg = r"best\.values\[130\] = 25000\.0: allowed a finite number in \[1000, 20000\] N/m \(gene k2\)"
    with pytest.raises(FieldError, match=msg):
        api.file_check({"file": bad})
    for call, arg, field in (
        (api.file_check, {"file": {"format": "zip"}}, "file.format"),
        (api.file_check, {"file": [1, 2]}, "file"),
        (api.evolution_restore, {"file": g}, "file.format"),
    ):
        with pytest.raises(FieldError) as e:
            call(arg)
        assert e.value.field == field
    api.evolution_stop(a)


def test_genome_file_refuses_out_of_bounds():
    lay = genome.layout(["network"])
    g = np.zeros(lay.n)
    g[0] = 11
    with pytest.raises(ValueError, match="genome"):
        api.genome_file({"groups": ["network"], "genome": g.tolist()})


def test_genome_analyse_matches_the_evolved_fitness():
    cfg = {**CFG, "groups": ["network", "springs", "attachments"]}
    a = api.evolution_start(cfg)
    for _ in range(2):
        api.evolution_step(a)
    best = api.file_check({"file": api.evolution_checkpoint(a)})["best"]
    m = api.genome_analyse({"groups": cfg["groups"], "genome": best["genome"], "params": {"k": 6000}, "fitness": best["fitness"]})
    json.dumps(m, allow_nan=False)
    assert m["fitnessMatches"] is True and m["storedFitness"] == best["fitness"]
    assert m["perGoal"] == pytest.approx(best["perGoal"], rel=1e-9)
    assert len(m["k"]) == 3 and len(m["u"]) == 3 and len(m["reachTime"]) == 4
    assert m["experiment"] == 3
    by = {c["key"]: c for c in m["claims"]}  # pysim.results.claims, judged here
    assert list(by) == [c.key for c in claims.CLAIMS if c.judge]
    assert by["detour"]["indicative"] is True and by["head-steady"]["indicative"] is False
    assert by["k-twice"]["test"] == "within [8000, 12000] N/m"
    assert all(c["verdict"] in (True, False, None) and c["evidence"] for c in m["claims"])
    off = api.genome_analyse(
        {"groups": cfg["groups"], "genome": best["genome"], "params": {"k": 6000}, "fitness": best["fitness"] * 1.01}
    )
    assert off["fitnessMatches"] is False
    api.evolution_stop(a)


def test_call_answers_json_keeps_nulls_and_names_a_bad_field():
    a = json.loads(api.call("evolution_start", json.dumps(CFG)))["ok"]
    out = json.loads(api.call("evolution_checkpoint", json.dumps(a)))
    assert out["ok"]["best"] is None  # 0 iterations: best is null
    err = json.loads(api.call("evolution_step", json.dumps({"runId": "run-0"})))["error"]
    assert err["type"] == "FieldError" and err["field"] == "runId" and err["got"] == "'run-0'"
    assert err["message"].startswith("runId = 'run-0': allowed")
    err = json.loads(api.call("evolution_check", json.dumps({**CFG, "population": 1})))["error"]
    assert (err["field"], err["allowed"], err["got"]) == ("config.population", "an integer in [2, 10000]", "1")
    api.evolution_stop(a)


def test_every_worker_function_is_a_row_of_the_table():
    # the names are compared with the page's table by tests/e2e/worker-results.unit.spec.ts
    for name, f in api.FUNCTIONS.items():
        assert isinstance(f, api.Function) and callable(f.fn) and f.transport in ("json", "arrays"), name
        assert getattr(api, name) is f.fn and name in api.__all__
    table = json.loads(api.table_json())
    assert table["simulate"] == {
        "transport": "arrays",
        "resendable": True,
        "interruptible": False,
        "args": ["params", "source", "steps"],
        "result": sorted(table["race_trajectory"]["result"]),
    }
    assert json.loads(api.call("layouts_by_groups", "null"))["ok"]["network"]["n"] == 126


def test_unknown_or_mistransported_function_is_a_field_error_on_function():
    for name, caller in (("nope", api.call), ("simulate", api.call), ("describe", api.call_arrays)):
        out = caller(name, "null")
        err = (json.loads(out) if isinstance(out, str) else out)["error"]
        assert err["field"] == "function" and repr(name) in err["got"]


def test_call_arrays_returns_numpy_arrays_or_the_error():
    req = {"source": {"kind": "drive", "drive": {"kind": "wave"}}, "steps": 2}
    t = api.call_arrays("simulate", json.dumps(req))["ok"]
    assert isinstance(t["pose"], np.ndarray) and t["frames"] == 3
    req["source"]["drive"]["frequency"] = 99
    err = api.call_arrays("simulate", json.dumps(req))["error"]
    assert err["field"] == "drive.frequency" and err["allowed"] == "a number in [0, 30] Hz"


def test_a_bug_is_not_turned_into_a_field_error(monkeypatch):
    def broken(_arg):
        raise ZeroDivisionError("a bug")

    monkeypatch.setitem(api.FUNCTIONS, "describe", api.Function(broken, None, None))
    with pytest.raises(ZeroDivisionError):
        api.call("describe", "null")
