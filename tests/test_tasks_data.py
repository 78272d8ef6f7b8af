"""The shipped task files: the paper's Table II pairs with its seen/unseen split, all valid."""

from __future__ import annotations

import pytest

from clasp_cli.dsl.diagnostics import DslError
from clasp_cli.dsl.files import check_task, load_task
from clasp_cli.dsl.task_library import default_tasks

SEEN = {
    "flatten-tshirt",
    "flatten-skirt",
    "hang-trousers",
    "hang-towel",
    "place-towel",
    "place-skirt",
    "fold-towel",
    "fold-tshirt",
}
UNSEEN = {
    "flatten-trousers",
    "flatten-towel",
    "hang-tshirt",
    "hang-skirt",
    "place-trousers",
    "place-tshirt",
    "fold-trousers",
    "fold-skirt",
}


def test_table_ii_split_matches_the_paper():
    library = default_tasks()
    for task_id in SEEN | UNSEEN:
        assert library[task_id].task.split == ("seen" if task_id in SEEN else "unseen")


def test_every_task_file_validates():
    for loaded in default_tasks():
        assert [d for d in check_task(loaded) if d.is_error] == [], loaded.task.id


def test_seen_list_never_contains_unseen_tasks():
    assert all(t.task.split == "seen" for t in default_tasks().seen())


@pytest.mark.parametrize(
    ("edit", "code"),
    [
        (lambda s: s.replace("family: fold", "family: fold\nfamly: x"), "schema"),
        (lambda s: s.replace("split: seen", "split: maybe"), "schema"),
        (lambda s: s.replace("moving: left middle", "moving: left midle"), "unknown-descriptor"),
        (
            lambda s: s.replace("- grasp: [top left, bottom left]", "- grasp: [top left, bottom lft]"),
            "unknown-descriptor",
        ),
        (
            lambda s: s.replace("- moveto: [top right, bottom right]", "- moveto: [hanger]"),
            "missing-receptacle",
        ),
        (lambda s: s.replace("id: fold-towel", "id: fold-skirt"), "schema"),
    ],
)
def test_task_file_errors(repo, tmp_path, edit, code):
    path = tmp_path / "fold-towel.yaml"
    path.write_text(edit((repo / "tasks" / "fold-towel.yaml").read_text()))
    try:
        diags = check_task(load_task(path))
    except DslError as exc:
        diags = exc.diagnostics
    errors = [d for d in diags if d.is_error]
    assert errors and errors[0].code == code, [d.render() for d in diags]


def test_task_schema_error_points_at_the_line(repo, tmp_path):
    path = tmp_path / "fold-towel.yaml"
    path.write_text((repo / "tasks" / "fold-towel.yaml").read_text().replace("split: seen", "split: maybe"))
    with pytest.raises(DslError) as info:
        load_task(path)
    diag = info.value.diagnostics[0]
    assert diag.span.line == 5 and diag.path == "split"


def test_file_name_must_match_id(repo, tmp_path):
    path = tmp_path / "other.yaml"
    path.write_text((repo / "tasks" / "fold-towel.yaml").read_text())
    with pytest.raises(DslError) as info:
        load_task(path)
    assert info.value.diagnostics[0].code == "task-file-name"


def test_unseen_requirement_tasks_cover_direction_position_times():
    library = default_tasks()
    requirement = [t.task for t in library if t.task.requirement]
    assert len(requirement) >= 14 and len(library) >= 30
    assert all(
        t.split == "unseen" and t.family == "fold" and t.garment in ("towel", "tshirt") for t in requirement
    )
    assert {t.requirement for t in requirement} == {"direction", "position", "times"}
