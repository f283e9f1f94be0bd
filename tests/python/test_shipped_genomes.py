"""Every genome shipped in public/genomes/ (the notebook's gallery) re-simulates to its
stored fitness, and public/genomes/index.json lists exactly those files."""

import json
import pathlib

import pytest

from pysim.engine import genome
from pysim.results import analysis, files

FOLDER = pathlib.Path(__file__).resolve().parents[2] / "public" / "genomes"
SHIPPED = sorted(p for p in FOLDER.glob("*.json") if p.name != "index.json") if FOLDER.is_dir() else []


def test_the_gallery_genomes_are_shipped():
    # an empty folder would make the tests below vanish (an empty parameter set): fail instead
    assert [p.name for p in SHIPPED] == ["exp1.json", "exp2.json", "exp3.json", "exp4.json"]


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_genome_re_simulates_to_its_fitness(path):
    g = files.load_genome(path)
    assert g["fitness"] is not None and g["per_goal"] is not None, "a shipped genome needs its fitness"
    m = analysis.analyse(g)
    assert m["fitness"] == pytest.approx(g["fitness"], rel=1e-9)
    assert m["per_goal"] == pytest.approx(g["per_goal"], rel=1e-9)


def test_index_lists_every_genome():
    index = json.loads((FOLDER / "index.json").read_text())
    assert index["format"] == "pysim-gallery" and index["version"] == 1
    entries = {e["file"]: e for e in index["genomes"]}
    assert sorted(entries) == [p.name for p in SHIPPED]
    for name, e in entries.items():
        g = files.load_genome(FOLDER / name)
        assert e.get("fitness", g["fitness"]) == g["fitness"]  # optional in the index
        assert tuple(genome.EXPERIMENTS[e["experiment"]]) == g["groups"]
        assert e["title"]
