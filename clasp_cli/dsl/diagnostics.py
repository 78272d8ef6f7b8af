"""Diagnostics: what is wrong, where (file:line:column or a YAML key path), and what to do about it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Severity = Literal["error", "warning"]


@dataclass(frozen=True)
class Span:
    """A place in a source file; lines and columns count from 1. end_column is exclusive."""

    line: int
    column: int
    end_column: int | None = None


@dataclass
class Diagnostic:
    severity: Severity
    code: str
    message: str
    file: str = "<input>"
    span: Span | None = None
    path: str | None = None  # YAML key path, e.g. "steps[2].grasp[0]"
    hint: str | None = None
    source_line: str | None = field(default=None, repr=False)

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def location(self) -> str:
        where = self.file
        if self.span is not None:
            where += f":{self.span.line}:{self.span.column}"
        if self.path:
            where += f" ({self.path})"
        return where

    def render(self) -> str:
        """Compiler-style text: location, message, the offending line with a caret, the hint."""
        out = [f"{self.location()}: {self.severity}[{self.code}]: {self.message}"]
        if self.span is not None and self.source_line is not None:
            gutter = f"{self.span.line:>4} | "
            line = self.source_line.rstrip("\n")
            out.append(gutter + line)
            width = 1
            if self.span.end_column is not None and self.span.end_column > self.span.column:
                width = self.span.end_column - self.span.column
            width = max(1, min(width, len(line) - self.span.column + 1)) if line else 1
            out.append(" " * (len(gutter) - 2) + "| " + " " * (self.span.column - 1) + "^" * width)
        if self.hint:
            out.append(f"  hint: {self.hint}")
        return "\n".join(out)

    def to_dict(self) -> dict:
        return {
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "file": self.file,
            "line": self.span.line if self.span else None,
            "column": self.span.column if self.span else None,
            "end_column": self.span.end_column if self.span else None,
            "path": self.path,
            "hint": self.hint,
        }


class Source:
    """The text of one input, to attach the offending line to diagnostics."""

    def __init__(self, text: str, name: str = "<input>"):
        self.text = text
        self.name = name
        # "\n" only, as the parsers count lines: splitlines() also breaks at form feeds and U+2028, and a
        # caret then quoted the wrong line
        self._lines = [line.removesuffix("\r") for line in text.split("\n")]

    def line(self, number: int) -> str | None:
        return self._lines[number - 1] if 1 <= number <= len(self._lines) else None

    def diagnostic(
        self,
        severity: Severity,
        code: str,
        message: str,
        span: Span | None = None,
        path: str | None = None,
        hint: str | None = None,
    ) -> Diagnostic:
        return Diagnostic(
            severity=severity,
            code=code,
            message=message,
            file=self.name,
            span=span,
            path=path,
            hint=hint,
            source_line=self.line(span.line) if span else None,
        )


MAX_DIAGNOSTICS = 100  # a 1.99 MB plan once produced 17 MB of diagnostics; the first hundred say enough


def capped(diagnostics: list[Diagnostic], limit: int = MAX_DIAGNOSTICS) -> list[Diagnostic]:
    """The first `limit` diagnostics, and a note of how many more there were."""
    if len(diagnostics) <= limit:
        return diagnostics
    rest = diagnostics[limit:]
    errors = sum(d.is_error for d in rest)
    first = diagnostics[0]
    note = Diagnostic(
        "error" if errors else "warning",
        "more-problems",
        f"{len(rest)} more problems not shown ({errors} errors)",
        file=first.file,
        hint="fix the first ones and validate again",
    )
    return [*diagnostics[:limit], note]


class DslError(Exception):
    """Raised with one or more diagnostics when an input cannot be turned into a model."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = capped(diagnostics)
        super().__init__("\n".join(d.render() for d in self.diagnostics))


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    return any(d.is_error for d in diagnostics)
