"""The catalogue's "fields" section (web/locales/*.json) has an entry for every field
pysim describes (describe(): engine parameters, drives, the evolution configuration),
in every language, none empty: the page's controls show these labels, and fall back to
pysim's English doc text only for a field the catalogue lacks."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from pysim.api.describe import describe

LOCALES = Path(__file__).resolve().parents[2] / "web" / "locales"
CATALOGUES = sorted(LOCALES.glob("*.json"))


def described() -> list[dict[str, object]]:
    d = describe()
    return [*d["params"], *d["drives"], *d["config"]]


def test_there_are_catalogues() -> None:
    assert {p.stem for p in CATALOGUES} >= {"en", "ja"}


@pytest.mark.parametrize("path", CATALOGUES, ids=lambda p: p.stem)
def test_every_described_field_has_a_label(path: Path) -> None:
    fields = json.loads(path.read_text(encoding="utf-8"))["fields"]
    missing = [f["name"] for f in described() if not str(fields.get(f["name"], {}).get("label", "")).strip()]
    assert missing == [], f"{path.name}: no fields.<name>.label for {missing}"


def test_english_labels_are_pysims_doc_text() -> None:
    """English is pysim's own text, word for word (specs select controls by it)."""
    fields = json.loads((LOCALES / "en.json").read_text(encoding="utf-8"))["fields"]
    wrong = {f["name"]: f["doc"] for f in described() if fields[f["name"]]["label"] != f["doc"]}
    assert wrong == {}, f"en.json's labels differ from describe()'s doc: {wrong}"


SYMBOLS = {"", "1", "kg", "m", "s", "N", "deg", "rad", "Hz"}


def is_word_unit(unit: str) -> bool:
    """ "steps", "per body", "on/off" (words), not "N*s/m" or "kg/m^3" (symbols)."""
    return not all(part in SYMBOLS for part in re.split(r"[*/^0-9]+", unit))


@pytest.mark.parametrize("path", CATALOGUES, ids=lambda p: p.stem)
def test_word_units_have_their_words(path: Path) -> None:
    """Units that are words are said in the page's language (fields.units)."""
    units = json.loads(path.read_text(encoding="utf-8"))["fields"]["units"]
    words = {str(f["unit"]) for f in described() if is_word_unit(str(f["unit"]))}
    assert "steps" in words
    assert sorted(w for w in words if not str(units.get(w, "")).strip()) == []
