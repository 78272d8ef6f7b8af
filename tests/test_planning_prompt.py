"""The LLM prompt (built from data) and reading replies (fences, prose, JSON)."""

from __future__ import annotations

import json

import pytest

from clasp_cli.dsl.diagnostics import DslError
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.planning.llm.planner import plan_json_schema
from clasp_cli.planning.llm.prompt import (
    PromptContext,
    PromptError,
    build_messages,
    choose_examples,
    primitive_line,
    repair_message,
)
from clasp_cli.planning.llm.reply import extract_plan_text, parse_reply

LIB = default_primitives()
TASKS = default_tasks()
PLAN = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'


def context(**kw) -> PromptContext:
    base = dict(
        garment="towel",
        descriptors=("top left", "top right"),
        receptacles=(),
        library=LIB,
        examples=choose_examples(TASKS.seen(), "fold", "towel", None),
    )
    return PromptContext(**{**base, **kw})


def test_primitive_lines_come_from_the_specs():
    for spec in LIB.specs.values():
        line = primitive_line(spec)
        assert spec.description in line and spec.example in line
    assert "one per held point" in primitive_line(LIB["moveto"])
    assert "needs both arms holding" in primitive_line(LIB["pull"])


def test_examples_are_seen_tasks_most_relevant_first():
    examples = choose_examples(TASKS.seen(), "hang", "trousers", 3)
    assert [t.task.id for t in examples][0] == "hang-trousers"
    assert all(t.task.split == "seen" for t in choose_examples(list(TASKS), None, "towel", None))


def test_an_unseen_example_is_refused():
    unseen = next(t for t in TASKS if t.task.split == "unseen")
    with pytest.raises(PromptError):
        build_messages("fold the towel", context(examples=[unseen]))


def test_messages_end_with_the_request_and_list_only_visible_descriptors():
    messages = build_messages("fold the towel", context(receptacles=("box",)))
    assert messages[0]["role"] == "system" and messages[-1]["role"] == "user"
    last = messages[-1]["content"]
    assert '"top left", "top right"' in last and '"center"' not in last and "Receptacles: box" in last
    assert [m["role"] for m in messages[1:-1]] == ["user", "assistant"] * (len(messages[1:-1]) // 2)


def test_repair_message_quotes_the_diagnostics():
    with pytest.raises(DslError) as info:
        parse_reply('Here:\ngarment towel\ngrasp("top left"\nrelease()', "towel", LIB)
    message = repair_message(info.value.diagnostics)
    assert "syntax" in message["content"] and "corrected plan" in message["content"]


@pytest.mark.parametrize(
    "reply",
    [
        PLAN,
        f"```clasp\n{PLAN}```",
        f"Sure, here it is:\n\n```\n{PLAN}```\nThis folds the towel.",
        "Plan:\n" + PLAN + "\nThat is all.",
        PLAN.replace("garment towel\n", ""),  # garment line left out: taken from the request
    ],
)
def test_reply_forms(reply):
    plan, _ = parse_reply(reply, "towel", LIB)
    assert [s.primitive for s in plan.steps] == ["grasp", "moveto", "release"]


def test_prose_only_reply_is_a_syntax_error():
    with pytest.raises(DslError) as info:
        parse_reply("I would fold it neatly.", "towel", LIB)
    assert info.value.diagnostics[0].code == "syntax"
    assert extract_plan_text("no plan here") == "no plan here\n"


def test_json_reply_and_schema():
    reply = json.dumps({"garment": "towel", "steps": [{"grasp": ["top left"]}, {"release": []}]})
    plan, _ = parse_reply(f"Here:\n```json\n{reply}\n```", "towel", LIB, form="json")
    assert plan.steps[0].args[0].name == "top left"
    with pytest.raises(DslError):
        parse_reply('{"answer": 42}', "towel", LIB, form="json")
    schema = json.dumps(plan_json_schema("towel", ("top left", "center"), LIB))
    assert '["top left", "center"]' in schema and '["towel"]' in schema and "left sleeve" not in schema
