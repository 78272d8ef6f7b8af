"""The text form of plans (.clasp): parsed by the Lark grammar in grammars/plan.lark, and written back.

Leading comment lines, before any statement, hold the plan's instruction (as in the example below);
other comments are ignored.

    # fold the towel in half from left to right
    garment towel
    grasp("top left", "bottom left")
    moveto("top right", "bottom right")
    release()
"""

from __future__ import annotations

import math
from functools import lru_cache

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken
from pydantic import ValidationError

from clasp_cli.dsl.diagnostics import DslError, Source, Span
from clasp_cli.dsl.models import (
    ARMS,
    AcrossArg,
    ArmArg,
    BetweenArg,
    KeypointArg,
    NumberArg,
    Plan,
    ReceptacleArg,
    Step,
)
from clasp_cli.paths import grammar_path

# Friendly names for the grammar's terminals in "expected ..." messages.
_TOKEN_NAMES = {
    "STRING": 'a quoted descriptor like "top left"', "NAME": "a name", "SIGNED_NUMBER": "a number",
    "LPAR": "'('", "RPAR": "')'", "COMMA": "','", "_NL": "a new line", "$END": "the end of the file",
    "BETWEEN": "between(...)", "ACROSS": "across(...)", "GARMENT": "garment",
}  # fmt: skip


_LARK_OPTIONS = {"parser": "lalr", "propagate_positions": True, "maybe_placeholders": False}


@lru_cache(maxsize=1)
def _parser() -> Lark:
    """The plan grammar's LALR parser, from the user cache: building it took 16 ms of every start, loading
    it takes 1 ms (issue 19). Keyed, as Lark's own cache is, on the grammar, the options and the versions
    of Lark and Python; written atomically to the user's cache folder (clasp_cli/cache.py), where Lark's
    `cache=True` would write in place to the shared temporary folder."""
    import io
    import sys

    import lark

    from clasp_cli.cache import cached, digest

    grammar = grammar_path().read_text()
    key = digest(grammar, repr(sorted(_LARK_OPTIONS.items())), lark.__version__, sys.version)

    def build() -> bytes:
        out = io.BytesIO()
        Lark(grammar, **_LARK_OPTIONS).save(out)
        return out.getvalue()

    return Lark.load(io.BytesIO(cached("plan-grammar", key, build)))


def _span(meta_or_token) -> Span:
    end = getattr(meta_or_token, "end_column", None)
    same_line = getattr(meta_or_token, "end_line", None) == getattr(meta_or_token, "line", None)
    return Span(meta_or_token.line, meta_or_token.column, end if same_line else None)


def _unquote(token: Token) -> str:
    return str(token)[1:-1]


class _ToModel(Transformer):
    """Lark tree -> list of statements (garment declarations and Steps), with source spans attached."""

    def descriptor(self, children):
        (token,) = children
        arg = _build(KeypointArg, token, name=_unquote(token))
        arg._span = _span(token)
        return arg

    def number(self, children):
        (token,) = children
        value = float(token)  # a float(): digits alone never overflow, they become inf
        if not math.isfinite(value):
            raise _Located(_span(token), "not-finite", f"{token} is not a finite number", "write e.g. 90")
        arg = NumberArg(value=value)
        arg._span = _span(token)
        return arg

    def symbol(self, children):
        (token,) = children
        name = str(token)
        arg = ArmArg(name=name) if name in ARMS else ReceptacleArg(name=name)
        arg._span = _span(token)
        return arg

    @v_args(meta=True)
    def between(self, meta, children):
        start, end, fraction = children
        value = float(fraction)
        if not math.isfinite(value) or not 0.0 <= value <= 1.0:
            raise _Located(
                _span(fraction),
                "between-fraction",
                f"between fraction {fraction} is outside [0, 1]",
                "the fraction is how far from the first keypoint to the second: 0 to 1",
            )
        arg = _build(BetweenArg, meta, start=_unquote(start), end=_unquote(end), fraction=value)
        arg._span = _span(meta)
        return arg

    @v_args(meta=True)
    def across(self, meta, children):
        point, start, end = children
        arg = _build(AcrossArg, meta, point=_unquote(point), start=_unquote(start), end=_unquote(end))
        arg._span = _span(meta)
        return arg

    @v_args(meta=True)
    def call(self, meta, children):
        name, *args = children
        step = Step(primitive=str(name), args=list(args))
        step._span = _span(meta)
        return step

    @v_args(meta=True)
    def garment_decl(self, meta, children):
        (token,) = children
        text = _unquote(token) if token.type == "STRING" else str(token)
        return ("garment", text, _span(meta))

    def start(self, children):
        return list(children)


class _Located(Exception):
    def __init__(self, span: Span, code: str, message: str, hint: str):
        self.span, self.code, self.message, self.hint = span, code, message, hint


def _build(model, where, **fields):
    """model(**fields), its validation error located at `where` (a token or a tree's meta): an empty
    descriptor "" or one with characters no text holds had no line or column."""
    try:
        return model(**fields)
    except ValidationError as exc:
        error = exc.errors()[0]
        field = ".".join(str(p) for p in error["loc"])
        raise _Located(
            _span(where), "schema", f"{field}: {error['msg']}" if field else error["msg"],
            'descriptors are keypoint names such as "top left"',
        ) from None  # fmt: skip


def _leading_instruction(text: str) -> str | None:
    lines: list[str] = []
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped:
            if lines:
                break
            continue
        if not stripped.startswith("#"):
            break
        lines.append(stripped.lstrip("#").strip())
    return " ".join(lines) or None


def _syntax_diagnostic(source: Source, exc: UnexpectedInput):
    span = Span(exc.line, exc.column) if getattr(exc, "line", -1) and exc.line > 0 else None
    hint: str | None
    if isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream
        char = source.text[pos] if pos is not None and pos < len(source.text) else ""
        message = f"unexpected character {char!r}"
        hint = 'descriptors are quoted ("top left"); steps look like grasp("top left")'
    elif isinstance(exc, UnexpectedEOF):
        message = "the plan ends in the middle of a step"
        hint = "close every call with ')'"
        last = len(source.text.splitlines())
        span = Span(last, len(source.line(last) or "") + 1) if last else None
    elif isinstance(exc, UnexpectedToken):
        found = "the end of the file" if exc.token.type == "$END" else repr(str(exc.token))
        expected = sorted({_TOKEN_NAMES.get(t, t) for t in exc.expected if not t.startswith("__")})
        message = f"unexpected {found}"
        hint = "expected " + " or ".join(expected) if expected else None
        if exc.token.type == "_NL":
            message = "unexpected end of line"
    else:  # pragma: no cover - lark raises only the three above
        message, hint = str(exc), None
    return source.diagnostic("error", "syntax", message, span, hint=hint)


def parse_plan_text(text: str, name: str = "<input>", garment: str | None = None) -> Plan:
    """Parse the text form into a Plan. `garment` is used when the text has no garment line."""
    source = Source(text, name)
    try:
        tree: Tree = _parser().parse(text if text.endswith("\n") else text + "\n")
        statements = _ToModel().transform(tree)
    except UnexpectedInput as exc:
        raise DslError([_syntax_diagnostic(source, exc)]) from None
    except RecursionError:
        raise DslError([source.diagnostic("error", "too-deep", "input is nested too deeply")]) from None
    except Exception as exc:  # lark wraps transformer errors in VisitError
        inner = getattr(exc, "orig_exc", exc)
        if isinstance(inner, _Located):
            raise DslError(
                [source.diagnostic("error", inner.code, inner.message, inner.span, hint=inner.hint)]
            ) from None
        if isinstance(inner, ValidationError):
            raise DslError([source.diagnostic("error", "schema", inner.errors()[0]["msg"])]) from None
        raise
    steps = [s for s in statements if isinstance(s, Step)]
    decls = [s for s in statements if isinstance(s, tuple)]
    if len(decls) > 1:
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "duplicate-garment",
                    "more than one garment line",
                    decls[1][2],
                    hint="a plan is for one garment",
                )
            ]
        )
    garment_name, garment_span = (decls[0][1], decls[0][2]) if decls else (garment, None)
    if garment_name is None:
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "missing-garment",
                    "the plan has no garment line",
                    Span(1, 1),
                    hint="add a line such as `garment towel` before the steps",
                )
            ]
        )
    for index, step in enumerate(steps):
        step._path = f"steps[{index}]"
    try:
        return Plan(garment=garment_name, instruction=_leading_instruction(text), steps=steps)
    except ValidationError as exc:
        from clasp_cli.garments.ontology import DESCRIPTORS, closest_garment

        guess = closest_garment(garment_name)
        hint = f'did you mean "{guess}"?' if guess else f"use one of: {', '.join(DESCRIPTORS)}"
        raise DslError(
            [
                source.diagnostic(
                    "error",
                    "unknown-garment",
                    exc.errors()[0]["msg"].removeprefix("Value error, "),
                    garment_span,
                    hint=hint,
                )
            ]
        ) from None


def _number_text(value: float) -> str:
    return str(int(value)) if value.is_integer() and abs(value) < 1e15 else repr(value)


class UnwritableName(ValueError):
    """A descriptor the plan language cannot quote (it has no escapes): both quote marks, or a line break."""


def _quote(name: str) -> str:
    if ('"' in name and "'" in name) or "\n" in name or "\r" in name:
        raise UnwritableName(
            f"the descriptor {name!r} cannot be written in the plan language (it holds both quote marks or "
            "a line break); keep the plan in YAML"
        )
    return f"'{name}'" if '"' in name else f'"{name}"'


def arg_text(arg) -> str:
    if isinstance(arg, KeypointArg):
        return _quote(arg.name)
    if isinstance(arg, BetweenArg):
        return f"between({_quote(arg.start)}, {_quote(arg.end)}, {_number_text(arg.fraction)})"
    if isinstance(arg, AcrossArg):
        return f"across({_quote(arg.point)}, {_quote(arg.start)}, {_quote(arg.end)})"
    if isinstance(arg, NumberArg):
        return _number_text(arg.value)
    return arg.name  # arm or receptacle: a bare name


def step_text(step: Step) -> str:
    return f"{step.primitive}({', '.join(arg_text(a) for a in step.args)})"


def plan_to_text(plan: Plan) -> str:
    lines = [f"# {plan.instruction}"] if plan.instruction else []
    lines.append(f"garment {plan.garment}")
    lines += [step_text(step) for step in plan.steps]
    return "\n".join(lines) + "\n"
