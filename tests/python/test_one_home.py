"""Each fact has one home, and its readers read it from there (issue 15, section 3)."""

import dataclasses


from pysim import api
from pysim.engine import drives, genome, model, network
from pysim.evolution.optim import PARAMS as OPT_PARAMS
from pysim.evolution.optim import SOURCES
from pysim.engine.params import PARAMS
from pysim.tools.bench import random_net


def test_network_and_spring_sizes_come_from_network_and_model():
    assert (genome.N_IN, genome.N_HIDDEN, genome.N_OUT) == (network.N_IN, network.N_HIDDEN, network.N_OUT) == (10, 8, 3)
    assert genome.N_PAIRS is model.N_PAIRS and model.N_PAIRS == 3
    assert genome.layout(genome.EXPERIMENTS[3]).n == 126 + 2 * 3 + 4 * 3


def test_the_goal_count_is_the_models():
    assert len(model.build_model().goals) == model.N_GOALS == 4
    assert model.GOALS == (0, 1, 2, 3)
    t = api.simulate({"source": {"kind": "genome", "genome": [0.5] * 126}, "steps": 2})
    assert t["fish"] == model.N_GOALS  # a genome swims to every goal


def test_spring_and_attachment_gene_bounds_are_the_parameters_ranges():
    for kind, name in genome.PARAM_OF_KIND.items():
        assert genome.KINDS[kind]["bounds"] == (PARAMS[name].lo, PARAMS[name].hi), kind


def test_the_benchmark_networks_are_drawn_from_the_genome_start_ranges(monkeypatch):
    # with every gain 2, make_net's folded weights W a/2 and thresholds θ a/2 are the raw genes
    monkeypatch.setitem(genome.KINDS["gain"], "start", (2.0, 2.0))
    monkeypatch.setitem(genome.KINDS["w"], "start", (3.0, 4.0))
    net = random_net(50, seed=1)
    assert 3.0 <= net.W1.min() and net.W2.max() <= 4.0
    lo, hi = genome.KINDS["theta"]["start"]
    assert lo <= net.c1.min() and net.c2.max() <= hi


def test_the_drive_ranges_are_pysim_drives():
    fields = {f["name"]: f for f in api.describe()["drives"]}
    assert (fields["z"]["lo"], fields["z"]["hi"]) == (drives.Z.lo, drives.Z.hi)
    for engine, protocol in (("amplitude", "amplitude"), ("frequency", "frequency"), ("phase_lag", "phaseLag")):
        p = drives.WAVE[engine]
        assert (fields[protocol]["lo"], fields[protocol]["hi"], fields[protocol]["default"]) == (p.lo, p.hi, p.default)
        assert getattr(drives.Wave(), engine) == p.default


def test_each_optimiser_number_names_its_source_in_its_field():
    for cls in OPT_PARAMS.values():
        for f in dataclasses.fields(cls):
            if f.name not in ("pso", "ga"):
                assert f.metadata["source"] in ("paper", "choice") and f.metadata["doc"], (cls, f.name)
                assert SOURCES[f.name] == f.metadata["source"]
    assert api.describe()["optimisers"]["sources"] == SOURCES
