"""pysim.api's run files: check, checkpoint, restore, imported files, layouts, optimisers."""
import json

import numpy as np
import pytest

from pysim import api, files, genome

CFG = {"optimiser": "hybrid", "groups": ["network", "springs"], "population": 4,
       "iterations": 4, "seed": 3, "params": {"k": 6000}}


def test_describe_has_every_group_mix_and_the_optimisers_table2():
    d = api.describe()
    json.dumps(d)
    by = d["genomeLayoutsByGroups"]
    assert {k: v["n"] for k, v in by.items()} == {
        "network": 126, "network,springs": 132, "network,attachments": 138,
        "network,springs,attachments": 144}
    assert by["network,springs,attachments"] == d["genomeLayouts"]["3"]
    opt = d["optimisers"]
    assert opt["defaults"]["pso"]["w"] == 0.9 and opt["defaults"]["ga"]["elite_frac"] == 0.2
    assert opt["defaults"]["hybrid"]["pso"]["c1"] == 2.0
    assert opt["sources"]["w"] == "paper" and opt["sources"]["patience"] == "choice"


def test_check_normalises_and_names_bad_fields():
    out = api.evolution_check(CFG)
    assert out["genomeLength"] == 132 and out["experiment"] == 2
    c = out["config"]
    assert c["params"] == {"k": 6000.0}                    # overrides only
    assert c["optimiserParams"]["patience"] == 10          # every optimiser parameter
    for bad, field in [({"population": 1}, "config.population"),
                       ({"iterations": 0}, "config.iterations"),
                       ({"seed": -1}, "config.seed"),
                       ({"optimiser": "sgd"}, "optimizer"),
                       ({"groups": ["legs"]}, "groups"),
                       ({"params": {"sigma": 9}}, "sigma"),
                       ({"optimiserParams": {"patience": 0}}, "patience"),
                       ({"colour": "red"}, "unknown field")]:
        with pytest.raises(ValueError, match=field):
            api.evolution_check({**CFG, **bad})


def test_checkpoint_restore_continues_identically():
    a = api.evolution_start(CFG)
    for _ in range(2):
        api.evolution_step(a)
    ck = api.evolution_checkpoint(a)
    json.dumps(ck, allow_nan=False)                      # strict JSON, what IndexedDB stores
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
    g = api.genome_file({"groups": CFG["groups"], "genome": best["genome"], "params": {"k": 6000},
                         "fitness": best["fitness"], "perGoal": best["perGoal"]})
    gs = api.file_check({"file": g})
    assert gs["kind"] == "genome" and gs["genome"] == best["genome"] and gs["params"] == {"k": 6000.0}
    bad = json.loads(json.dumps(ck))
    bad["best"]["values"][130] = 25000.0
    with pytest.raises(files.FileFormatError, match=r"best\.values\[130\]: 25000\.0 is not allowed; allowed: a finite number in \[1000, 20000\] N/m \(gene k2\)"):
        api.file_check({"file": bad})
    with pytest.raises(files.FileFormatError, match="format"):
        api.file_check({"file": {"format": "zip"}})
    with pytest.raises(files.FileFormatError, match="file"):
        api.file_check({"file": [1, 2]})
    with pytest.raises(files.FileFormatError, match="pysim-run"):
        api.evolution_restore({"file": g})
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
    m = api.genome_analyse({"groups": cfg["groups"], "genome": best["genome"], "params": {"k": 6000},
                            "fitness": best["fitness"]})
    json.dumps(m, allow_nan=False)
    assert m["fitnessMatches"] is True and m["stored_fitness"] == best["fitness"]
    assert m["per_goal"] == pytest.approx(best["perGoal"], rel=1e-9)
    assert len(m["k"]) == 3 and len(m["u"]) == 3 and len(m["reach_time"]) == 4
    off = api.genome_analyse({"groups": cfg["groups"], "genome": best["genome"], "params": {"k": 6000},
                              "fitness": best["fitness"] * 1.01})
    assert off["fitnessMatches"] is False
    api.evolution_stop(a)


def test_as_json_keeps_nulls_and_allows_only_run_file_functions():
    a = api.evolution_start(CFG)
    text = api.as_json({"fn": "evolution_checkpoint", "arg": a})
    assert json.loads(text)["best"] is None                 # 0 iterations: best is null
    with pytest.raises(ValueError, match="fn"):
        api.as_json({"fn": "evolution_stop", "arg": a})
    api.evolution_stop(a)
