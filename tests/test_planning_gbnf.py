"""The GBNF grammar converted from grammars/plan.lark, checked by reading it back into a parser.

llama.cpp is not available here, so the test interprets the GBNF itself: a small translator turns GBNF
rules into an (Earley) Lark grammar, which must accept every seen example plan and reject plans that
name keypoints, primitives or garments outside the request.
"""

from __future__ import annotations

import re

import pytest
from lark import Lark
from lark.exceptions import LarkError

from clasp_cli.dsl.plan_text import plan_to_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.paths import grammar_path
from clasp_cli.planning.llm.gbnf import lark_to_gbnf, plan_gbnf

_TOKEN = re.compile(r'\s*("(?:[^"\\]|\\.)*"|\[(?:[^\]\\]|\\.)*\]|[()|*+?]|[a-z0-9-]+)')


def _unescape(body: str) -> str:
    return re.sub(
        r"\\(x[0-9a-fA-F]{2}|u[0-9a-fA-F]{4}|.)",
        lambda m: (
            chr(int(m.group(1)[1:], 16))
            if m.group(1)[0] in "xu" and len(m.group(1)) > 1
            else {"n": "\n", "r": "\r", "t": "\t"}.get(m.group(1), m.group(1))
        ),
        body,
    )


def gbnf_to_lark(gbnf: str) -> str:
    """Each GBNF rule as a Lark rule; literals as strings, character classes as one-char regexps."""
    rules = []
    for line in gbnf.strip().splitlines():
        name, _, body = line.partition(" ::= ")
        out = []
        for token in _TOKEN.findall(body):
            if token.startswith('"'):
                text = _unescape(token[1:-1])
                if not text:
                    continue  # the empty string: an empty alternative
                out.append(
                    '"'
                    + text.replace("\\", "\\\\")
                    .replace('"', '\\"')
                    .replace("\n", "\\n")
                    .replace("\t", "\\t")
                    .replace("\r", "\\r")
                    + '"'
                )
            elif token.startswith("["):
                out.append("/" + token.replace("/", "\\/") + "/")
            elif token in "()|*+?":
                out.append(token)
            else:
                out.append(token.replace("-", "_"))
        rules.append(f"{name.replace('-', '_')}: {' '.join(out)}")
    return "\n".join(rules)


def recogniser(gbnf: str) -> Lark:
    return Lark(gbnf_to_lark(gbnf), start="root", parser="earley", lexer="dynamic")


def accepts(parser: Lark, text: str) -> bool:
    try:
        parser.parse(text)
    except LarkError:
        return False
    return True


def body(plan) -> str:
    return plan_to_text(plan.model_copy(update={"instruction": None}))


def test_generic_conversion_accepts_every_example_plan():
    parser = recogniser(lark_to_gbnf(grammar_path().read_text()))
    for loaded in default_tasks():
        assert accepts(parser, body(loaded.example)), loaded.task.id
        assert accepts(parser, plan_to_text(loaded.example))  # with the instruction comment too
    assert not accepts(parser, 'grasp("top left"\n')
    assert not accepts(parser, "grasp(top left)\n")


@pytest.mark.parametrize("task_id", [t.task.id for t in default_tasks().seen()])
def test_request_grammar_accepts_its_garments_plans_only(task_id):
    loaded = default_tasks()[task_id]
    garment = loaded.task.garment
    primitives = tuple(default_primitives().names())
    parser = recogniser(plan_gbnf(garment, DESCRIPTORS[garment], primitives))
    text = body(loaded.example)
    assert accepts(parser, text)
    other = next(g for g in DESCRIPTORS if g != garment)
    assert not accepts(parser, text.replace(f"garment {garment}", f"garment {other}"))
    assert not accepts(parser, text.replace("release()", "explode()"))


def test_request_grammar_excludes_hidden_descriptors():
    primitives = tuple(default_primitives().names())
    visible = tuple(d for d in DESCRIPTORS["towel"] if d != "bottom left")
    parser = recogniser(plan_gbnf("towel", visible, primitives))
    good = 'garment towel\ngrasp("top left", "left middle")\nmoveto(between("top left", "top right", 0.5))\n'
    assert accepts(parser, good)
    assert not accepts(parser, 'garment towel\ngrasp("bottom left")\n')
    assert not accepts(parser, 'garment towel\ngrasp("elbow")\n')


def test_no_left_recursion_for_llama_cpp():
    # llama.cpp matches top-down and rejects left-recursive rules.
    for line in plan_gbnf("towel", DESCRIPTORS["towel"], ("grasp",)).splitlines():
        name, _, rule = line.partition(" ::= ")
        for alternative in rule.split(" | "):
            assert alternative.split()[0].strip("()") != name, line
