"""GBNF (llama.cpp's grammar format) converted from the plan language's Lark grammar.

The conversion is generic: Lark compiles grammars/plan.lark into BNF rules and terminals, and each
terminal's regular expression is translated from Python's own regex parse tree into GBNF character
classes and groups. Ignored terminals become an optional `ws` between the symbols of a rule (only the
ones that are pure whitespace: a constrained model gains nothing from writing comments).

`plan_gbnf` then narrows the open terminals to what this request allows: the quoted descriptors that were
detected as visible, the primitive names, arms, receptacles and the garment. So a grammar-constrained
model cannot even spell a keypoint that is hidden.
"""

from __future__ import annotations

import re
from functools import lru_cache

from lark import Lark
from lark.grammar import NonTerminal, Terminal
from lark.lexer import PatternRE, PatternStr

from clasp_cli.paths import grammar_path

try:  # Python 3.11+: the regex parser lives in re._parser
    from re import _constants as sre_constants  # type: ignore[attr-defined]
    from re import _parser as sre_parse  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - older Pythons
    import sre_constants  # type: ignore[no-redef]
    import sre_parse  # type: ignore[no-redef]


class GbnfError(ValueError):
    """A construct of the grammar that GBNF cannot express."""


def _rule_name(name: str) -> str:
    # GBNF names: letters, digits and dashes. Lark's generated names start with '_' or '__'.
    return (
        "r-" + re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
        if name.startswith("_")
        else (re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-"))
    )


def _terminal_name(name: str) -> str:
    return "t-" + re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def _char(code: int, in_class: bool) -> str:
    ch = chr(code)
    special = '\\"' + ("[]^-" if in_class else "")
    if ch in special:
        return "\\" + ch
    if ch == "\n":
        return "\\n"
    if ch == "\r":
        return "\\r"
    if ch == "\t":
        return "\\t"
    if 32 <= code < 127:
        return ch
    return f"\\x{code:02x}" if code < 256 else f"\\u{code:04x}"


_CATEGORIES = {
    "CATEGORY_DIGIT": "0-9",
    "CATEGORY_SPACE": " \\t\\n\\r\\x0b\\x0c",
    "CATEGORY_WORD": "a-zA-Z0-9_",
}


def _class_items(items) -> tuple[bool, str]:
    negate, parts = False, []
    for op, av in items:
        name = str(op)
        if name == "NEGATE":
            negate = True
        elif name == "LITERAL":
            parts.append(_char(av, True))
        elif name == "RANGE":
            parts.append(f"{_char(av[0], True)}-{_char(av[1], True)}")
        elif name == "CATEGORY" and str(av) in _CATEGORIES:
            parts.append(_CATEGORIES[str(av)])
        else:
            raise GbnfError(f"unsupported character class item {name} {av}")
    return negate, "".join(parts)


def _regex(parsed) -> str:
    """GBNF for a parsed regex (sequence of (opcode, argument))."""
    out: list[str] = []
    for op, av in parsed:
        name = str(op)
        if name == "LITERAL":
            out.append(f'"{_char(av, False)}"')
        elif name == "NOT_LITERAL":
            out.append(f"[^{_char(av, True)}]")
        elif name == "ANY":
            out.append("[^\\n]")
        elif name == "IN":
            negate, body = _class_items(av)
            out.append(f"[{'^' if negate else ''}{body}]")
        elif name == "BRANCH":
            _, branches = av
            out.append("(" + " | ".join(_regex(b) or '""' for b in branches) + ")")
        elif name == "SUBPATTERN":
            out.append("(" + (_regex(av[-1]) or '""') + ")")
        elif name in ("MAX_REPEAT", "MIN_REPEAT"):
            low, high, item = av
            body = _regex(item)
            atom = body if _is_atom(body) else f"({body})"
            out.append(_repeat(atom, low, high))
        elif name == "AT":
            continue  # anchors: a terminal always matches whole
        elif name == "CATEGORY" and str(av) in _CATEGORIES:
            out.append(f"[{_CATEGORIES[str(av)]}]")
        else:
            raise GbnfError(f"unsupported regex construct {name}")
    return " ".join(out)


def _is_atom(text: str) -> bool:
    return bool(re.fullmatch(r'"(?:[^"\\]|\\.)*"|\[(?:[^\]\\]|\\.)*\]|\((?:.*)\)', text)) and not (
        text.startswith("(") and _top_level_split(text[1:-1])
    )


def _top_level_split(text: str) -> bool:
    """Whether a parenthesised body has top-level spaces (then it is not a single atom)."""
    depth, in_str, in_class, escape = 0, False, False, False
    for ch in text:
        if escape:
            escape = False
            continue
        if ch == "\\":
            escape = True
        elif in_str:
            in_str = ch != '"'
        elif in_class:
            in_class = ch != "]"
        elif ch == '"':
            in_str = True
        elif ch == "[":
            in_class = True
        elif ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth < 0:
                return True
    return False


def _repeat(atom: str, low: int, high: int) -> str:
    unbounded = high == sre_constants.MAXREPEAT
    if (low, unbounded) == (0, True):
        return f"{atom}*"
    if (low, unbounded) == (1, True):
        return f"{atom}+"
    if (low, high) == (0, 1):
        return f"{atom}?"
    head = " ".join([atom] * low)
    if unbounded:
        return f"{head} {atom}*".strip()
    tail = ""
    for _ in range(high - low):  # x{0,n} as nested optionals: (x (x)?)?
        tail = f"({atom} {tail})?" if tail else f"{atom}?"
    return f"{head} {tail}".strip()


def _terminal_body(pattern) -> str:
    if isinstance(pattern, PatternStr):
        return '"' + "".join(_char(ord(c), False) for c in pattern.value) + '"'
    if isinstance(pattern, PatternRE):
        if pattern.flags:
            raise GbnfError(f"regex flags {pattern.flags} are not supported")
        return _regex(sre_parse.parse(pattern.value))
    raise GbnfError(f"unsupported terminal pattern {pattern!r}")


def lark_to_gbnf(grammar_text: str, start: str = "start", overrides: dict[str, str] | None = None) -> str:
    """GBNF text for a Lark grammar; `overrides` maps terminal names to GBNF bodies that replace them."""
    overrides = overrides or {}
    parser = Lark(grammar_text, parser="lalr", start=start, keep_all_tokens=True)
    terminals = {t.name: t for t in parser.terminals}
    whitespace = []
    for name in parser.ignore_tokens:
        pattern = terminals[name].pattern
        if (
            isinstance(pattern, PatternRE)
            and re.fullmatch(pattern.value, " ")
            and not re.match(pattern.value, "#")
        ):
            whitespace.append(_terminal_name(name))
    ws = f"({' | '.join(whitespace)})*" if whitespace else '""'

    rules: dict[str, list[list[str]]] = {}
    used_terminals: set[str] = set()
    for rule in parser.rules:
        symbols = []
        for symbol in rule.expansion:
            if isinstance(symbol, Terminal):
                symbols.append(_terminal_name(symbol.name))
                used_terminals.add(symbol.name)
            elif isinstance(symbol, NonTerminal):
                symbols.append(_rule_name(symbol.name))
        rules.setdefault(_rule_name(rule.origin.name), []).append(symbols)

    lines = [f"root ::= ws {_rule_name(start)} ws"]
    for name, alternatives in rules.items():
        lines.append(f"{name} ::= {_rule_body(name, alternatives)}")
    for name in sorted(used_terminals | {t for t in parser.ignore_tokens if _terminal_name(t) in whitespace}):
        body = overrides.get(name) or _terminal_body(terminals[name].pattern)
        lines.append(f"{_terminal_name(name)} ::= {body}")
    lines.append(f"ws ::= {ws}")
    return "\n".join(lines) + "\n"


def _rule_body(name: str, alternatives: list[list[str]]) -> str:
    """A rule's GBNF body, with immediate left recursion (Lark's expansion of x*) turned into repetition.

    llama.cpp matches grammars top-down and rejects left recursion, so R ::= A | R B becomes R ::= A (B)*.
    """

    def seq(symbols: list[str]) -> str:
        return " ws ".join(symbols) if symbols else '""'

    base = [alt for alt in alternatives if not alt or alt[0] != name]
    tails = [alt[1:] for alt in alternatives if alt and alt[0] == name]
    if not tails:
        return " | ".join(seq(alt) for alt in alternatives)
    if not base:
        raise GbnfError(f"rule {name} only recurses into itself")
    head = " | ".join(seq(alt) for alt in base)
    tail = " | ".join(seq(alt) for alt in tails)
    return f"({head}) (ws ({tail}))*"


def _quoted_alternatives(words) -> str:
    return " | ".join('"' + "".join(_char(ord(c), False) for c in w) + '"' for w in words)


@lru_cache(maxsize=1)
def _plan_grammar_text() -> str:
    return grammar_path().read_text()


def plan_gbnf(
    garment: str,
    descriptors: tuple[str, ...],
    primitives: tuple[str, ...],
    receptacles: tuple[str, ...] = ("hanger", "box"),
) -> str:
    """The plan grammar for one request: only these descriptors, primitives, receptacles and garment."""
    names = tuple(dict.fromkeys((*primitives, "left", "right", *receptacles, garment)))
    overrides = {
        "STRING": _quoted_alternatives(f'"{d}"' for d in descriptors),
        "NAME": _quoted_alternatives(names),
        # One statement per line; no blank or comment lines needed inside a constrained plan.
        "_NL": '"\\n"',
    }
    return lark_to_gbnf(_plan_grammar_text(), overrides=overrides)
