"""The LLM planner against a local OpenAI-compatible server: prompts, constraints, repair, errors, secrets."""

from __future__ import annotations

import json
import re

import pytest
from llm_fakes import GOOD, FakeLLM, Slow, Status, Trickle, clear_llm_environment, last_user, planner

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.dsl.plan_text import plan_to_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.planning import PlanningError, make_planner
from clasp_cli.planning.embedded.planner import EmbeddedPlanner
from clasp_cli.planning.llm.prompt import REASONING_REQUEST

SECRET = "sk-test-secret-0123456789"


@pytest.fixture(autouse=True)
def _no_ambient_key(monkeypatch):
    clear_llm_environment(monkeypatch)


def oracle(request: dict) -> str:
    """A 'model' that answers every instruction correctly (the embedded planner's plan), chattily."""
    prompt = [m["content"] for m in request["body"]["messages"] if m["content"].startswith("Garment:")][-1]
    instruction = re.search(r"^Instruction: (.*)$", prompt, re.M).group(1)
    garment = re.search(r"^Garment: (.*)$", prompt, re.M).group(1)
    plan = EmbeddedPlanner().plan(instruction, garment).plan
    body = plan_to_text(plan.model_copy(update={"instruction": None}))
    return f"Sure! Here is the plan:\n```clasp\n{body}```\nIt folds the garment as asked."


def keypoints_with_hidden(hidden: str) -> KeypointSet:
    pts = {
        "top left": (40, 40), "top right": (180, 40), "bottom left": (40, 180), "bottom right": (180, 180),
        "top middle": (110, 40), "bottom middle": (110, 180), "left middle": (40, 110),
        "right middle": (180, 110), "center": (110, 110),
    }  # fmt: skip
    return KeypointSet(
        garment="towel",
        keypoints={n: Keypoint(u=u, v=v, visible=n != hidden) for n, (u, v) in pts.items()},
    )


def test_valid_reply_in_prose_and_fence_is_accepted_and_prompt_is_built_from_data():
    reply = f"Here you go:\n```\n{GOOD}```\nDone."
    with FakeLLM([reply]) as fake:
        result = planner(fake).plan("fold the towel", keypoints=keypoints_with_hidden("center"))
    assert plan_to_text(result.plan).endswith(GOOD)
    assert result.task_id == "fold-towel" and result.family == "fold"
    body = fake.requests[0]["body"]
    assert body["model"] == "fake-model" and "grammar" not in body and "response_format" not in body
    system = body["messages"][0]["content"]
    for spec in default_primitives().specs.values():  # every primitive's description, from primitives/
        assert spec.description in system and spec.example in system
    user = last_user(fake.requests[0])
    assert '"top left"' in user and "Instruction: fold the towel" in user
    assert '"center"' not in user  # hidden: not offered to the model


def test_few_shot_examples_come_from_seen_tasks_only():
    with FakeLLM([GOOD]) as fake:
        planner(fake).plan("fold the towel")
    messages = fake.requests[0]["body"]["messages"]
    shown = [m["content"] for m in messages[1:-1] if m["role"] == "user"]
    library = default_tasks()
    seen = {t.task.instructions[0] for t in library.seen()}
    assert shown and all(re.search(r"^Instruction: (.*)$", s, re.M).group(1) in seen for s in shown)
    everything = json.dumps(messages)
    for loaded in library:
        if loaded.task.split == "unseen":
            example = plan_to_text(loaded.example).split("\n", 2)[2]  # the steps, without comment/garment
            if example not in {plan_to_text(s.example).split("\n", 2)[2] for s in library.seen()}:
                assert example not in everything, loaded.task.id


def test_broken_plan_is_repaired_with_the_diagnostics():
    broken = GOOD.replace('"top left"', '"top leftt"')
    with FakeLLM([broken, GOOD]) as fake:
        result = planner(fake).plan("fold the towel in half")
    assert [a.kind for a in result.record.attempts] == ["plan", "repair"]
    repair = fake.requests[1]["body"]["messages"]
    assert repair[-2] == {"role": "assistant", "content": broken}
    assert "unknown-descriptor" in repair[-1]["content"] and "top leftt" in repair[-1]["content"]
    assert result.record.attempts[0].diagnostics and not result.record.attempts[1].diagnostics


def test_garbage_then_valid():
    with FakeLLM(["I am not sure what you mean.", GOOD]) as fake:
        result = planner(fake).plan("fold the towel")
    assert len(fake.requests) == 2
    assert "syntax" in fake.requests[1]["body"]["messages"][-1]["content"]
    assert result.plan.steps[0].primitive == "grasp"


def test_plan_that_never_validates_is_refused_after_max_repairs():
    wrong = 'garment towel\nmoveto("top right")\n'
    with FakeLLM([wrong]) as fake:
        with pytest.raises(PlanningError) as info:
            planner(fake, max_repairs=1).plan("fold the towel")
    assert len(fake.requests) == 2
    assert info.value.diagnostics and all(d.is_error for d in info.value.diagnostics)
    assert "nothing-held" in {d.code for d in info.value.diagnostics}
    assert info.value.record is not None and not info.value.record.ok


def test_hidden_keypoint_in_reply_is_rejected_against_the_keypoints():
    uses_center = 'garment towel\ngrasp("center")\nmoveto("top right")\nrelease()'
    with FakeLLM([uses_center, GOOD]) as fake:
        planner(fake).plan("fold the towel", keypoints=keypoints_with_hidden("center"))
    assert "not-visible" in fake.requests[1]["body"]["messages"][-1]["content"]


def test_slow_server_times_out_with_a_clear_error():
    with FakeLLM([Slow(3.0, GOOD)]) as fake:
        with pytest.raises(PlanningError) as info:
            planner(fake, timeout_s=0.3, retries=1).plan("fold the towel")
    assert "timed out" in info.value.message and "2 tries" in info.value.message
    http = info.value.record.attempts[0].http
    assert [h["status"] for h in http] == [None, None]


def test_a_trickling_server_is_cut_off_at_the_timeout_not_at_the_first_byte():
    import time

    with FakeLLM([Trickle(0.2, GOOD)]) as fake:  # every read is quick; the whole body takes a minute
        started = time.perf_counter()
        with pytest.raises(PlanningError) as info:
            planner(fake, timeout_s=0.5, retries=0).plan("fold the towel")
    assert time.perf_counter() - started < 3.0
    assert "timed out after 0.5 s" in info.value.message


def test_the_whole_planning_stops_at_its_time_budget_whatever_the_retries():
    import time

    with FakeLLM([Slow(2.0, GOOD)]) as fake:
        started = time.perf_counter()
        with pytest.raises(PlanningError) as info:
            planner(fake, timeout_s=1.0, retries=10, budget_s=2.5).plan("fold the towel")
    assert time.perf_counter() - started < 4.0, "10 retries of 1 s would take 11 s"
    assert "time budget of 2.5 s is spent" in info.value.message


def test_server_error_is_retried_with_backoff():
    waits: list[float] = []
    with FakeLLM([Status(500, "overloaded"), Status(503), GOOD]) as fake:
        result = planner(fake, retries=2, backoff_s=0.25, sleep=waits.append).plan("fold the towel")
    assert waits == [0.25, 0.5]
    assert [h["status"] for h in result.record.attempts[0].http] == [500, 503, 200]


def test_client_error_is_not_retried():
    with FakeLLM([Status(404, "model 'nope' not found")]) as fake:
        with pytest.raises(PlanningError) as info:
            planner(fake, model="nope").plan("fold the towel")
    assert len(fake.requests) == 1
    assert "404" in info.value.message and "not found" in info.value.message
    assert "nope" in info.value.hint


def test_api_key_is_sent_as_bearer_and_never_recorded(monkeypatch, capsys):
    monkeypatch.setenv("CLASP_LLM_API_KEY", SECRET)
    with FakeLLM([Status(401, f"bad key {SECRET}"), GOOD]) as fake:
        llm = planner(fake)
        with pytest.raises(PlanningError) as info:
            llm.plan("fold the towel")
        result = llm.plan("fold the towel")
    assert fake.requests[0]["headers"]["authorization"] == f"Bearer {SECRET}"
    assert "CLASP_LLM_API_KEY" in info.value.hint
    leaked = [
        repr(llm),
        info.value.message,
        str(info.value.hint),
        json.dumps(info.value.record.to_dict()),
        json.dumps(result.record.to_dict()),
        capsys.readouterr().out,
    ]
    assert all(SECRET not in text for text in leaked)
    assert result.record.settings["authenticated"] is True


def test_openai_api_key_is_the_fallback_and_no_key_sends_no_header(monkeypatch):
    with FakeLLM([GOOD]) as fake:
        planner(fake).plan("fold the towel")
        monkeypatch.setenv("OPENAI_API_KEY", "sk-fallback")
        planner(fake).plan("fold the towel")
    assert "authorization" not in fake.requests[0]["headers"]
    assert fake.requests[1]["headers"]["authorization"] == "Bearer sk-fallback"


def test_grammar_constraint_is_sent_narrowed_to_visible_descriptors():
    with FakeLLM([GOOD], dialect="llamacpp") as fake:
        planner(fake, constrain="grammar").plan("fold the towel", keypoints=keypoints_with_hidden("center"))
    grammar = fake.requests[0]["body"]["grammar"]
    assert "root ::=" in grammar and '"\\"top left\\""' in grammar
    assert '"\\"center\\""' not in grammar
    assert "response_format" not in fake.requests[0]["body"]


def test_json_constraint_sends_a_schema_and_reads_a_json_reply():
    reply = json.dumps(
        {"garment": "towel", "steps": [{"grasp": ["top left", "bottom left"]},
                                       {"moveto": ["top right", "bottom right"]}, {"release": []}]}
    )  # fmt: skip
    with FakeLLM([f"```json\n{reply}\n```"]) as fake:
        result = planner(fake, constrain="json").plan("fold the towel")
    body = fake.requests[0]["body"]
    assert body["response_format"]["type"] == "json_schema"
    schema = json.dumps(body["response_format"]["json_schema"]["schema"])
    assert '"top left"' in schema and '"left sleeve"' not in schema  # narrowed to the towel
    assert [s.primitive for s in result.plan.steps] == ["grasp", "moveto", "release"]
    assert body["messages"][2]["content"].startswith("{")  # the examples are shown as JSON too


def test_reasoning_turn_comes_first_and_is_kept():
    thought = "The left edge must go onto the right edge, with two arms."
    with FakeLLM([thought, GOOD], dialect="llamacpp") as fake:
        result = planner(fake, reasoning=True, constrain="grammar").plan("fold the towel")
    first, second = (r["body"] for r in fake.requests)
    assert REASONING_REQUEST in first["messages"][-1]["content"] and "grammar" not in first
    assert {"role": "assistant", "content": thought} in second["messages"] and "grammar" in second
    assert result.record.reasoning == thought
    assert [a.kind for a in result.record.attempts] == ["reasoning", "plan"]


def test_model_refusal_is_an_error():
    with FakeLLM(["CANNOT: there is no iron"]) as fake:
        with pytest.raises(PlanningError, match="declined"):
            planner(fake).plan("iron the shirt")
    assert len(fake.requests) == 1


def test_no_model_is_a_clear_error():
    with FakeLLM([GOOD]) as fake:
        with pytest.raises(PlanningError, match="no model"):
            make_planner("llm", url=fake.url).plan("fold the towel")
    assert fake.requests == []


def test_every_task_phrasing_plans_through_the_protocol():
    """Seen, unseen and unseen-requirement tasks: valid, checked plans and the right task file."""
    library = default_tasks()
    with FakeLLM([oracle]) as fake:
        llm = planner(fake)
        for loaded in library:
            for instruction in loaded.task.instructions:
                result = llm.plan(instruction)
                assert not [d for d in result.diagnostics if d.is_error]
                assert result.task_id == loaded.task.id, instruction
    assert len(fake.requests) == sum(len(t.task.instructions) for t in library)


def test_replanning_tells_the_model_what_was_done_and_what_it_sees_now():
    import numpy as np

    from clasp_cli.observation import Observation
    from clasp_cli.planning.base import ReplanRequest
    from clasp_cli.sim.camera import Camera

    kps = keypoints_with_hidden("center")
    observation = Observation(np.full((224, 224), 1.2), kps, {}, Camera())
    history = [
        {
            "steps": 'grasp("top left", "top right"); stretch(); lay()',
            "measure": {"coverage": 0.71, "progress": 0.12},
            "decision": {"action": "replan", "why": "estimated coverage 0.71: plan the next cycle"},
        }
    ]
    request = ReplanRequest("flatten the towel", "towel", "flatten", observation, history=history)
    reply = 'garment towel\ngrasp("top left", "top right")\nstretch()\nlay()\n'
    with FakeLLM([reply]) as fake:
        result = planner(fake).replan(request)
    assert [s.primitive for s in result.plan.steps] == ["grasp", "stretch", "lay"]
    user = last_user(fake.requests[0])
    assert "Cycles done so far: 1" in user and "estimated coverage 0.71, change +0.12" in user
    assert '"top left" at (40, 40)' in user and '"center" at' not in user  # hidden ones are not offered
    assert "Plan only the remaining steps" in user


def test_a_flood_reply_is_refused_unparsed_and_the_repair_asks_for_the_plan_only():
    flood = "garment towel\n" + 'grasp("top left")\nrelease()\n' * 20_000
    with FakeLLM([flood, GOOD]) as fake:
        result = planner(fake).plan("fold the towel")
    assert len(fake.requests) == 2
    assert "a plan is at most 32000" in fake.requests[1]["body"]["messages"][-1]["content"]
    assert result.plan.steps[0].primitive == "grasp"


def test_a_plan_of_too_many_steps_is_an_error_at_the_first_step_past_the_limit():
    from clasp_cli.dsl.checker import MAX_PLAN_STEPS, check_plan
    from clasp_cli.dsl.plan_text import parse_plan_text

    text = "garment towel\n" + 'grasp("top left")\nrelease()\n' * (MAX_PLAN_STEPS // 2 + 1)
    diags = check_plan(parse_plan_text(text, "long.clasp"))
    [error] = [d for d in diags if d.code == "too-many-steps"]
    assert error.is_error and error.span.line == MAX_PLAN_STEPS + 2, "the first step past the limit"


MALFORMED = [
    (b'{"choices": "x"}', "not an OpenAI chat completion"),
    (b'{"choices": [{"message": {"content": "gar', "not JSON"),  # truncated
]


@pytest.mark.parametrize("body, says", MALFORMED)
def test_a_malformed_server_reply_is_a_planning_error_not_a_crash(body, says):
    import threading
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self):  # noqa: N802
            self.rfile.read(int(self.headers.get("content-length", 0)))
            self.send_response(200)
            self.send_header("content-type", "application/json")
            self.send_header("content-length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args):
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        llm = make_planner("llm", url=f"http://127.0.0.1:{server.server_port}/v1", model="m", retries=0)
        with pytest.raises(PlanningError) as info:
            llm.plan("fold the towel")
        assert says in info.value.message
    finally:
        server.shutdown()
