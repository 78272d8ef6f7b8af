"""resolve_task: the task file whose family, garment and requirement match the instruction."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from clasp_cli.dsl.task_library import TaskLibrary, default_tasks
from clasp_cli.paths import data_dir
from clasp_cli.planning import resolve_task

LIBRARY = default_tasks()


@pytest.mark.parametrize(
    "instruction, task_id",
    [
        ("fold the towel", "fold-towel"),
        ("fold the towel from left to right", "fold-towel"),
        ("fold the towel from top to bottom", "fold-towel-top-to-bottom"),
        ("fold the top edge of the towel down onto the bottom edge", "fold-towel-top-to-bottom"),
        ("fold the towel from right to left", "fold-towel-right-to-left"),
        ("fold the towel twice", "fold-towel-twice"),
        ("fold the towel in quarters", "fold-towel-quarters"),
        ("fold a third of the towel over from the left", "fold-towel-third"),
        ("fold the tee shirt", "fold-tshirt"),
        ("fold the T-shirt for storage", "fold-tshirt"),  # its phrasing, not the storage fold's
        ("fold the sleeves in, then fold the T-shirt in half from bottom to top", "fold-tshirt-storage"),
        ("fold the trousers leg over leg, then in half from the bottom up", "fold-trousers-storage"),
        ("fold the towel into a triangle from the top left corner", "fold-towel-diagonal"),
        ("smooth out the crumpled towel", "flatten-towel"),
        ("hang the pants on the rack", "hang-trousers"),
        ("put the skirt in the basket", "place-skirt"),
    ],
)
def test_resolves_by_intent(instruction, task_id):
    task = resolve_task(instruction, None, LIBRARY)
    assert task is not None and task.id == task_id


@pytest.mark.parametrize(
    "instruction",
    ["fold the towel diagonally from the bottom left corner to the top right corner", "iron the towel",
     "fold the towel and put it in the box", "fold the towel in thirds", "make the towel nice"],
)  # fmt: skip
def test_no_task_for_other_requirements(instruction):
    assert resolve_task(instruction, "towel", LIBRARY) is None


def test_garment_argument_fills_in_it():
    assert resolve_task("fold it in half", "towel", LIBRARY).id == "fold-towel"


def test_a_new_task_file_is_found_by_its_phrasing(tmp_path: Path):
    folder = tmp_path / "tasks"
    shutil.copytree(data_dir("tasks"), folder)
    text = (folder / "fold-towel-top-to-bottom.yaml").read_text()
    text = text.replace("id: fold-towel-top-to-bottom", "id: fold-towel-corner")
    start = text.index("instructions:")
    end = text.index("initial_state:")
    text = (
        text[:start]
        + "instructions:\n  - fold the bottom left corner of the towel to the center\n"
        + text[end:]
    )
    (folder / "fold-towel-corner.yaml").write_text(text)
    library = TaskLibrary.from_dirs([folder])
    assert resolve_task("fold the towel's bottom left corner onto the centre", None, library).id == (
        "fold-towel-corner"
    )
