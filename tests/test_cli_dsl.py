"""The plan-language commands end to end: exit codes, messages, JSON, and light start-up."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app

runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, list(args))


def test_help_lists_every_command():
    result = run("--help")
    assert result.exit_code == 0
    for command in ("validate", "fmt", "schema", "tasks"):
        assert command in result.output


def test_every_command_has_help_with_examples():
    for command in (
        ["validate"],
        ["fmt"],
        ["schema"],
        ["tasks", "list"],
        ["tasks", "show"],
        ["tasks", "new"],
    ):
        result = run(*command, "--help")
        assert result.exit_code == 0, command
        assert "Example" in result.output, command


def test_validate_accepts_every_task_file(repo):
    files = sorted(str(p) for p in (repo / "tasks").glob("*.yaml"))
    assert len(files) >= 16
    result = run("validate", *files)
    assert result.exit_code == 0, result.output
    assert result.output.count("ok ") == len(files)


def test_validate_reports_location_and_hint(tmp_path):
    plan = tmp_path / "plan.clasp"
    plan.write_text('garment tshirt\ngrasp("left sleve")\nrelease()\n')
    result = run("validate", str(plan))
    assert result.exit_code == 1
    assert f"{plan}:2:7" in result.output
    assert 'did you mean "left sleeve"?' in result.output
    assert "^" in result.output


def test_validate_json(tmp_path):
    plan = tmp_path / "plan.yaml"
    plan.write_text("garment: towel\nsteps:\n  - grasp: [top left]\n  - moveto: [hanger]\n  - release: []\n")
    result = run("validate", str(plan), "--task", "fold-towel", "--json")
    assert result.exit_code == 1
    data = json.loads(result.stdout)
    (diag,) = data["files"][0]["diagnostics"]
    assert (diag["code"], diag["line"], diag["path"]) == ("missing-receptacle", 4, "steps[1].moveto[0]")


def test_validate_with_keypoints(tmp_path):
    plan = tmp_path / "plan.clasp"
    plan.write_text('garment towel\ngrasp("top left")\nmoveto("bottom right")\nrelease()\n')
    kps = tmp_path / "kp.json"
    kps.write_text(
        json.dumps(
            {
                "garment": "towel",
                "image_size": [224, 224],
                "keypoints": {
                    "top left": {"u": 40, "v": 40, "visible": True},
                    "bottom right": {"u": 180, "v": 180, "visible": False},
                },
            }
        )
    )
    result = run("validate", str(plan), "--keypoints", str(kps))
    assert result.exit_code == 1 and "not-visible" in result.output
    kps.write_text("{not json")
    result = run("validate", str(plan), "--keypoints", str(kps))
    assert result.exit_code == 1 and "not a valid keypoints file" in result.output


def test_usage_errors_exit_2(tmp_path):
    assert run("validate", str(tmp_path / "missing.clasp")).exit_code == 2
    assert run("validate", "--bogus").exit_code == 2
    plan = tmp_path / "p.clasp"
    plan.write_text("garment towel\n")
    assert run("validate", str(plan), "--task", "fold-towle").exit_code == 2


def test_fmt_converts_losslessly(tmp_path):
    src = tmp_path / "p.clasp"
    src.write_text(
        '# fold it\ngarment T-shirt\ngrasp("left cuff", "right sleeve")\nmoveto(between("left hem", '
        '"collar", 0.5), "center")\nrelease()\n'
    )
    yaml_path = tmp_path / "p.yaml"
    assert run("fmt", str(src), "-o", str(yaml_path)).exit_code == 0
    assert "left sleeve" in yaml_path.read_text()
    back = run("fmt", str(yaml_path))
    assert back.exit_code == 0
    assert back.stdout == (
        '# fold it\ngarment tshirt\ngrasp("left sleeve", "right sleeve")\n'
        'moveto(between("left hem", "collar", 0.5), "center")\nrelease()\n'
    )


PUBLISHED_SCHEMAS = ("plan", "task", "primitive", "keypoints", "workspace", "multidof", "waypoints",
                     "joint-trajectory")  # fmt: skip


def test_schema_commands():
    for kind in PUBLISHED_SCHEMAS:
        result = run("schema", kind)
        assert result.exit_code == 0
        assert json.loads(result.stdout)["type"] == "object"
    plan_schema = json.loads(run("schema", "plan").stdout)
    assert "grasp" in json.dumps(plan_schema) and "left sleeve" in json.dumps(plan_schema)
    assert run("schema", "bogus").exit_code == 2


def test_published_schemas_are_current(repo):
    from clasp_cli.dsl.schema import SCHEMAS

    for kind in PUBLISHED_SCHEMAS:
        published = json.loads((repo / "docs" / "schema" / f"{kind}.schema.json").read_text())
        assert published == SCHEMAS[kind](), (
            f"regenerate: clasp schema {kind} > docs/schema/{kind}.schema.json"
        )


def test_tasks_list_show_new(tmp_path, monkeypatch):
    listed = run("tasks", "list", "--json")
    assert listed.exit_code == 0
    ids = {t["id"] for t in json.loads(listed.stdout)}
    for family in ("fold", "flatten", "hang", "place"):
        for garment in ("towel", "tshirt", "trousers", "skirt"):
            assert f"{family}-{garment}" in ids
    assert "fold-towel" in run("tasks", "list").output
    shown = run("tasks", "show", "hang-towel")
    assert shown.exit_code == 0 and "moveto(hanger)" in shown.output
    assert run("tasks", "show", "hang-towle").exit_code == 2
    for family in ("fold", "flatten", "hang", "place"):
        made = run(
            "tasks",
            "new",
            f"{family}-skirt-mine",
            "--family",
            family,
            "--garment",
            "skirt",
            "--dir",
            str(tmp_path),
        )
        assert made.exit_code == 0, made.output
        assert run("validate", str(tmp_path / f"{family}-skirt-mine.yaml")).exit_code == 0
    assert (
        run(
            "tasks", "new", "fold-skirt-x", "--family", "fold", "--garment", "towel", "--dir", str(tmp_path)
        ).exit_code
        == 2
    )


def test_user_task_folder_via_env(tmp_path, monkeypatch):
    from clasp_cli.commands.tasks import skeleton
    from clasp_cli.dsl.task_library import TaskLibrary
    from clasp_cli.paths import task_dirs

    (tmp_path / "fold-towel-mine.yaml").write_text(skeleton("fold-towel-mine", "fold", "towel"))
    monkeypatch.setenv("CLASP_TASK_PATH", str(tmp_path))
    assert "fold-towel-mine" in TaskLibrary.from_dirs(task_dirs())


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["validate", "tasks/fold-towel.yaml"], ["validate", "examples/fold_towel.clasp"],
     ["tasks", "list"], ["fmt", "examples/fold_towel.clasp"]],
)  # fmt: skip
def test_startup_does_not_import_heavy_modules(repo, argv):
    """Not even numpy: the plan language, task files and the garment ontology are plain data."""
    code = (
        "import sys\nfrom clasp_cli.cli import app\n"
        f"try:\n    app({argv!r})\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('torch', 'pybullet', 'cv2', 'toppra', 'matplotlib', 'numpy', 'mujoco')\n"
        "         if m in sys.modules]\n"
        "print('HEAVY', heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=repo, capture_output=True, text=True, timeout=60)
    assert "HEAVY []" in out.stdout, out.stdout + out.stderr


def test_python_m_entry_point(repo):
    out = subprocess.run(
        [sys.executable, "-m", "clasp_cli", "--version"], cwd=repo, capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0 and out.stdout.startswith("clasp ")


@pytest.mark.parametrize(
    ("content", "field"),
    [
        ('{"garment": "towel", "image_size": [0, 224], "keypoints": {}}', "image_size.0"),
        ('{"garment": "towel", "keypoints": {"top left": {"u": NaN, "v": 3}}}', "keypoints.top left.u"),
        ('{"garment": "towel", "keypoints": {"top left": {"u": 3, "v": 1e300}}}', "keypoints.top left.v"),
    ],
)
def test_broken_keypoints_files_are_refused_at_the_field(tmp_path, content, field):
    """Non-finite or absurd coordinates and an empty image size (a ZeroDivisionError in `plan` before)."""
    kps = tmp_path / "kps.json"
    kps.write_text(content)
    result = run("plan", "fold the towel", "--keypoints", str(kps))
    assert result.exit_code == 1 and "not a valid keypoints file" in result.output
    assert field in result.output and "Traceback" not in result.output


@pytest.mark.parametrize(
    "args",
    [
        ["run", "--task", "fold-towel", "--seed", "-1"],
        ["run", "--task", "fold-towel", "--variant", "50"],
        ["bench", "--seed", "-3"],
        ["sim", "render", "--garment", "towel", "--seed", "-1", "-o", "x.png"],
        ["plan", "fold the towel", "--camera-width", "0"],
        ["plan", "fold the towel", "--planner", "llm", "--timeout", "inf"],
    ],
)
def test_out_of_range_options_are_usage_errors(args):
    result = run(*args)
    assert result.exit_code == 2 and "Traceback" not in result.output


@pytest.mark.parametrize("command", [["run", "--task", "fold-towel"], ["bench", "--tasks", "fold-towel"]])
def test_an_output_folder_that_is_a_file_is_refused_before_any_work(tmp_path, command):
    taken = tmp_path / "taken"
    taken.write_text("not a folder")
    result = run(*command, "-o", str(taken))
    assert result.exit_code == 2 and "is a file, expected a folder" in result.output
    assert taken.read_text() == "not a folder"
