"""`python -m pysim export RUN.json --csv DIR` (pysim/results/export.py, docs/csv.md): the two
files' header lines, columns and units, and numbers equal to the run file's."""

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pysim import api
from pysim.results import export

ROOT = Path(__file__).resolve().parents[2]
RUN = ROOT / "docs" / "runs" / "exp1-seed0.json"


def run(*args):
    p = subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def read(path: Path):
    """(comment line, units, header, rows as dicts) of an exported CSV."""
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[0].startswith("# ") and lines[1].startswith("# units: ")
    units = lines[1].removeprefix("# units: ").split(",")
    reader = csv.DictReader(io.StringIO("\n".join(lines[2:])))
    rows = list(reader)
    return lines[0], units, reader.fieldnames, rows


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("csv")
    rc, _, err = run("export", str(RUN), "--csv", str(out))
    assert rc == 0, err
    assert "statistics.csv (500 rows)" in err and "trajectory.csv (1204 rows)" in err
    return out


def test_statistics_csv_has_the_documented_columns_units_and_the_run_files_numbers(exported):
    head, units, names, rows = read(exported / "statistics.csv")
    assert head == f"# pysim {export.__version__} export of exp1-seed0.json, schema csv-1, statistics"
    assert names == [
        "iteration", "phase", "best", "best_so_far", "mean", "seconds",
        "best_goal0", "best_goal1", "best_goal2", "best_goal3",
    ]  # fmt: skip
    assert units == ["1", "-", "1", "1", "1", "s", "1", "1", "1", "1"]
    h = json.loads(RUN.read_text())["history"]
    assert len(rows) == 500
    assert [int(r["iteration"]) for r in rows] == h["iteration"]
    assert [r["phase"] for r in rows] == h["phase"]
    assert [float(r["best"]) for r in rows] == h["best"]  # exactly: repr round-trips
    assert [float(r["mean"]) for r in rows] == h["mean"]
    so_far = [float(r["best_so_far"]) for r in rows]
    assert so_far == sorted(so_far) and so_far[-1] == max(h["best"])
    assert so_far[-1] == json.loads(RUN.read_text())["best"]["fitness"]
    assert rows[0]["best_goal0"] == ""  # a file written before history.best_per_goal


def test_trajectory_csv_is_the_best_genome_resimulated_towards_the_4_goals(exported):
    head, units, names, rows = read(exported / "trajectory.csv")
    assert head.endswith("export of exp1-seed0.json, schema csv-1, trajectory")
    assert names[:6] == ["goal", "t", "com_x", "com_y", "head_x", "head_y"]
    assert names[6:11] == [f"joint{j}" for j in range(1, 6)]
    assert names[11:17] == [f"spring_length_{s}" for s in ("L0", "L1", "L2", "R0", "R1", "R2")]
    assert names[17:23] == [f"spring_force_{s}" for s in ("L0", "L1", "L2", "R0", "R1", "R2")]
    assert names[23:] == ["f_D", "f_T"]
    assert units[:6] == ["1", "s", "m", "m", "m", "m"] and units[6:11] == ["rad"] * 5
    assert units[11:17] == ["m"] * 6 and units[17:23] == ["N"] * 6 and units[23:] == ["1", "1"]
    assert len(rows) == 4 * 301
    per_goal = json.loads(RUN.read_text())["best"]["per_goal"]
    for g in range(4):
        mine = [r for r in rows if r["goal"] == str(g)]
        assert [float(r["t"]) for r in mine[:2]] == [0.0, pytest.approx(1 / 60)]
        assert mine[0]["f_D"] == "" and mine[0]["f_T"] == ""  # no step ends at t = 0
        fitness = sum(float(r["f_D"]) + float(r["f_T"]) for r in mine[1:])  # eq. 10
        assert fitness == pytest.approx(per_goal[g], rel=1e-9)
    assert float(rows[0]["head_x"]) == pytest.approx(1.3443857530938725)  # the head tip at rest


def test_the_page_gets_the_same_text_through_pysim_api(exported):
    f = json.loads(RUN.read_text())
    out = json.loads(api.call("export_statistics", json.dumps({"file": f, "source": "exp1-seed0.json"})))["ok"]
    assert out["text"] == (exported / "statistics.csv").read_text(encoding="utf-8")
    assert out["rows"] == 500 and out["columns"][:3] == ["iteration", "phase", "best"]
    per = [None] * 499 + [[1.5, 2.0, 3.0, 4.0]]
    out = json.loads(api.call("export_statistics", json.dumps({"file": f, "bestPerGoal": per})))["ok"]
    assert out["text"].splitlines()[-1].endswith(",1.5,2.0,3.0,4.0")
    req = {"groups": f["config"]["groups"], "genome": f["best"]["values"], "source": "exp1-seed0.json"}
    out = json.loads(api.call("export_trajectory", json.dumps(req)))["ok"]
    assert out["text"] == (exported / "trajectory.csv").read_text(encoding="utf-8")


def test_bad_requests_name_the_field():
    f = json.loads(RUN.read_text())
    err = json.loads(api.call("export_statistics", json.dumps({"file": f, "bestPerGoal": [[1, 2, 3, 4]]})))["error"]
    assert err["field"] == "bestPerGoal" and "500 entries" in err["allowed"]
    bad = [None] * 499 + [[1, 2, 3]]
    err = json.loads(api.call("export_statistics", json.dumps({"file": f, "bestPerGoal": bad})))["error"]
    assert err["field"] == "bestPerGoal[499]"
    err = json.loads(api.call("export_statistics", json.dumps({"file": {"format": "pysim-genome"}})))["error"]
    assert err["field"] == "file.format"
    err = json.loads(api.call("export_trajectory", json.dumps({"groups": ["network"], "genome": [0.0]})))["error"]
    assert err["field"] == "genome"


def test_a_missing_file_is_one_line_and_status_2(tmp_path):
    rc, _, err = run("export", str(tmp_path / "nope.json"), "--csv", str(tmp_path))
    assert rc == 2 and err.count("\n") == 1 and "nope.json: cannot read" in err


def test_docs_csv_documents_every_column_with_its_unit():
    doc = (ROOT / "docs" / "csv.md").read_text(encoding="utf-8")
    for name, unit, meaning in (*export.STATISTICS_COLUMNS, *export.TRAJECTORY_COLUMNS, *export.BODYPLAN_TRAJECTORY_COLUMNS):
        assert f"| `{name}` | {unit} | {meaning} |" in doc, name


def test_a_new_run_files_statistics_carry_each_iterations_best_per_goal(tmp_path):
    # evolve writes history.best_per_goal; the CSV's best_goal columns are those numbers,
    # and their product is the iteration's best (SPEC §9: fitness = product over goals)
    rc, _, err = run(
        "evolve", "--experiment", "1", "--population", "4", "--iterations", "3", "--seed", "2", "--out", str(tmp_path / "r.json")
    )
    assert rc == 0, err
    d = json.loads((tmp_path / "r.json").read_text())
    per = d["history"]["best_per_goal"]
    assert len(per) == 3 and all(len(g) == 4 for g in per)
    rc, _, err = run("export", str(tmp_path / "r.json"), "--csv", str(tmp_path / "csv"))
    assert rc == 0, err
    _, _, _, rows = read(tmp_path / "csv" / "statistics.csv")
    for r, g, best in zip(rows, per, d["history"]["best"], strict=True):
        assert [float(r[f"best_goal{k}"]) for k in range(4)] == g
        assert float(np.prod(g)) == pytest.approx(best, rel=1e-12)


def test_a_body_plan_genomes_trajectory_has_12_springs_and_names_its_plan(tmp_path):
    from helpers import bodyplan_file
    from pysim.engine.fish import make_fish
    from pysim.results import analysis, files

    bodyplan_file(tmp_path / "g.json", plan=((0, 0, 3), (2, 1, 5)), params={"steps": 60})
    rc, _, err = run("export", str(tmp_path / "g.json"), "--csv", str(tmp_path / "out"))
    assert rc == 0 and "trajectory.csv (244 rows)" in err, err
    head, units, names, rows = read(tmp_path / "out" / "trajectory.csv")
    assert head.endswith("export of g.json, schema csv-1, trajectory, body plan 0:0-3,2:1-5")
    springs = [f"{side}{j}" for side in "LR" for j in range(6)]
    assert names[11:35] == [f"spring_length_{s}" for s in springs] + [f"spring_force_{s}" for s in springs]
    assert names == [c[0] for c in export.BODYPLAN_TRAJECTORY_COLUMNS] and len(units) == len(names) == 37
    assert units[11:23] == ["m"] * 12 and units[23:35] == ["N"] * 12
    have = {"L0", "L2", "R0", "R2"}
    for r in rows:
        assert all((r[f"spring_length_{s}"] != "") == (s in have) for s in springs)
        assert all((r[f"spring_force_{s}"] != "") == (s in have) for s in springs)
    # the springs' lengths are the replay's; pair 0 (body 0 to 3 at the side centres) starts
    # as long as the paper's pair 0
    rep = analysis.replay(files.load_genome(tmp_path / "g.json"))
    L = rep.traj["spring_length"][0]
    assert float(rows[0]["spring_length_L0"]) == L[0, 0] and float(rows[0]["spring_length_L2"]) == L[0, 2]
    assert L[0, 0] == pytest.approx(make_fish(rep.model, 1).l0[0, 0], rel=1e-12) and L[0, 2] > 1.0
    for g in range(4):  # eq. 10: the sum of f_D + f_T is the goal's fitness
        mine = [r for r in rows if r["goal"] == str(g)]
        fitness = sum(float(r["f_D"]) + float(r["f_T"]) for r in mine[1:])
        assert fitness == pytest.approx(float(rep.rollout.fitness[g]), rel=1e-9)
