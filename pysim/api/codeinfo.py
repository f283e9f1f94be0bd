"""code_info: what the code cell needs to know before any code runs (describe's `code`):
the limits, the entry points with their starters, and the fields of obs and trace."""

from __future__ import annotations

from ..usercode import starters
from ..usercode.drive import OBS_FIELDS
from ..usercode.fitness import TRACE_FIELDS
from ..usercode.load import ENTRIES, MAX_CODE_CHARS, MAX_LINK_CODE_CHARS, MAX_OUTPUT_CHARS


def _fields(table: dict) -> list[dict]:
    return [dict(name=k, shape=shape, unit=unit, doc=doc) for k, (shape, unit, doc) in table.items()]


def code_info() -> dict:
    """The limits, the entry points with their starters and the fields of obs and trace
    (describe's `code`)."""
    fields = {"drive": _fields(OBS_FIELDS), "fitness": _fields(TRACE_FIELDS)}
    return dict(
        maxChars=MAX_CODE_CHARS,
        maxLinkChars=MAX_LINK_CODE_CHARS,
        maxOutputChars=MAX_OUTPUT_CHARS,
        entries={
            name: dict(signature=e["signature"], returns=e["returns"], starter=starters.text(name), fields=fields[name])
            for name, e in ENTRIES.items()
        },
    )
