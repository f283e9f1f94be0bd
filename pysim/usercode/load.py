"""A student's Python (the page's code cell, `--drive FILE`, `--fitness FILE`) compiled
into its entry point, with what it printed and its errors in the student's own lines.

    fn = load_drive(code)        # drive(t, obs) -> z: see pysim/usercode/drive.py
    fn = load_fitness(code)      # fitness(trace) -> float: see pysim/usercode/fitness.py
    fn.call(args)                # the student's function, stdout/stderr captured
    fn.output.take()             # (stdout, stderr) printed since the last take

Every failure is a pysim.errors.UserCodeError (a FieldError on field "code") with the
kind ("syntax", "runtime", "return"), the 1-based line in the student's code and the
traceback trimmed to the student's frames. KeyboardInterrupt (Ctrl-C in the CLI, the
page's interrupt buffer in Pyodide) is never caught: a runaway loop stops the caller.
The code runs with `__name__ == "__cell__"`, so a file's `if __name__ == "__main__":`
block is not run. The code is not sandboxed: it is the user's own, run on their machine.
"""

from __future__ import annotations

import builtins
import contextlib
import inspect
import io
import linecache
import traceback
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import FieldError, UserCodeError

CELL = "<cell>"  # the file name of code that came as a string (the page's cell)
# Limits (describe's `code`): what pysim accepts at all, what a share link carries
# (compressed in the link, but this counts characters of the code itself), and how much
# printed text one call returns (the rest is cut, with a note).
MAX_CODE_CHARS = 20_000
MAX_LINK_CODE_CHARS = 4_000
MAX_OUTPUT_CHARS = 20_000

ENTRIES: dict[str, dict[str, Any]] = {
    "drive": dict(
        signature="drive(t, obs)",
        args=2,
        returns="z: 3 numbers in [-1, 1], one per spring pair (or an array (batch, 3) for a batch of obs)",
    ),
    "fitness": dict(
        signature="fitness(trace)",
        args=1,
        returns="one finite number >= 0 per goal (or an array (batch,) for a batch of traces)",
    ),
}


class _Capped(io.StringIO):
    """A StringIO that keeps the first MAX_OUTPUT_CHARS characters."""

    def __init__(self):
        super().__init__()
        self.dropped = 0

    def write(self, s: str) -> int:
        room = MAX_OUTPUT_CHARS - self.tell()
        if room < len(s):
            self.dropped += len(s) - max(room, 0)
            s = s[: max(room, 0)]
        super().write(s)
        return len(s)


class Output:
    """What the student's code printed, collected across calls until `take`."""

    def __init__(self):
        self._out, self._err = _Capped(), _Capped()

    @contextlib.contextmanager
    def capture(self):
        with contextlib.redirect_stdout(self._out), contextlib.redirect_stderr(self._err):
            yield

    def add(self, out: str, err: str) -> None:
        self._out.write(out)
        self._err.write(err)

    def take(self) -> tuple[str, str]:
        """(stdout, stderr) since the last take; a cut is said at the end."""
        texts = []
        for buf in (self._out, self._err):
            text = buf.getvalue()
            if buf.dropped:
                text += f"\n[{buf.dropped} more characters not shown: the limit is {MAX_OUTPUT_CHARS}]\n"
            texts.append(text)
        self._out, self._err = _Capped(), _Capped()
        return texts[0], texts[1]


def check_text(code: object, field: str = "code") -> str:
    """`code` is a string of at most MAX_CODE_CHARS characters (else FieldError)."""
    if not isinstance(code, str) or len(code) > MAX_CODE_CHARS:
        got = f"{len(code)} characters" if isinstance(code, str) else code
        raise FieldError(field, f"Python source text of at most {MAX_CODE_CHARS} characters", got)
    return code


def compile_code(code: str, filename: str = CELL, field: str = "code"):
    """Compile only (nothing runs): the code object, or a UserCodeError kind "syntax"."""
    check_text(code, field)
    _remember(code, filename)
    try:
        return compile(code, filename, "exec", dont_inherit=True)
    except (SyntaxError, ValueError) as e:  # ValueError: a NUL character in the source
        line = getattr(e, "lineno", None)
        where = f"line {line}: " if line else ""
        text = "".join(traceback.format_exception_only(type(e), e))
        msg = getattr(e, "msg", str(e))
        raise UserCodeError(
            "Python that compiles",
            kind="syntax",
            line=line,
            message=f"{where}{type(e).__name__}: {msg}",
            traceback=text,
            field=field,
        ) from None


def _remember(code: str, filename: str) -> None:
    """Let tracebacks show the student's lines (mtime None: linecache keeps the entry)."""
    linecache.cache[filename] = (len(code), None, code.splitlines(True), filename)


@dataclass
class UserFunction:
    """A student's entry point: `call` runs it with stdout and stderr captured and turns
    an exception into a UserCodeError kind "runtime" at the student's line."""

    entry: str
    fn: object
    filename: str
    output: Output
    field: str = "code"

    @property
    def line(self) -> int:
        """The line of the function's `def` (where a wrong return is reported)."""
        return int(getattr(getattr(self.fn, "__code__", None), "co_firstlineno", 1))

    def call(self, *args, output: Output | None = None):
        with (output or self.output).capture():
            try:
                return self.fn(*args)  # type: ignore[operator]
            except (Exception, SystemExit) as e:  # noqa: BLE001 - the student's error, reported
                raise self.runtime_error(e) from None

    def runtime_error(self, e: BaseException) -> UserCodeError:
        frames = [f for f in traceback.extract_tb(e.__traceback__) if f.filename == self.filename]
        line = frames[-1].lineno if frames else None
        text = (
            "Traceback (most recent call last):\n"
            + "".join(traceback.format_list(frames))
            + "".join(traceback.format_exception_only(type(e), e))
        )
        out, err = self.output.take()
        return UserCodeError(
            f"{ENTRIES[self.entry]['signature']} that runs without an exception",
            kind="runtime",
            line=line,
            message=f"{self.entry}: line {line}: {type(e).__name__}: {e}",
            traceback=text,
            field=self.field,
            stdout=out,
            stderr=err,
        )

    def return_error(self, expected: str, got: object, what: str) -> UserCodeError:
        """A refused return value: `what` says what came ("NaN at t = 0.5 s")."""
        out, err = self.output.take()
        return UserCodeError(
            expected,
            got,
            kind="return",
            line=self.line,
            message=f"{self.entry} (line {self.line}) returned {what}; expected {expected}",
            field=self.field,
            stdout=out,
            stderr=err,
        )


def load(code: str, entry: str, filename: str = CELL, field: str = "code") -> UserFunction:
    """Compile and run the code's top level, then find its entry point `entry`
    ("drive" or "fitness"): a function taking ENTRIES[entry]["args"] arguments."""
    spec = ENTRIES[entry]
    compiled = compile_code(code, filename, field)
    namespace: dict = {"__name__": "__cell__", "__builtins__": builtins}
    output = Output()
    top = UserFunction(entry, None, filename, output, field)
    with output.capture():
        try:
            exec(compiled, namespace)
        except (Exception, SystemExit) as e:  # noqa: BLE001 - the student's error, reported
            raise top.runtime_error(e) from None
    fn = namespace.get(entry)
    allowed = f"Python that defines {spec['signature']}"
    if not callable(fn):
        out, err = output.take()
        raise UserCodeError(
            allowed,
            kind="syntax",
            line=None,
            message=f"the code defines no function {spec['signature']}",
            field=field,
            stdout=out,
            stderr=err,
        )
    try:
        inspect.signature(fn).bind(*range(int(spec["args"])))
    except TypeError:
        line = getattr(getattr(fn, "__code__", None), "co_firstlineno", None)
        raise UserCodeError(
            allowed,
            kind="syntax",
            line=line,
            message=f"line {line}: {entry} must take {spec['args']} argument(s): {spec['signature']}",
            field=field,
        ) from None
    except ValueError:  # a callable without a signature (a builtin): let the call decide
        pass
    return UserFunction(entry, fn, filename, output, field)


def load_drive(code: str, filename: str = CELL, field: str = "code") -> UserFunction:
    return load(code, "drive", filename, field)


def load_fitness(code: str, filename: str = CELL, field: str = "code") -> UserFunction:
    return load(code, "fitness", filename, field)


class Fields:
    """Named, read-only fields: `obs.goal_angle`, `trace["f_D"]`, `print(obs)`.

    `index` names the field that integer indexing and np.asarray read (the observation's
    network inputs: obs[0] is cos θ1); None refuses them.
    """

    __slots__ = ("_d", "_index")

    def __init__(self, d: dict, index: str | None = None):
        object.__setattr__(self, "_d", d)
        object.__setattr__(self, "_index", index)

    def __getattr__(self, name: str):
        try:
            return self._d[name]
        except KeyError:
            raise AttributeError(f"no field {name!r}; the fields are: {', '.join(self._d)}") from None

    def __setattr__(self, name, value):
        raise AttributeError("the fields are read-only")

    def __getitem__(self, key):
        if isinstance(key, str):
            return self.__getattr__(key)
        if self._index is None:
            raise TypeError(f"index by field name, e.g. [{next(iter(self._d))!r}]; the fields are: {', '.join(self._d)}")
        return self._d[self._index][..., key]

    def __len__(self) -> int:
        if self._index is None:
            return len(self._d)
        return int(np.shape(self._d[self._index])[-1])

    def __array__(self, dtype=None, copy=None):
        if self._index is None:
            raise TypeError("a trace is not one array: read its fields")
        return np.asarray(self._d[self._index], dtype=dtype)

    def __dir__(self):
        return list(self._d)

    def keys(self):
        return self._d.keys()

    def __repr__(self) -> str:
        parts = []
        for k, v in self._d.items():
            shape = np.shape(v)
            parts.append(f"{k}={float(v):.4g}" if shape == () and np.isreal(v) else f"{k}: {shape}")
        return "Fields(" + ", ".join(parts) + ")"
