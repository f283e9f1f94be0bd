"""The one error vocabulary for bad input: FieldError names the field, what is allowed
and what came. Every check of a user's input (CLI arguments, files, share links, worker
requests, parameters) raises it, so the page can show `.field`, `.allowed` and `.got`
instead of parsing a message, and the CLI prints `str(e)` on one line and exits 2.
`field_text` renders one (the page's fieldText, web/src/fields/error.ts, in the same
words); ranges are checked by pysim.spec.Spec.check.
"""

from __future__ import annotations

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


def field_text(field: str, allowed: str, got: str | None) -> str:
    """The one line for a refused value: "config.population = 1: allowed an integer in
    [lo, hi]", or "field is missing; allowed ..." (`got`: the value shown, None if missing)."""
    return f"{field} is missing; allowed {allowed}" if got is None else f"{field} = {got}: allowed {allowed}"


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
            message = field_text(field, allowed, short_repr(got) if self.has_got else None)
        super().__init__(message)

    def to_json(self) -> dict[str, Any]:
        """Plain data for the worker protocol: {field, allowed, got, message}."""
        return {
            "field": self.field,
            "allowed": self.allowed,
            "got": short_repr(self.got) if self.has_got else None,
            "message": str(self),
        }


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
