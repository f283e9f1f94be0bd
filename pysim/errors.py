"""The one error vocabulary for bad input: FieldError names the field, what is allowed
and what came. Every check of a user's input (CLI arguments, files, share links, worker
requests, parameters) raises it, so the page can show `.field`, `.allowed` and `.got`
instead of parsing a message, and the CLI prints `str(e)` on one line and exits 2.
"""

from __future__ import annotations

import math
from typing import Any

_MISSING = object()
_GOT_CHARS = 60  # a hostile input's repr is cut: messages stay one readable line


def short_repr(value: object) -> str:
    """repr(value), cut to a readable length; safe for any value (huge ints included,
    whose repr raises ValueError past 4300 digits)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"an integer of {value.bit_length()} bits"
    try:
        text = repr(value)
    except Exception:  # a value whose repr fails is still reported
        text = f"<{type(value).__name__}>"
    return text if len(text) <= _GOT_CHARS else text[: _GOT_CHARS - 1] + "…"


class FieldError(ValueError):
    """A value the user gave is not allowed.

    field   where it sits, dotted: "config.population", "genome[12]", "--k"
    allowed what would have been accepted, in words: "an integer in [2, 1000]"
    got     the value given (omitted when the field was missing)
    """

    def __init__(self, field: str, allowed: str, got: object = _MISSING, *, message: str | None = None) -> None:
        self.field = field
        self.allowed = allowed
        self.got = None if got is _MISSING else got
        self.has_got = got is not _MISSING
        if message is None:
            shown = short_repr(got) if self.has_got else "missing"
            message = f"{field}: {shown} is not allowed; allowed: {allowed}"
        super().__init__(message)

    def to_json(self) -> dict[str, Any]:
        """Plain data for the worker protocol: {field, allowed, got, message}."""
        return {
            "field": self.field,
            "allowed": self.allowed,
            "got": short_repr(self.got) if self.has_got else None,
            "message": str(self),
        }


def check_number(value: object, field: str, lo: float, hi: float, *, unit: str = "", integer: bool = False) -> float | int:
    """`value` as a float (an int when `integer`) if it is a finite number in [lo, hi];
    else FieldError. Booleans and strings are refused: JSON and the page send numbers."""
    kind = "an integer" if integer else "a number"
    allowed = f"{kind} in [{lo:g}, {hi:g}]" + (f" {unit}" if unit else "")
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if ok and isinstance(value, int):
        ok = abs(value) < 2**1000  # float() of a longer int overflows; no range needs one
    if ok and isinstance(value, float):
        ok = math.isfinite(value) and (not integer or value.is_integer())
    # past `ok`, value is an int or a float: mypy cannot follow that through the flag
    if not ok or not lo <= value <= hi:  # type: ignore[operator]
        raise FieldError(field, allowed, value)
    return int(value) if integer else float(value)  # type: ignore[arg-type, call-overload]


CODE_KINDS = ("syntax", "runtime", "return")


class UserCodeError(FieldError):
    """A student's Python (the code cell, `--drive FILE`, `--fitness FILE`) failed.

    kind       "syntax" (it does not compile, or lacks its entry point), "runtime" (it
               raised), "return" (it returned what is not allowed: wrong shape, NaN)
    line       1-based line in the student's code, or None when unknown
    traceback  the traceback trimmed to the student's own frames ("" for a syntax error
               without one), ready to print
    stdout, stderr  what the code printed before it failed
    """

    def __init__(
        self,
        allowed: str,
        got: object = _MISSING,
        *,
        kind: str,
        line: int | None,
        message: str,
        traceback: str = "",
        field: str = "code",
        stdout: str = "",
        stderr: str = "",
    ) -> None:
        assert kind in CODE_KINDS, kind
        super().__init__(field, allowed, got, message=message)
        self.kind = kind
        self.line = line
        self.traceback = traceback
        self.stdout = stdout
        self.stderr = stderr

    def to_json(self) -> dict[str, Any]:
        """FieldError.to_json() plus {line, kind, traceback, stdout, stderr}."""
        return {
            **super().to_json(),
            "line": self.line,
            "kind": self.kind,
            "traceback": self.traceback,
            "stdout": self.stdout,
            "stderr": self.stderr,
        }

    def renamed(self, field: str) -> UserCodeError:
        """The same error under another field (e.g. "config.fitnessCode")."""
        got = self.got if self.has_got else _MISSING
        e = UserCodeError(
            self.allowed,
            got,
            kind=self.kind,
            line=self.line,
            message=str(self),
            traceback=self.traceback,
            field=field,
            stdout=self.stdout,
            stderr=self.stderr,
        )
        return e
