"""`clasp plan`: output forms, files, errors (exit 1, never a traceback), and the LLM planner end to end."""

from __future__ import annotations

import json

import pytest
from llm_fakes import FakeLLM
from typer.testing import CliRunner

from benchmarks.planner_cases import nominal_keypoints
from clasp_cli.cli import app
from clasp_cli.dsl.files import validate_path

runner = CliRunner()
GOOD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'


def run(*args, env=None):
    return runner.invoke(app, ["plan", *args], env=env)


def test_prints_the_text_form():
    result = run("fold the towel from top to bottom")
    assert result.exit_code == 0, result.output
    assert 'grasp("top left", "top right")\nmoveto("bottom left", "bottom right")' in result.stdout
    assert result.stdout.startswith("# fold the towel from top to bottom\ngarment towel\n")


def test_yaml_and_json_forms():
    assert "steps:\n  - grasp: [top left, bottom left]" in run("fold the towel", "--format", "yaml").stdout
    data = json.loads(run("fold the T-shirt twice", "--json").stdout)
    assert data["ok"] and data["task"] == "fold-tshirt-twice" and data["family"] == "fold"
    assert data["record"]["planner"] == "embedded" and data["plan"].startswith("# fold the T-shirt twice")


def test_output_file_validates_and_is_editable(tmp_path):
    out = tmp_path / "plan.clasp"
    result = run("fold the towel in thirds", "-o", str(out))
    assert result.exit_code == 0 and out.read_text() == result.stdout
    assert not [d for d in validate_path(out) if d.is_error]
    yaml_out = tmp_path / "plan.yaml"
    assert run("hang the skirt", "-o", str(yaml_out)).exit_code == 0
    assert yaml_out.read_text().startswith("garment: skirt") and not validate_path(yaml_out)


def test_keypoints_file(tmp_path):
    path = tmp_path / "kps.json"
    path.write_text(nominal_keypoints("towel", ["bottom left"]).to_json())
    result = run("fold the towel", "--keypoints", str(path))
    assert result.exit_code == 0 and '"bottom left"' not in result.stdout


@pytest.mark.parametrize(
    "args, code, message",
    [
        (["iron the shirt"], 1, "cannot iron"),
        (["fold it"], 1, "which garment"),
        (["fold it", "--garment", "sock"], 2, "unknown garment"),
        (["fold the towel", "--planner", "magic"], 2, "--planner"),
        (["fold the towel", "--keypoints", "/no/such/file.json"], 2, "no such file"),
        (["fold the towel", "--task", "nope"], 2, "unknown task"),
        (["hang the towel", "--task", "place-towel"], 1, "missing-receptacle"),
    ],
)
def test_errors_are_clear_and_exit_nonzero(args, code, message):
    result = run(*args)
    assert result.exit_code == code
    assert message in result.output and "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_bad_keypoints_file(tmp_path):
    path = tmp_path / "kps.json"
    path.write_text("{not json")
    result = run("fold the towel", "--keypoints", str(path))
    assert result.exit_code == 1 and "not a valid keypoints file" in result.output


def test_llm_planner_end_to_end_with_repair_and_failure(monkeypatch):
    monkeypatch.delenv("CLASP_LLM_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    with FakeLLM(["no idea", GOOD]) as fake:
        result = run("fold the towel", "--planner", "llm", "--llm-url", fake.url, "--model", "m", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert [a["kind"] for a in data["record"]["attempts"]] == ["plan", "repair"]
    with FakeLLM(['garment towel\nmoveto("top right")\n']) as fake:
        result = run(
            "fold the towel", "--planner", "llm", "--llm-url", fake.url, "--model", "m", "--max-repairs", "1",
            env={"CLASP_LLM_API_KEY": "sk-cli-secret"},
        )  # fmt: skip
    assert result.exit_code == 1 and "still invalid" in result.output and "nothing-held" in result.output
    assert "sk-cli-secret" not in result.output and len(fake.requests) == 2
    assert fake.requests[0]["headers"]["authorization"] == "Bearer sk-cli-secret"


def test_help_has_examples():
    result = runner.invoke(app, ["plan", "--help"])
    assert result.exit_code == 0 and "clasp plan" in result.output and "--planner" in result.output
