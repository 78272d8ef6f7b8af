"""Each LLM server gets its constraint in its own fields, and the record says what was applied.

The fake servers (llm_fakes.FakeLLM with a dialect) answer the GETs that identify the real ones
and refuse (400) a chat request that carries another server's constraint fields, so a constraint sent in
the wrong form fails here instead of being ignored in silence as the real servers would.
"""

from __future__ import annotations

import json

import openai
import pytest
from llm_fakes import GOOD, FakeLLM, Status, clear_llm_environment, planner

from clasp_cli.planning import PlanningError
from clasp_cli.planning.llm.planner import retry_after_s
from clasp_cli.planning.llm.servers import ServerInfo, build_constraint, detect_server, root_of, version_tuple

GOOD_JSON = json.dumps(
    {"garment": "towel", "steps": [{"grasp": ["top left", "bottom left"]},
                                   {"moveto": ["top right", "bottom right"]}, {"release": []}]}
)  # fmt: skip


@pytest.fixture(autouse=True)
def _no_ambient_settings(monkeypatch):
    clear_llm_environment(monkeypatch)


def plan_body(fake: FakeLLM) -> dict:
    return fake.requests[-1]["body"]


@pytest.mark.parametrize(
    ("dialect", "version", "constrain", "field_path"),
    [
        ("llamacpp", None, "grammar", ("grammar",)),
        ("llamacpp", None, "json", ("json_schema",)),
        ("vllm", "0.11.0", "grammar", ("structured_outputs", "grammar")),
        ("vllm", "0.11.0", "json", ("structured_outputs", "json")),
        ("vllm", "0.9.2", "grammar", ("guided_grammar",)),
        ("vllm", "0.9.2", "json", ("guided_json",)),
        ("ollama", None, "json", ("response_format", "json_schema", "schema")),
        ("openai", None, "json", ("response_format", "json_schema", "schema")),
    ],
)
def test_auto_detects_the_server_and_sends_the_constraint_in_its_fields(
    dialect, version, constrain, field_path
):
    reply = GOOD if constrain == "grammar" else GOOD_JSON
    with FakeLLM([reply], dialect=dialect, version=version) as fake:
        result = planner(fake, constrain=constrain).plan("fold the towel")
    value = plan_body(fake)
    for key in field_path:
        value = value[key]
    if constrain == "grammar":
        assert "root ::=" in value and '"\\"top left\\""' in value
    else:
        assert '"top left"' in json.dumps(value) and '"left sleeve"' not in json.dumps(value)
    settings = result.record.settings
    assert settings["server"]["kind"] == dialect
    via = ".".join(field_path[:2] if dialect == "vllm" else field_path[:1])
    expected = {"requested": constrain, "applied": constrain, "via": via, "warning": None}
    assert settings["constraint"] == expected
    assert result.record.warnings == []


def test_grammar_on_ollama_is_not_sent_and_is_a_warning_in_the_record():
    with FakeLLM([GOOD], dialect="ollama") as fake:
        result = planner(fake, constrain="grammar").plan("fold the towel")
    body = plan_body(fake)
    assert not {"grammar", "structured_outputs", "guided_grammar", "response_format"} & set(body)
    assert result.record.settings["constraint"]["applied"] == "none"
    assert "Ollama has no grammar support" in result.record.warnings[0]
    assert "--constrain json" in result.record.warnings[0]


def test_strict_refuses_a_constraint_the_server_cannot_apply_before_any_chat_request():
    with FakeLLM([GOOD], dialect="openai") as fake:
        with pytest.raises(PlanningError, match="cannot be applied") as info:
            planner(fake, constrain="grammar", strict=True).plan("fold the towel")
    assert fake.requests == [] and "--strict" in info.value.hint


def test_an_unidentified_server_is_plain_openai_and_says_so():
    with FakeLLM([GOOD_JSON]) as fake:  # answers no GET at all
        result = planner(fake, constrain="json").plan("fold the towel")
    server = result.record.settings["server"]
    assert server["kind"] == "openai" and server["detected_by"].startswith("unidentified")
    assert [p["path"] for p in server["probes"]] == ["/models", "/api/version", "/version", "/props"]
    assert "response_format" in plan_body(fake)


def test_an_explicit_server_skips_detection_but_vllm_still_reads_its_version():
    with FakeLLM([GOOD], dialect="llamacpp") as fake:
        planner(fake, constrain="grammar", server="llamacpp").plan("fold the towel")
    assert fake.probes == []
    with FakeLLM([GOOD], dialect="vllm", version="0.8.5") as fake:
        result = planner(fake, constrain="grammar", server="vllm").plan("fold the towel")
    assert fake.probes == ["/version"] and "guided_grammar" in plan_body(fake)
    assert result.record.settings["server"]["version"] == "0.8.5"


def test_no_constraint_asks_the_server_nothing():
    with FakeLLM([GOOD], dialect="vllm") as fake:
        result = planner(fake).plan("fold the towel")
    assert fake.probes == [] and "server" not in result.record.settings


def test_the_wrong_explicit_server_is_caught_by_a_strict_fake():
    # --server llamacpp against vLLM sends `grammar`; real vLLM would drop it silently, the fake refuses
    with FakeLLM([GOOD], dialect="vllm") as fake:
        with pytest.raises(PlanningError, match="does not read"):
            planner(fake, constrain="grammar", server="llamacpp").plan("fold the towel")


def test_retry_after_is_honoured_on_429():
    slept: list[float] = []
    with FakeLLM([Status(429, "slow down", {"Retry-After": "3"}), GOOD]) as fake:
        result = planner(fake, sleep=slept.append, backoff_s=0.5).plan("fold the towel")
    assert slept == [3.0]
    assert result.record.attempts[0].http[0]["retry_after_s"] == 3.0


def test_a_retry_after_beyond_the_budget_fails_at_once_with_the_reason():
    slept: list[float] = []
    with FakeLLM([Status(429, "quota", {"Retry-After": "600"}), GOOD]) as fake:
        with pytest.raises(PlanningError, match="retry after 600 s"):
            planner(fake, sleep=slept.append, budget_s=30).plan("fold the towel")
    assert slept == [] and len(fake.requests) == 1


def test_retry_after_reads_seconds_and_http_dates():
    assert retry_after_s({"retry-after": "2.5"}) == 2.5
    assert retry_after_s({"retry-after": "Wed, 21 Oct 2015 07:28:00 GMT"}) == 0.0  # in the past
    assert retry_after_s({"retry-after": "soon"}) is None and retry_after_s({}) is None
    assert retry_after_s({"retry-after": "-4"}) == 0.0


def test_detection_from_what_servers_say(monkeypatch):
    answers = {"http://h/v1/models": (200, {"data": [{"id": "m", "owned_by": "vllm"}]}),
               "http://h/version": (200, {"version": "0.10.1"})}  # fmt: skip
    info = detect_server("http://h/v1", lambda url: answers.get(url, (404, None)))
    assert (info.kind, info.version) == ("vllm", "0.10.1")
    assert detect_server("https://api.openai.com/v1", lambda url: (None, None)).kind == "openai"
    assert root_of("http://h:8000/v1/") == "http://h:8000" and version_tuple("v0.12.0rc1") == (0, 12, 0)
    legacy = build_constraint(ServerInfo("vllm", "0.10.1"), "json", lambda: "", lambda: {"type": "object"})
    assert legacy.fields == {"guided_json": {"type": "object"}}


def test_cli_plan_prints_the_warning_and_fails_strict(tmp_path):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    runner = CliRunner()
    with FakeLLM([GOOD], dialect="ollama") as fake:
        args = [
            "plan",
            "fold the towel",
            "-p",
            "llm",
            "--llm-url",
            fake.url,
            "-m",
            "x",
            "--constrain",
            "grammar",
        ]
        ok = runner.invoke(app, args)
        strict = runner.invoke(app, [*args, "--strict"])
        bad = runner.invoke(app, [*args, "--server", "tgi"])
    assert ok.exit_code == 0 and "Ollama has no grammar support" in ok.output
    assert strict.exit_code == 1 and "cannot be applied" in strict.output
    assert bad.exit_code == 2 and "llamacpp" in bad.output


def test_fake_server_answers_the_openai_client():
    with FakeLLM(["hello", Status(503, "busy")]) as fake:
        client = openai.OpenAI(api_key="k", base_url=fake.url, max_retries=0)
        reply = client.chat.completions.create(model="m", messages=[{"role": "user", "content": "hi"}])
        assert reply.choices[0].message.content == "hello"
        with pytest.raises(openai.InternalServerError):
            client.chat.completions.create(model="m", messages=[{"role": "user", "content": "hi"}])
    assert fake.requests[0]["path"] == "/v1/chat/completions"
    assert fake.requests[0]["body"]["messages"][0]["content"] == "hi"
