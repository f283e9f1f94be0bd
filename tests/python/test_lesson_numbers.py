"""The teacher's guide's numbers are what pysim measures now: web/src/features/teacher/measured.json
and the lessons of docs/teaching.md equal a fresh run of scripts/lesson_numbers.py (rerun it
after a change to the engine, the gallery or the lesson texts), and every number a lesson's
text names, in each language, is one the script measures."""

from __future__ import annotations

import json
import re

import pytest

import lesson_numbers as ln


@pytest.fixture(scope="module")
def measured() -> dict:
    return ln.measure()


def test_the_json_is_what_pysim_measures_now(measured: dict) -> None:
    stored = json.loads(ln.JSON_PATH.read_text(encoding="utf-8"))
    assert stored == measured, "stale: run python scripts/lesson_numbers.py"


def test_the_docs_lessons_are_generated_from_the_catalogue_and_the_numbers(measured: dict) -> None:
    doc = ln.DOC.read_text(encoding="utf-8")
    assert doc.count(ln.START) == 1 and doc.count(ln.END) == 1
    assert doc == ln.with_lessons(doc, ln.lessons_md(measured)), "stale: run python scripts/lesson_numbers.py"
    # the URL flags table (tests/e2e/url-state.unit.spec.ts) is still there, untouched by the script
    assert "<!-- url-flags:start" in doc and "<!-- url-flags:end -->" in doc


def _texts(d: object) -> list[str]:
    if isinstance(d, dict):
        return [t for v in d.values() for t in _texts(v)]
    return [d] if isinstance(d, str) else []


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_every_number_a_lesson_names_is_measured(lang: str) -> None:
    cat = json.loads((ln.ROOT / "web" / "locales" / f"{lang}.json").read_text(encoding="utf-8"))["teacher"]["lessons"]
    values = json.loads(ln.JSON_PATH.read_text(encoding="utf-8"))["values"]
    named = {m for t in _texts(cat) for m in re.findall(r"\{\{(\w+)\}\}", t)}
    assert named and named <= set(values), sorted(named - set(values))
    lessons = json.loads(ln.LESSONS_PATH.read_text(encoding="utf-8"))
    assert [x["id"] for x in lessons] == list(cat)


def test_the_catalogues_name_the_same_numbers_in_each_text() -> None:
    en, ja = (
        json.loads((ln.ROOT / "web" / "locales" / f"{t}.json").read_text(encoding="utf-8"))["teacher"] for t in ("en", "ja")
    )

    def flat(d: dict, p: str = "") -> dict[str, str]:
        out: dict[str, str] = {}
        for k, v in d.items():
            out.update(flat(v, f"{p}{k}.") if isinstance(v, dict) else {p + k: v})
        return out

    fe, fj = flat(en), flat(ja)
    assert fe.keys() == fj.keys()
    for k, text in fe.items():
        assert sorted(re.findall(r"\{\{\w+\}\}", text)) == sorted(re.findall(r"\{\{\w+\}\}", fj[k])), k
