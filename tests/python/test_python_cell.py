"""The Python cell's engine and worker functions (docs/python-cell.md): a student's
drive(t, obs) and fitness(trace), their refused returns and their errors' lines."""

import json

import numpy as np
import pytest

from pysim import api
from pysim.results import files
from pysim.usercode import starters
from pysim.errors import FieldError, UserCodeError
from pysim.evolution.run import Run, RunConfig
from pysim.engine.model import build_model
from pysim.engine.rollout import evaluate
from pysim.usercode.drive import OBS_FIELDS, simulate_drive
from pysim.usercode.fitness import TRACE_FIELDS, CustomFitness
from pysim.usercode.load import MAX_LINK_CODE_CHARS, load_drive, load_fitness

SHORT = {"steps": 40}  # model params: short trials


def drive_req(code, **kw):
    return {"code": code, "steps": 30, **kw}


def error_of(fn, *args) -> dict:
    with pytest.raises(UserCodeError) as info:
        fn(*args)
    return info.value.to_json()


def test_the_drive_starter_swims_towards_each_goal_vectorised():
    t = api.code_drive({"code": starters.text("drive"), "goals": [0, 1, 3]})
    assert (t["fish"], t["frames"]) == (3, 301) and t["vectorised"] is True
    assert t["notes"] == ["drive ran vectorised: one call per step for all fish"]
    end = t["head"].reshape(301, 3, 2)[-1]
    assert end[0, 0] > 5.0  # goal 0 ahead: over 5 m along +x in 5 s
    assert end[1, 1] > 1.5 and end[2, 1] < -1.5  # goal 1 left (+y), goal 3 right (−y): it steers
    z = t["z"].reshape(301, 3, 3)
    assert np.abs(z).max() <= 1.0 and z[0].tolist() == [[0.0] * 3] * 3  # frame 0: no control yet
    assert t["jointAngle"].shape == (301 * 3 * 5,) and t["hidden"].size == 0


def test_obs_holds_the_network_inputs_and_named_fields():
    seen = []
    code = "def drive(t, obs):\n    seen.append((t, obs))\n    return [[0.0, 0.0, 0.0]]\n"
    fn = load_drive(code)
    fn.fn.__globals__["seen"] = seen  # type: ignore[attr-defined]
    model = build_model()
    fish, r, info = simulate_drive(model, fn, [1], steps=3)
    t0, obs = seen[0]
    assert t0 == 0.0 and seen[1][0] == pytest.approx(1 / 60)
    assert set(obs.keys()) == set(OBS_FIELDS)
    assert obs.inputs.shape == (1, 10) and np.array_equal(obs.inputs, r.record["obs"][:1, 0])
    assert np.array_equal(np.asarray(obs), obs.inputs) and obs[2].tolist() == obs.cos_theta2.tolist() and len(obs) == 10
    # the start pose: the head tip is 1.344 m ahead of the centre of mass; goal 1 is 10 m to the left
    assert obs.goal_distance[0] == pytest.approx(np.hypot(10, model.head_tip.sum().real), rel=1e-12)
    assert obs.goal_angle[0] == pytest.approx(np.arctan2(10, -model.head_tip.sum().real), rel=1e-12)
    assert obs.joint_angles.shape == (1, 5) and not obs.joint_angles.any()
    assert obs.theta1[0] == pytest.approx(np.arctan2(obs.sin_theta1[0], obs.cos_theta1[0]))


def test_a_vectorised_and_a_per_fish_drive_give_the_same_trajectory():
    vec = "import numpy as np\ndef drive(t, obs):\n    return np.sin(6*np.pi*t - np.arange(3)) * np.ones((len(obs.step), 1))\n"
    per = "import math\ndef drive(t, obs):\n    return [math.sin(6*math.pi*t - j) for j in range(3)]\n"
    a = api.code_drive(drive_req(vec, goals=[0, 2]))
    b = api.code_drive(drive_req(per, goals=[0, 2]))
    assert (a["vectorised"], b["vectorised"]) == (True, False)
    np.testing.assert_allclose(a["pose"], b["pose"], rtol=0, atol=1e-12)


def test_three_fish_returning_pairs_first_are_not_taken_for_a_batch():
    # [z0, z1, z2], each (batch,), is (3, batch): with 3 fish that would pass as (batch, 3)
    # transposed, so 3 fish are shown to the drive as a batch of 4
    pairs_first = "import numpy as np\ndef drive(t, obs):\n    return [np.sin(6*t - j) + 0 * obs.goal_angle for j in range(3)]\n"
    per = "import math\ndef drive(t, obs):\n    return [math.sin(6*t - j) for j in range(3)]\n"
    a = api.code_drive(drive_req(pairs_first, goals=[0, 1, 2]))
    b = api.code_drive(drive_req(per, goals=[0, 1, 2]))
    assert (a["vectorised"], b["vectorised"]) == (False, False) and a["fish"] == 3
    np.testing.assert_allclose(a["z"], b["z"], rtol=0, atol=1e-15)
    ok = (
        "import numpy as np\n"
        "def drive(t, obs):\n"
        "    return np.stack([2 * np.sin(6*t - j) + 0 * obs.goal_angle for j in range(3)], -1)\n"
    )
    c = api.code_drive(drive_req(ok, goals=[0, 1, 2]))
    assert c["vectorised"] is True and np.array_equal(c["z"].reshape(31, 3, 3)[1:, 0], c["z"].reshape(31, 3, 3)[1:, 2])
    assert c["notes"][0].startswith("z clipped to [-1, 1]: ")
    clipped = int(c["notes"][0].split(": ")[1].split(" ")[0])
    assert clipped == 3 * int((np.abs(2 * np.sin(6 * np.arange(30) / 60 - np.arange(3)[:, None])) > 1).sum())


def test_out_of_range_z_is_clipped_with_a_note():
    t = api.code_drive(drive_req("def drive(t, obs):\n    return [2.0, -3.0, 0.5]\n"))
    assert t["notes"][0] == "z clipped to [-1, 1]: 60 value(s) were outside, the first 2 at t = 0 s"
    assert t["z"].reshape(31, 3)[1:].tolist() == [[1.0, -1.0, 0.5]] * 30


@pytest.mark.parametrize(
    "body, what",
    [
        ("return [1.0, 2.0]", "an array of shape (2,) at t = 0 s for fish 0"),
        ("return [0.0, float('nan'), 0.0]", "a value that is not a finite number at t = 0 s for fish 0"),
        ("return 'fast'", "str at t = 0 s for fish 0"),
        ("return None if t > 0.1 else [0, 0, 0]", "None at t = 0.116667 s for fish 0"),
    ],
)
def test_a_wrong_drive_return_is_refused_with_what_was_expected(body, what):
    code = f"import math\n\ndef drive(t, obs):\n    {body}\n"
    e = error_of(api.code_drive, drive_req(code))
    assert (e["kind"], e["line"], e["field"]) == ("return", 3, "code")
    assert e["message"] == f"drive (line 3) returned {what}; expected 3 numbers in [-1, 1]"


def test_a_syntax_error_names_its_line():
    code = "import numpy as np\n\ndef drive(t, obs):\n    z = [0, 0, 0\n    return z\n"
    e = json.loads(api.call("code_check", json.dumps({"entry": "drive", "code": code})))["error"]
    assert e["type"] == "UserCodeError" and (e["kind"], e["line"]) == ("syntax", 4)
    assert e["message"] == "line 4: SyntaxError: '[' was never closed" and 'File "<cell>", line 4' in e["traceback"]
    assert error_of(api.code_drive, drive_req(code))["line"] == 4


def test_a_runtime_error_names_the_students_line_and_keeps_only_their_frames():
    code = "def helper(x):\n    return x / 0\n\n\ndef drive(t, obs):\n    print('before')\n    return helper(t)\n"
    e = json.loads(json.dumps(api.call_arrays("code_drive", json.dumps(drive_req(code)))["error"]))
    assert (e["type"], e["kind"], e["line"]) == ("UserCodeError", "runtime", 2)
    assert e["message"] == "drive: line 2: ZeroDivisionError: float division by zero"
    lines = e["traceback"].splitlines()
    assert lines[0] == "Traceback (most recent call last):" and lines[-1] == "ZeroDivisionError: float division by zero"
    assert [x for x in lines if x.startswith("  File")] == [
        '  File "<cell>", line 7, in drive',
        '  File "<cell>", line 2, in helper',
    ]
    assert "    return helper(t)" in lines and "    return x / 0" in lines
    assert e["stdout"] == "before\n"  # printed before it failed (the batch try's print is dropped)


def test_an_error_at_the_top_level_and_a_missing_or_wrong_entry():
    assert error_of(load_drive, "x = 1\ny = undefined\n")["line"] == 2
    e = error_of(load_drive, "def driv(t, obs):\n    return [0, 0, 0]\n")
    assert (e["kind"], e["line"], e["message"]) == ("syntax", None, "the code defines no function drive(t, obs)")
    e = error_of(load_fitness, "\ndef fitness():\n    return 1\n")
    assert (e["kind"], e["line"]) == ("syntax", 2) and "fitness must take 1 argument(s)" in e["message"]
    e = error_of(api.code_check, {"entry": "fitness", "code": "def drive(t, obs): pass\n"})
    assert (e["kind"], e["line"]) == ("syntax", None)


def test_code_check_compiles_only_and_reports_the_limits():
    code = "print('side effect')\nraise SystemExit\ndef fitness(trace):\n    return 1.0\n"
    out = api.code_check({"entry": "fitness", "code": code})  # nothing ran: no print, no exit
    assert out == dict(entry="fitness", chars=len(code), lines=4, line=3, linkable=True, maxChars=20000, maxLinkChars=4000)
    assert api.code_check({"entry": "fitness", "code": code + "#" * MAX_LINK_CODE_CHARS})["linkable"] is False
    info = api.code_check(None)
    assert info == api.describe()["code"] and info["maxLinkChars"] == MAX_LINK_CODE_CHARS
    for entry in ("drive", "fitness"):
        assert info["entries"][entry]["starter"] == starters.text(entry)
    assert [f["name"] for f in info["entries"]["fitness"]["fields"]] == list(TRACE_FIELDS)
    with pytest.raises(FieldError) as info:
        api.code_check({"entry": "fitness", "code": 7})
    assert info.value.field == "code" and "at most 20000 characters" in info.value.allowed


def test_printed_output_is_returned():
    code = (
        "import sys\n"
        "def drive(t, obs):\n"
        "    if obs.step[0] == 1:\n"
        "        print('hi', t)\n"
        "        print('oops', file=sys.stderr)\n"
        "    return [[0, 0, 0]]\n"
    )
    t = api.code_drive(drive_req(code))
    assert (t["stdout"], t["stderr"]) == (f"hi {1 / 60}\n", "oops\n")


# ---------------------------------------------------------------- fitness


def population(n=6, seed=3):
    from pysim.engine import genome

    lay = genome.layout(("network",))
    model = build_model(SHORT)
    return model, genome.decode(
        lay, genome.random_genomes(lay, n, np.random.default_rng(seed)), genome.defaults_from_params(model.params)
    )


def test_trace_builtin_reproduces_spec_9s_fitness_bit_for_bit():
    model, decoded = population()
    ref = evaluate(model, decoded)
    custom = CustomFitness("def fitness(trace):\n    return trace.builtin\n")
    got = custom(model, decoded)
    assert np.array_equal(got.per_goal, ref.per_goal) and np.array_equal(got.fitness, ref.fitness)
    assert custom.report()["vectorised"] is True


def test_trace_fields_agree_with_spec_9s_terms():
    model, decoded = population(2)
    checks = (
        "import numpy as np\n"
        "def fitness(trace):\n"
        "    d0 = trace.distance[..., 0]\n"
        "    fD = np.where(trace.reached, 1.0, np.maximum(0, 1 - trace.distance[..., 1:] / d0[..., None]))\n"
        "    assert np.allclose(fD, trace.f_D, rtol=0, atol=1e-12)\n"
        "    assert np.allclose((trace.f_D + trace.f_T).sum(-1), trace.builtin, rtol=1e-12)\n"
        "    assert trace.t.shape == trace.distance.shape == (8, trace.steps + 1)\n"
        "    assert trace.spring_forces.shape == (8, 41, 6) and trace.joint_angles.shape == (8, 41, 5)\n"
        "    return trace.builtin\n"
    )
    CustomFitness(checks)(model, decoded)


def test_vectorised_and_per_fish_fitness_give_the_same_numbers():
    model, decoded = population()
    per_fish = (
        "import math\n"
        "def fitness(trace):\n"
        "    (x0, y0), (x1, y1) = trace.head[0], trace.head[-1]\n"
        "    return math.hypot(x1 - x0, y1 - y0) / (trace.steps * trace.dt)\n"
    )
    vec, per = CustomFitness(starters.text("fitness")), CustomFitness(per_fish)
    a, b = vec(model, decoded), per(model, decoded)
    assert (vec.report()["vectorised"], per.report()["vectorised"]) == (True, False)
    np.testing.assert_allclose(a.per_goal, b.per_goal, rtol=1e-13)
    np.testing.assert_allclose(a.fitness, b.fitness, rtol=1e-12)
    assert a.per_goal.min() > 0.01  # m/s: random networks wriggle a little


def test_a_batch_as_long_as_a_trial_is_not_mistaken_for_the_time_axis():
    # 2 genomes x 4 goals = 8 fish with 7 steps: a per-fish `distance[-1]` gives 8 numbers
    model, decoded = population(2)
    model = build_model({"steps": 7})
    code = "def fitness(trace):\n    return trace.distance[-1]\n"  # per fish: the last distance
    c = CustomFitness(code)
    got = c(model, decoded)
    assert c.report()["vectorised"] is False
    ref = CustomFitness("def fitness(trace):\n    return trace.distance[..., -1]\n")
    assert np.array_equal(got.per_goal, ref(model, decoded).per_goal) and ref.report()["vectorised"] is True


def test_a_negative_fitness_is_clipped_to_0_with_a_note_and_nan_is_refused():
    model, decoded = population(2)
    c = CustomFitness("def fitness(trace):\n    return -trace.builtin\n")
    assert not c(model, decoded).fitness.any()
    assert c.report()["notes"][0].startswith("fitness clipped to 0: 8 negative value(s)")
    e = error_of(CustomFitness("def fitness(trace):\n    return float('nan')\n"), model, decoded)
    assert (e["kind"], e["line"]) == ("return", 1) and "expected a finite number >= 0 per goal" in e["message"]
    e = error_of(CustomFitness("def fitness(trace):\n    return [1, 2]\n"), model, decoded)
    assert e["kind"] == "return" and "an array of shape (2,) for fish 0" in e["message"]


def test_an_evolution_with_a_custom_fitness_is_marked_and_resumes_identically():
    cfg = {"population": 4, "iterations": 4, "seed": 2, "params": SHORT, "fitnessCode": starters.text("fitness")}
    assert api.evolution_check(cfg)["config"]["fitnessCode"] == starters.text("fitness")
    a = api.evolution_start(cfg)
    first = api.evolution_step(a)
    assert first["customFitness"] is True and first["codeOutput"]["vectorised"] is True
    assert set(first["codeOutput"]["seconds"]) == {"simulate", "trace", "fitness"}
    api.evolution_step(a)
    f = json.loads(json.dumps(api.evolution_checkpoint(a)))
    assert f["custom_fitness"] is True and f["config"]["fitness_code"] == starters.text("fitness")
    assert api.file_check({"file": f})["config"]["fitnessCode"] == starters.text("fitness")
    b = api.evolution_restore({"file": f})
    assert api.evolution_step(b)["best"] == api.evolution_step(a)["best"]
    plain = api.evolution_start({k: v for k, v in cfg.items() if k != "fitnessCode"})
    rec = api.evolution_step(plain)
    assert rec["customFitness"] is False and "codeOutput" not in rec
    assert "custom_fitness" not in api.evolution_checkpoint(plain)  # SPEC §9's runs write the same files
    for run in (a, b, plain):
        api.evolution_stop(run)


def test_a_syntax_error_in_the_fitness_code_is_refused_at_start_with_its_line():
    cfg = {"population": 2, "iterations": 1, "fitnessCode": "def fitness(trace):\n    return (\n"}
    err = json.loads(api.call("evolution_start", json.dumps(cfg)))["error"]
    assert (err["type"], err["field"], err["kind"], err["line"]) == ("UserCodeError", "config.fitnessCode", "syntax", 2)
    err = json.loads(api.call("evolution_check", json.dumps({**cfg, "fitnessCode": 3})))["error"]
    assert (err["type"], err["field"]) == ("FieldError", "config.fitnessCode")


def test_code_in_a_run_file_never_runs_before_a_step():
    code = "raise RuntimeError('ran')\ndef fitness(trace):\n    return 1.0\n"
    cfg = {"population": 2, "iterations": 2, "params": SHORT, "fitnessCode": code}
    a = api.evolution_start(cfg)  # nothing ran
    f = api.evolution_checkpoint(a)
    b = api.evolution_restore({"file": f})  # nothing ran
    err = json.loads(api.call("evolution_step", json.dumps(b)))["error"]
    assert (err["type"], err["field"], err["kind"], err["line"]) == ("UserCodeError", "config.fitnessCode", "runtime", 1)
    for run in (a, b):
        api.evolution_stop(run)


def test_a_run_file_whose_custom_fitness_mark_disagrees_is_refused():
    run = Run(RunConfig(population=2, iterations=1, model_params=SHORT, fitness_code="def fitness(trace):\n    return 1.0\n"))
    d = json.loads(json.dumps(files.run_to_dict(run)))
    files.validate_run(d)
    with pytest.raises(files.FileFormatError) as e:
        files.validate_run({**d, "custom_fitness": False})
    assert e.value.field == "custom_fitness"
    d2 = dict(d, config={k: v for k, v in d["config"].items() if k != "fitness_code"})
    with pytest.raises(files.FileFormatError):
        files.validate_run(d2)  # marked but no code
    del d2["custom_fitness"]
    files.validate_run(d2)  # a file from before the code cell


def test_code_bench_reports_the_slowdown():
    b = api.code_bench({"code": starters.text("fitness"), "population": 2, "steps": 20})
    assert b["population"] == 2 and b["vectorised"] is True
    assert b["slowdown"] == pytest.approx(b["customSeconds"] / b["builtinSeconds"])
    assert set(b["parts"]) == {"simulate", "trace", "fitness"}


def test_a_genome_evolved_with_a_students_fitness_is_marked_in_its_file():
    # genome_file with fitnessCode writes custom_fitness and the code; file_check gives the
    # code back (the page keeps such a genome out of the gallery); half a mark is refused
    from pysim import api
    from pysim.results import files
    from pysim.errors import FieldError

    code = "def fitness(trace):\n    return 1.0\n"
    from pysim.engine import genome

    lay = genome.layout(("network",))
    mid = [float(v) for v in (np.asarray(lay.lo) + np.asarray(lay.hi)) / 2]
    f = api.genome_file({"groups": ["network"], "genome": mid, "fitness": 3.0, "fitnessCode": code})
    assert f["custom_fitness"] is True and f["fitness_code"] == code
    assert api.file_check({"file": f})["fitnessCode"] == code
    plain = api.genome_file({"groups": ["network"], "genome": mid})
    assert "custom_fitness" not in plain and "fitnessCode" not in api.file_check({"file": plain})
    half = {k: v for k, v in f.items() if k != "fitness_code"}
    with pytest.raises(FieldError) as e:
        files.validate_genome(half)
    assert e.value.field == "custom_fitness"
    with pytest.raises(FieldError) as e:
        api.genome_file({"groups": ["network"], "genome": mid, "fitnessCode": 5})
    assert e.value.field == "fitnessCode"
