"""docs/benchmarks.md is written by the bench scripts: `--write-docs` rewrites its own
section between markers and nothing else (pysim/tools/benchdoc.py; the browser's twin is
scripts/lib/benchdoc.mjs)."""

from __future__ import annotations

from pathlib import Path

from pysim.tools import benchdoc

ROOT = Path(__file__).resolve().parents[2]


def test_a_section_is_rewritten_in_place_and_the_rest_kept(tmp_path: Path) -> None:
    doc = tmp_path / "benchmarks.md"
    doc.write_text("# B\n\nprose\n<!-- bench:a:start -->\nold\n<!-- bench:a:end -->\nmore prose\n")
    benchdoc.write_section(doc, "a", "new figures")
    assert doc.read_text() == "# B\n\nprose\n<!-- bench:a:start -->\nnew figures\n<!-- bench:a:end -->\nmore prose\n"


def test_a_missing_section_is_appended(tmp_path: Path) -> None:
    doc = tmp_path / "benchmarks.md"
    doc.write_text("# B\n")
    benchdoc.write_section(doc, "b", "figures")
    assert doc.read_text() == "# B\n\n<!-- bench:b:start -->\nfigures\n<!-- bench:b:end -->\n"


def test_a_section_names_the_command_machine_and_load() -> None:
    text = benchdoc.section("python -m pysim bench", "batch 200: 1 fish-step/s", 0.5)
    first, second = text.splitlines()[:2]
    assert first.startswith("Measured by `python -m pysim bench` on ")
    assert " cores, " in first
    assert "load average 0.5 at the start" in second or second == "The machine's load is unknown here."
    assert text.endswith("```\nbatch 200: 1 fish-step/s\n```")


def test_the_doc_has_each_scripts_section() -> None:
    text = (ROOT / "docs" / "benchmarks.md").read_text(encoding="utf-8")
    for name in ("pysim", "pysim-floor", "browser"):
        assert text.count(f"<!-- bench:{name}:start -->") == 1 and text.count(f"<!-- bench:{name}:end -->") == 1
    assert benchdoc.doc_path() == ROOT / "docs" / "benchmarks.md"
