"""Safe YAML loading that remembers where every value came from.

Only yaml.SafeLoader is ever used: tags such as !!python/object are rejected, never constructed. The
node tree gives each key path a line and column, so schema errors point at the line that holds them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from clasp_cli.dsl.diagnostics import Diagnostic, DslError, Source, Span

MAX_BYTES = 2_000_000  # plans and task files are hand-written; anything bigger is not one
MAX_NODES = 50_000  # after alias expansion: stops "billion laughs" documents; a task file has a few hundred

KeyPath = tuple[str | int, ...]
M = TypeVar("M", bound=BaseModel)


def format_path(path: KeyPath) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "<document>"


class YamlDocument:
    """Parsed YAML data plus a map from key paths to source spans."""

    def __init__(self, data: Any, spans: dict[KeyPath, Span], source: Source):
        self.data = data
        self.spans = spans
        self.source = source

    def span(self, path: KeyPath) -> Span | None:
        """The span of `path`, or of its closest recorded ancestor."""
        for cut in range(len(path), -1, -1):
            span = self.spans.get(tuple(path[:cut]))
            if span is not None:
                return span
        return None

    def diagnostic(
        self, code: str, message: str, path: KeyPath, hint: str | None = None, severity: str = "error"
    ) -> Diagnostic:
        return self.source.diagnostic(severity, code, message, self.span(path), format_path(path), hint)  # type: ignore[arg-type]


def _span_of(node: yaml.Node) -> Span:
    start, end = node.start_mark, node.end_mark
    line, column = _line_column(start)
    end_line, end_column = _line_column(end)
    return Span(line, column, end_column if end_line == line else None)


def _line_column(mark) -> tuple[int, int]:
    """1-based line and column of a mark, counting lines at "\n" only, as Source and the plan parser do
    (PyYAML also breaks lines at U+2028, U+2029 and NEL, and a caret then quoted the wrong line)."""
    text = mark.buffer
    if not isinstance(text, str) or mark.index > len(text):
        return mark.line + 1, mark.column + 1
    before = text[: mark.index]
    return before.count("\n") + 1, mark.index - (before.rfind("\n") + 1) + 1


def _record_spans(root: yaml.Node) -> dict[KeyPath, Span]:
    spans: dict[KeyPath, Span] = {}
    budget = [MAX_NODES]
    stack: list[tuple[yaml.Node, KeyPath]] = [(root, ())]
    while stack:  # iterative: deep nesting must not blow Python's stack here
        node, path = stack.pop()
        budget[0] -= 1
        if budget[0] < 0:
            raise _TooLarge()
        spans.setdefault(path, _span_of(node))
        if isinstance(node, yaml.MappingNode):
            seen: set[str] = set()
            for key, value in node.value:
                name = key.value if isinstance(key, yaml.ScalarNode) else str(key.start_mark.line)
                if isinstance(key, yaml.ScalarNode) and name != "<<":
                    if name in seen:  # YAML would keep the last silently: a second `threshold:` wins
                        raise _DuplicateKey(name, path, _span_of(key))
                    seen.add(name)
                spans.setdefault(path + (name,), _span_of(value))
                stack.append((value, path + (name,)))
        elif isinstance(node, yaml.SequenceNode):
            for index, item in enumerate(node.value):
                stack.append((item, path + (index,)))
    return spans


class _TooLarge(Exception):
    pass


class _CountingLoader(yaml.SafeLoader):
    """SafeLoader that stops composing past MAX_NODES nodes: a 1.99 MB file took 57.6 s and 641 MB when
    the budget was checked only after two full parses."""

    def __init__(self, stream: str):
        super().__init__(stream)
        self._nodes = 0

    def compose_node(self, parent, index):
        self._nodes += 1
        if self._nodes > MAX_NODES:
            raise _TooLarge()
        return super().compose_node(parent, index)

    def construct_object(self, node, deep=False):
        # A core tag with a value it cannot hold (`!!bool maybe`, `!!int x`) made SafeConstructor raise
        # KeyError or ValueError from inside, with no place; give it the node's.
        try:
            return super().construct_object(node, deep)
        except yaml.YAMLError:
            raise
        except (KeyError, ValueError, TypeError, OverflowError, IndexError, AttributeError):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"{node.tag.rsplit(':', 1)[-1]} value {str(node.value)[:40]!r} is not valid",
                node.start_mark,
            ) from None


class _DuplicateKey(Exception):
    def __init__(self, name: str, path: KeyPath, span: Span):
        self.name, self.path, self.span = name, path, span


def parse_yaml(text: str, name: str = "<input>") -> YamlDocument:
    """Parse one YAML document safely; raises DslError with a located diagnostic on any failure."""
    source = Source(text, name)
    if len(text) > MAX_BYTES:
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "too-large",
                    f"file is larger than {MAX_BYTES} bytes",
                    hint="plans and task files are small hand-written documents",
                )
            ]
        )
    try:
        # one parse: compose (counting nodes), check the expanded tree's size, then construct from it
        loader = _CountingLoader(text)
        try:
            root = loader.get_single_node()
            spans = _record_spans(root) if root is not None else {}
            data = loader.construct_document(root) if root is not None else None
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        span = Span(*_line_column(mark)) if mark else None
        problem = exc.problem or exc.context or "invalid YAML"
        hint = (
            "YAML tags such as !!python/... are not allowed; write plain values"
            if "tag" in problem
            else "check indentation, quotes and the ':' after each key"
        )
        raise DslError(
            [source.diagnostic("error", "yaml-syntax", f"YAML syntax error: {problem}", span, hint=hint)]
        ) from None
    except yaml.reader.ReaderError as exc:  # a character YAML forbids (NUL, form feed, ESC, ...)
        before = text[: exc.position]
        span = Span(before.count("\n") + 1, exc.position - (before.rfind("\n") + 1) + 1)
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "yaml-syntax",
                    f"YAML does not allow the character {ascii(chr(exc.character))} here",
                    span,
                    hint="remove it; YAML files are printable text",
                )
            ]
        ) from None
    except yaml.YAMLError as exc:
        raise DslError([source.diagnostic("error", "yaml-syntax", f"YAML error: {exc}")]) from None
    except RecursionError:
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "too-deep",
                    "YAML nesting is too deep",
                    hint="plans and task files are a few levels deep",
                )
            ]
        ) from None
    except _DuplicateKey as exc:
        where = f" in {format_path(exc.path)}" if exc.path else ""
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "duplicate-key",
                    f"key {exc.name!r} appears twice{where}",
                    exc.span,
                    hint="YAML would silently keep the last one; remove one of them",
                )
            ]
        ) from None
    except _TooLarge:
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "too-large",
                    f"YAML document expands to more than {MAX_NODES} nodes",
                    hint="remove anchors/aliases that multiply content",
                )
            ]
        ) from None
    return YamlDocument(data, spans, source)


def validation_diagnostics(
    doc: YamlDocument, error: ValidationError, prefix: KeyPath = ()
) -> list[Diagnostic]:
    """pydantic errors as located diagnostics."""
    out = []
    for err in error.errors():
        loc = prefix + tuple(p for p in err["loc"] if isinstance(p, (str, int)))
        message = err["msg"]
        if err["type"] == "extra_forbidden":
            message = f"unknown key {loc[-1]!r}"
        elif err["type"] == "missing":
            message = f"missing required key {loc[-1]!r}"
        out.append(doc.diagnostic("schema", message, loc, hint=_schema_hint(err)))
    return out


def _schema_hint(err: ErrorDetails) -> str | None:
    if err["type"] == "extra_forbidden":
        return "check the spelling; `clasp schema` prints every allowed key"
    if err["type"] == "missing":
        return "add the key; `clasp schema` shows what it takes"
    if err["type"].startswith("literal_error"):
        return "use one of the listed values"
    return None


def read_source(path: str | Path) -> Source:
    """Read a file as UTF-8 text; unreadable or binary files become diagnostics, not tracebacks."""
    path = Path(path)
    name = str(path)
    from clasp_cli.io_utils import UnreadableInput, read_bounded

    try:
        raw = read_bounded(path, MAX_BYTES)
    except UnreadableInput as exc:
        code = "too-large" if "larger than" in str(exc) else "io"
        message = f"file is larger than {MAX_BYTES} bytes" if code == "too-large" else str(exc)
        raise DslError([Diagnostic("error", code, message, file=name)]) from None
    except OSError as exc:
        raise DslError([Diagnostic("error", "io", f"cannot read file: {exc.strerror}", file=name)]) from None
    if b"\x00" in raw:
        raise DslError(
            [
                Diagnostic(
                    "error",
                    "binary",
                    "file is binary, not text",
                    file=name,
                    hint="plans are .clasp or .yaml text files",
                )
            ]
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DslError(
            [
                Diagnostic(
                    "error",
                    "encoding",
                    f"file is not UTF-8 text (byte {exc.start})",
                    file=name,
                    hint="save the file as UTF-8",
                )
            ]
        ) from None
    return Source(text, name)


def load_yaml_model(path: str | Path, model: type[M]) -> M:
    """Load a YAML file into a pydantic model, with located diagnostics on failure."""
    source = read_source(path)
    doc = parse_yaml(source.text, source.name)
    try:
        return model.model_validate(doc.data)
    except ValidationError as exc:
        raise DslError(validation_diagnostics(doc, exc)) from None
