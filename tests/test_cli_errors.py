"""The command line's error boundary: an unexpected exception is a one-line internal error, exit 70."""

from __future__ import annotations

import sys

import pytest

from clasp_cli import cli


def _boom(*args, **kwargs):
    raise RuntimeError("boom \x1b]0;title\x07 in the validator")


def _main(monkeypatch, *argv: str) -> int:
    monkeypatch.setattr(sys, "argv", ["clasp", *argv])
    with pytest.raises(SystemExit) as exited:
        cli.main()
    return exited.value.code


def test_an_unexpected_exception_is_an_internal_error_without_a_traceback(monkeypatch, tmp_path, capsys):
    import clasp_cli.dsl.files

    monkeypatch.setattr(clasp_cli.dsl.files, "validate_path", _boom)
    monkeypatch.delenv("CLASP_DEBUG", raising=False)
    plan = tmp_path / "plan.clasp"
    plan.write_text("grasp(center)\n")
    assert _main(monkeypatch, "validate", str(plan)) == cli.EXIT_INTERNAL
    err = capsys.readouterr().err
    assert "internal error: RuntimeError: boom" in err and "--debug" in err
    assert "Traceback" not in err
    assert "\x1b" not in err and "\x07" not in err, "control characters from the message are escaped"


def test_debug_prints_the_traceback(monkeypatch, tmp_path, capsys):
    import clasp_cli.dsl.files

    monkeypatch.setattr(clasp_cli.dsl.files, "validate_path", _boom)
    plan = tmp_path / "plan.clasp"
    plan.write_text("grasp(center)\n")
    assert _main(monkeypatch, "--debug", "validate", str(plan)) == cli.EXIT_INTERNAL
    assert "Traceback" in capsys.readouterr().err


def test_expected_failures_keep_their_own_exit_codes(monkeypatch, tmp_path):
    assert _main(monkeypatch, "validate", str(tmp_path / "missing.clasp")) == 2
    bad = tmp_path / "bad.clasp"
    bad.write_text("grasp(\n")
    assert _main(monkeypatch, "validate", str(bad)) == 1


def test_fmt_refuses_a_descriptor_the_plan_language_cannot_quote(tmp_path):
    from typer.testing import CliRunner

    plan = tmp_path / "plan.yaml"
    plan.write_text('garment: towel\nsteps:\n  - grasp: ["it\'s a \\"corner\\""]\n')
    result = CliRunner().invoke(cli.app, ["fmt", str(plan), "--to", "clasp"])
    assert result.exit_code == 1 and "cannot be written in the plan language" in result.output


def test_a_task_id_ending_in_a_newline_is_refused(tmp_path):
    from typer.testing import CliRunner

    args = ["--family", "fold", "--garment", "towel", "--dir", str(tmp_path)]
    result = CliRunner().invoke(cli.app, ["tasks", "new", "fold-towel-x\n", *args])
    assert result.exit_code == 2 and "must be fold-towel[-suffix]" in result.output
    assert list(tmp_path.iterdir()) == []


def test_pipes_devices_and_oversized_files_are_refused_without_reading_them(tmp_path):
    import os

    from typer.testing import CliRunner

    fifo = tmp_path / "plan.yaml"
    os.mkfifo(fifo)
    runner = CliRunner()
    result = runner.invoke(cli.app, ["validate", str(fifo)])  # opening a FIFO would block forever
    assert result.exit_code == 1 and "is a pipe, not a regular file" in result.output
    zero = tmp_path / "zero.clasp"
    zero.symlink_to("/dev/zero")
    result = runner.invoke(cli.app, ["validate", str(zero)])
    assert result.exit_code == 1 and "not a regular file" in result.output
    result = runner.invoke(cli.app, ["plan", "fold the towel", "--keypoints", str(zero)])
    assert result.exit_code == 1 and "not a regular file" in result.output
    big = tmp_path / "big.clasp"
    big.write_bytes(b"#" * 2_000_001)
    result = runner.invoke(cli.app, ["validate", str(big)])
    assert result.exit_code == 1 and "larger than 2000000 bytes" in result.output


def test_read_bounded_reads_at_most_one_byte_past_its_cap(tmp_path):
    from clasp_cli.io_utils import UnreadableInput, read_bounded

    f = tmp_path / "f.txt"
    f.write_bytes(b"abcdef")
    assert read_bounded(f, 6) == b"abcdef"
    with pytest.raises(UnreadableInput, match="larger than 5 bytes"):
        read_bounded(f, 5)
    with pytest.raises(UnreadableInput, match="is a folder"):
        read_bounded(tmp_path, 5)


def test_a_registered_secret_is_scrubbed_from_printed_json_written_files_and_records(tmp_path, capsys):
    import json

    from clasp_cli import secrets
    from clasp_cli.bench.store import ResultStore
    from clasp_cli.commands._common import print_json, printable
    from clasp_cli.io_utils import write_text_atomic

    token = "sk-echoed-9876543210"
    secrets.register(token)
    try:
        print_json({"reply": f"the server said Bearer {token}"})
        assert token not in capsys.readouterr().out
        write_text_atomic(tmp_path / "result.json", json.dumps({"error": token}))
        assert token not in (tmp_path / "result.json").read_text()
        ResultStore(tmp_path / "results.jsonl").append({"reason": f"HTTP 401: {token}"})
        assert token not in (tmp_path / "results.jsonl").read_text()
        assert token not in printable(f"auth {token}") and "***" in printable(f"auth {token}")
    finally:
        secrets._known.discard(token)


def test_a_task_that_shadows_a_shipped_one_and_a_missing_task_folder_are_warned_about(tmp_path):
    from clasp_cli.dsl.task_library import TaskLibrary
    from clasp_cli.paths import task_dirs

    shipped = task_dirs()[0]
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "fold-towel.yaml").write_text((shipped / "fold-towel.yaml").read_text())
    library = TaskLibrary.from_dirs([shipped, mine, tmp_path / "nowhere"])
    assert any("'fold-towel'" in w and str(mine / "fold-towel.yaml") in w for w in library.warnings)
    assert any("nowhere is not a folder" in w for w in library.warnings)
    assert library["fold-towel"].path == mine / "fold-towel.yaml", "the later folder still wins"


def test_a_huge_yaml_document_is_stopped_while_composing_within_seconds():
    import time

    from clasp_cli.dsl.diagnostics import DslError
    from clasp_cli.dsl.yaml_source import parse_yaml

    text = "steps:\n" + "- {g: [a]}\n" * 180_000  # just under the size cap, far over the node budget
    started = time.perf_counter()
    with pytest.raises(DslError, match="more than 50000 nodes"):
        parse_yaml(text, "big.yaml")
    assert time.perf_counter() - started < 5.0


def test_a_file_with_thousands_of_problems_reports_the_first_hundred_and_a_count(tmp_path):
    from clasp_cli.dsl.diagnostics import MAX_DIAGNOSTICS
    from clasp_cli.dsl.files import validate_path

    plan = tmp_path / "plan.yaml"
    plan.write_text("garment: towel\nsteps:\n" + "  - wiggle: [top left]\n" * 150)
    diags = validate_path(plan)
    assert len(diags) == MAX_DIAGNOSTICS + 1
    assert diags[-1].code == "more-problems" and "50 more problems" in diags[-1].message


def test_an_empty_primitive_key_is_a_located_error(tmp_path):
    from clasp_cli.dsl.files import validate_path

    plan = tmp_path / "plan.yaml"
    plan.write_text('garment: towel\nsteps:\n  - "": [top left]\n')
    [error] = validate_path(plan)
    assert error.code == "schema" and error.span.line == 3 and error.path == "steps[0]"


def test_a_line_separator_before_a_yaml_error_does_not_shift_the_caret(tmp_path):
    from clasp_cli.dsl.files import validate_path

    spans = []
    for text in ("ab", "a\u2028b"):
        plan = tmp_path / "plan.yaml"
        plan.write_text(f'garment: towel\ninstruction: "{text}"\nsteps:\n  - grasp: [top left\n  - release\n')
        [error] = validate_path(plan)
        spans.append(error.span)
    assert spans[0] == spans[1], "PyYAML counts U+2028 as a line break; the file's lines do not"


def _invoke_with_task_file(tmp_path, monkeypatch, shipped: str, new_id: str, edit, args: list[str]):
    """`clasp ARGS` with the shipped task file `shipped`, renamed `new_id` and edited, on CLASP_TASK_PATH."""
    from typer.testing import CliRunner

    from clasp_cli.commands import _common
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.paths import task_dirs

    text = (task_dirs()[0] / f"{shipped}.yaml").read_text().replace(f"id: {shipped}\n", f"id: {new_id}\n")
    edited = edit(text)
    assert edited != text, "the edit changed the task"
    (tmp_path / f"{new_id}.yaml").write_text(edited)
    monkeypatch.setenv("CLASP_TASK_PATH", str(tmp_path))
    monkeypatch.setenv("COLUMNS", "300")
    monkeypatch.setitem(_common._warned, "tasks", True)
    default_tasks.cache_clear()
    try:
        return CliRunner().invoke(cli.app, args)
    finally:
        default_tasks.cache_clear()


def test_task_text_reaches_the_terminal_without_escape_sequences_or_markup(tmp_path, monkeypatch):
    def evil(text: str) -> str:
        line = "  - fold the towel in half from left to right\n"
        return text.replace(line, '  - "fold \\e]0;pwned\\a the [red]towel"\n', 1)

    result = _invoke_with_task_file(
        tmp_path, monkeypatch, "fold-towel", "fold-towel-evil", evil, ["tasks", "list", "fold-towel-evil"]
    )
    assert result.exit_code == 0 and "\x1b" not in result.output and "\x07" not in result.output
    assert "[red]towel" in result.output, "markup shown as text, not applied"


def test_a_task_whose_box_covers_the_garment_is_refused_naming_the_file_and_field(tmp_path, monkeypatch):
    def boxed(text: str) -> str:
        return text.replace("position: [0.0, 0.58]", "position: [0.0, 0.0]")

    args = ["run", "--task", "place-towel-boxed", "--no-gif", "-o", str(tmp_path / "out")]
    result = _invoke_with_task_file(tmp_path, monkeypatch, "place-towel", "place-towel-boxed", boxed, args)
    assert result.exit_code == 1, result.output
    assert "place-towel-boxed.yaml" in result.output and "scene.box.position" in result.output
    assert "Traceback" not in result.output and "internal error" not in result.output
