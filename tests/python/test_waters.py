"""pysim.results.waters: the paper's water against the reactive water, seed for seed, on
made-up analysis rows whose answers are known."""

from pysim.results import waters
from pysim.results.intervals import median_interval


def _row(water, seed, st, stride, head_per_speed, e=2, reach=3.0):
    return {
        "experiment": e,
        "seed": seed,
        "water": water,
        "stored_fitness": 1e8 * (seed + 1),
        "reach_time": [reach, None, None, None],
        "speed": 2.0,
        "tail_frequency": 4.0,
        "tail_amplitude": 0.9,
        "head_amplitude": head_per_speed * 2.0,
        "head_amplitude_per_speed": head_per_speed,
        "strouhal": st,
        "amplitude_per_length": 0.3,
        "stride_length": stride,
        "head_tail_ratio": 0.4,
    }


def rows():
    paper = [_row("paper", s, st, 0.15, 0.3) for s, st in enumerate((1.6, 1.8, 2.0, 2.2, 1.9))]
    reactive = [_row("reactive", s, st, 0.3, 0.31) for s, st in enumerate((0.5, 0.45, 0.7, 0.6, 0.35))]
    return [*paper, _row("paper", 7, 9.0, 0.1, 0.3), *reactive]  # seed 7: paper's water only, left out


def test_seed_for_seed_medians_intervals_and_the_three_answers():
    c = waters.compare(rows(), 2)
    assert c is not None and c["seeds"] == [0, 1, 2, 3, 4] and c["runs"] == 5
    got = {m["key"]: m for m in c["measures"]}
    assert got["strouhal"]["paper"] == median_interval([1.6, 1.8, 2.0, 2.2, 1.9])  # seed 7's 9.0 left out
    assert got["strouhal"]["paper"][0] == 1.9 and got["strouhal"]["reactive"][0] == 0.5
    assert got["strouhal"]["inside"] == {"paper": 0, "reactive": 1}  # 0.35 lies in 0.2-0.4
    assert got["strouhal"]["apart"] is True
    assert got["fitness"]["paper"] == got["fitness"]["reactive"]  # the same seeds, the same made-up fitness
    assert got["fitness"]["apart"] is False
    a = c["answers"]
    assert a["strouhal"]["better"] is True  # 0.5 lies 0.1 above the range, 1.9 lies 1.5 above
    assert a["stride"]["better"] is True and a["stride"]["apart"] is True  # 0.3 > 0.15
    assert a["head"]["better"] is False and a["head"]["same"] is False  # 0.31 s per m/s is not steadier than 0.3


def test_medians_within_one_percent_are_about_the_same():
    """Neither a yes nor a no: experiment 2's head moved by 0.2 % between the waters."""
    rs = rows()
    for r in rs:
        if r["water"] == "reactive":
            r["head_amplitude_per_speed"] = 0.2995  # 0.17 % below the paper's water's 0.3
    a = waters.compare(rs, 2)["answers"]["head"]
    assert a["same"] is True and a["better"] is None
    assert waters.SAME == 0.01


def test_a_water_without_runs_gives_none_and_unmeasurable_values_stay_none():
    assert waters.compare([r for r in rows() if r["water"] == "paper"], 2) is None
    assert waters.compare(rows(), 3) is None
    rs = rows()
    for r in rs:
        r["stride_length"] = None
    c = waters.compare(rs, 2)
    assert c is not None and c["answers"]["stride"] == dict.fromkeys(("paper", "reactive", "better", "same", "apart"))
