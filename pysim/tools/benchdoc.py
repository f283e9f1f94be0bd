"""docs/benchmarks.md is written by the bench scripts, never by hand: each owns one section
between `<!-- bench:NAME:start -->` and `<!-- bench:NAME:end -->` and rewrites only that
one (`python -m pysim bench --write-docs` owns "pysim"; scripts/lib/benchdoc.mjs does the
same for the browser's). A section names the machine and its load; no date, no commit."""

from __future__ import annotations

import os
import platform
import re
from pathlib import Path

from ..errors import FieldError


def machine() -> str:
    """The machine in words, e.g. "2 cores, AMD EPYC, Debian GNU/Linux 12 (bookworm), Linux 6.1",
    from /proc/cpuinfo and /etc/os-release where they exist."""
    model = platform.processor() or "unknown CPU"
    try:
        m = re.search(r"^model name\s*:\s*(.+)$", Path("/proc/cpuinfo").read_text(), re.M)
        model = m.group(1).strip() if m else model
    except OSError:
        pass
    system = f"{platform.system()} {platform.release()}"
    try:
        m = re.search(r'^PRETTY_NAME="?([^"\n]+)"?$', Path("/etc/os-release").read_text(), re.M)
        system = f"{m.group(1)}, {system}" if m else system
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {model}, {system}"


def load() -> float | None:
    """The 1-minute load average now (None where the OS has none, as in Pyodide)."""
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return None


def load_note(before: float | None, after: float | None) -> str:
    """One sentence on the machine's load during the run."""
    if before is None or after is None:
        return "The machine's load is unknown here."
    cores = os.cpu_count() or 1
    busy = (
        "other work was running, so these figures are slower and more spread than an idle machine's"
        if max(before, after) > 0.5 * cores
        else "the machine was otherwise about idle"
    )
    return f"1-minute load average {before:.1f} at the start and {after:.1f} at the end, on {cores} cores: {busy}."


def doc_path() -> Path:
    """docs/benchmarks.md of the checkout that holds this pysim (a FieldError without one)."""
    path = Path(__file__).resolve().parents[2] / "docs" / "benchmarks.md"
    if not path.parent.is_dir():
        raise FieldError("--write-docs", "a checkout of the repository, with docs/ beside pysim/", str(path.parent))
    return path


def section(command: str, report: str, before: float | None) -> str:
    """A section's Markdown: the command, the machine and its load, then the report as printed."""
    return "\n".join(
        [
            f"Measured by `{command}` on {machine()}; Python {platform.python_version()}.",
            load_note(before, load()),
            "",
            "```",
            report.strip(),
            "```",
        ]
    )


def write_section(path: Path, name: str, body: str) -> Path:
    """Replace section `name` of the Markdown file at `path` with `body`, or append it."""
    start, end = f"<!-- bench:{name}:start -->", f"<!-- bench:{name}:end -->"
    text = path.read_text(encoding="utf-8") if path.exists() else "# Benchmarks\n"
    block = f"{start}\n{body.strip()}\n{end}"
    i, j = text.find(start), text.find(end)
    text = text[:i] + block + text[j + len(end) :] if i >= 0 and j > i else f"{text.rstrip()}\n\n{block}\n"
    path.write_text(text, encoding="utf-8")
    return path
