"""`clasp tasks`: list, show and create task files."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import FamilyName, ListFormat, complete_garment, complete_task_id
from clasp_cli.commands._common import (
    EXIT_USAGE,
    console,
    fail,
    lookup_task,
    print_json,
    printable,
    task_library,
)
from clasp_cli.garments.ontology import category_list

tasks_app = typer.Typer(help="List, show and create task files (tasks/*.yaml).", no_args_is_help=True)


@tasks_app.command("list")
def list_tasks(
    pattern: str | None = typer.Argument(None, help="Glob over task ids, e.g. 'fold-*'."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON (the same as --format json)."),
    output_format: ListFormat | None = typer.Option(
        None,
        "--format",
        help="table, plain (tab-separated, one task a line, whole values) or json; default: table on a "
        "terminal, plain when piped.",
    ),
) -> None:
    """List the tasks (id, family, garment, split, criterion, first instruction).

    [bold]Examples[/]

      clasp tasks list

      clasp tasks list 'fold-towel*' --json

      clasp tasks list --format plain | cut -f1
    """
    tasks = task_library().select(pattern)
    form = "json" if as_json else output_format or ("table" if console.is_terminal else "plain")
    if form == "json":
        print_json(
            [
                {
                    "id": t.task.id,
                    "family": t.task.family,
                    "garment": t.task.garment,
                    "split": t.task.split,
                    "requirement": t.task.requirement,
                    "criterion": t.task.success.criterion,
                    "instruction": t.task.instructions[0],
                    "file": str(t.path),
                }
                for t in tasks
            ]
        )
        return
    from rich.table import Table

    columns = ("id", "family", "garment", "split", "criterion", "instruction")
    rows = []
    for t in tasks:
        split = t.task.split + (f" ({t.task.requirement})" if t.task.requirement else "")
        cells = (
            t.task.id,
            t.task.family,
            t.task.garment,
            split,
            t.task.success.criterion,
            t.task.instructions[0],
        )
        rows.append([printable(str(cell), limit=200) for cell in cells])  # file text: no escapes or markup
    if form == "plain":  # whole values, one task a line, tab-separated (grep, cut, awk)
        typer.echo("\t".join(columns))
        for row in rows:
            typer.echo("\t".join(row))
        return
    table = Table(title=f"{len(tasks)} tasks", header_style="bold")
    for column in columns:
        table.add_column(column, no_wrap=column == "id")
    for row in rows:
        table.add_row(*row)
    console.print(table)


@tasks_app.command("show")
def show_task(
    task_id: str = typer.Argument(..., help="Task id, e.g. fold-towel.", autocompletion=complete_task_id),
    as_json: bool = typer.Option(False, "--json", help="Print the task as JSON."),
) -> None:
    """Show one task: its file, scene, success criterion and example plan.

    [bold]Example[/]

      clasp tasks show hang-towel
    """
    loaded = lookup_task(task_id)
    if as_json:
        print_json(loaded.task.model_dump(mode="json"))
        return
    from clasp_cli.dsl.plan_text import plan_to_text

    console.print(f"[bold]{loaded.task.id}[/]  ({loaded.path})")
    console.print(
        loaded.source.text.split("\n", 1)[1] if loaded.source.text.startswith("#") else loaded.source.text,
        markup=False,
    )
    console.print("[bold]example plan (text form)[/]")
    console.print(plan_to_text(loaded.example), markup=False)


SKELETON_STEPS = {
    "fold": "  - grasp: [{a}, {b}]\n  - moveto: [{c}, {d}]\n  - release: []\n",
    "flatten": "  - grasp: [{a}, {d}]\n  - pull: []\n  - release: []\n",
    "hang": "  - grasp: [{a}, {c}]\n  - moveto: [hanger]\n  - release: []\n",
    "place": "  - grasp: [{a}, {c}]\n  - moveto: [box]\n  - release: []\n",
}
SKELETON_SUCCESS = {
    "fold": "  criterion: fold\n  folds:\n    - through: [{m1}, {m2}]\n      moving: {a}\n",
    "flatten": "  criterion: flatten\n  threshold: 0.9\n",
    "hang": "  criterion: hang\n  clearance: 0.005\n  settle_time: 2.0\n",
    "place": "  criterion: place\n  min_floor_coverage: 0.5\n  max_height: 0.08\n",
}
SKELETON_SCENE = {
    "hang": "scene:\n  hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}\n",
    "place": "scene:\n  box: {position: [0.0, 0.70], inner_size: [0.8, 0.7], wall_height: 0.10}\n",
}


def skeleton(task_id: str, family: str, garment: str) -> str:
    """A valid task file to start editing from."""
    from clasp_cli.garments.ontology import DESCRIPTORS

    d = DESCRIPTORS[garment]
    names = {
        "a": d[0],
        "b": d[2] if len(d) > 2 else d[1],
        "c": d[1],
        "d": d[3] if len(d) > 3 else d[1],
        "m1": d[0],
        "m2": d[-1],
    }
    if garment == "towel":  # a fold that makes sense: left edge onto the right edge
        names.update(
            a="top left",
            b="bottom left",
            c="top right",
            d="bottom right",
            m1="top middle",
            m2="bottom middle",
        )
    return (
        "# yaml-language-server: $schema=https://clasp.dev/schema/task.schema.json\n"
        f"id: {task_id}\nfamily: {family}\ngarment: {garment}\nsplit: unseen\n"
        f"description: Describe what the task asks for.\ninstructions:\n  - {family} the {garment}\n"
        f"initial_state: {'crumpled' if family == 'flatten' else 'flat'}\n"
        + SKELETON_SCENE.get(family, "")
        + "success:\n"
        + SKELETON_SUCCESS[family].format(**names)
        + "example_plan:\n"
        + SKELETON_STEPS[family].format(**names)
    )


@tasks_app.command("new")
def new_task(
    task_id: str = typer.Argument(..., help="<family>-<garment>[-suffix], e.g. fold-towel-mine."),
    family: FamilyName = typer.Option(..., "--family", help="fold, flatten, hang or place."),
    garment: str = typer.Option(
        ..., "--garment", help=f"{category_list()}.", autocompletion=complete_garment
    ),
    directory: Path = typer.Option(Path("tasks"), "--dir", help="Folder to write <id>.yaml into."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing file."),
) -> None:
    """Write a valid task file skeleton to edit (no Python needed to add a task).

    Add the folder to CLASP_TASK_PATH (or pass --dir tasks in a checkout) so that `clasp tasks list`,
    `clasp run --task` and `clasp bench` see it.

    [bold]Example[/]

      clasp tasks new fold-towel-mine --family fold --garment towel --dir my_tasks
    """
    from clasp_cli.dsl.files import check_task, load_task
    from clasp_cli.dsl.task_spec import FAMILIES, TASK_ID
    from clasp_cli.garments.ontology import canonical_garment
    from clasp_cli.io_utils import write_text_atomic

    if family not in FAMILIES:
        raise fail(f"unknown family {family!r}", f"choose one of: {', '.join(FAMILIES)}", code=EXIT_USAGE)
    canonical = canonical_garment(garment)
    if canonical is None:
        raise fail(f"unknown garment {garment!r}", f"choose {category_list()}", code=EXIT_USAGE)
    if not TASK_ID.fullmatch(task_id) or task_id.split("-")[:2] != [family, canonical]:
        raise fail(
            f"task id {task_id!r} must be {family}-{canonical}[-suffix]",
            f"e.g. {family}-{canonical}-mine",
            code=EXIT_USAGE,
        )
    path = directory / f"{task_id}.yaml"
    if path.exists() and not force:
        raise fail(f"{path} exists", "pass --force to overwrite", code=EXIT_USAGE)
    write_text_atomic(path, skeleton(task_id, family, canonical))
    problems = [d for d in check_task(load_task(path)) if d.is_error]
    if problems:  # the skeleton must always validate; if not, that is our bug, say so plainly
        raise fail(f"internal error: the skeleton for {task_id} does not validate: {problems[0].message}")
    console.print(f"[green]wrote[/] {path}; edit it, then run `clasp validate {path}`")


def register(app: typer.Typer) -> None:
    app.add_typer(tasks_app, name="tasks", rich_help_panel="Plans and tasks")
