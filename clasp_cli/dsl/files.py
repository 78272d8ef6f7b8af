"""Reading plan and task files of either surface form, and validating them: syntax, schema, semantics."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from pydantic import ValidationError

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import Diagnostic, DslError, Source, capped
from clasp_cli.dsl.models import Plan
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.plan_yaml import plan_from_yaml_doc, steps_from_yaml
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, default_primitives
from clasp_cli.dsl.yaml_source import YamlDocument, parse_yaml, read_source, validation_diagnostics
from clasp_cli.garments.ontology import closest_descriptor

if TYPE_CHECKING:  # the task and keypoints models load where used: validating a plan needs neither (issue 19)
    from clasp_cli.dsl.keypoints import KeypointSet
    from clasp_cli.dsl.task_spec import TaskSpec

PLAN_TEXT_SUFFIXES = (".clasp",)
YAML_SUFFIXES = (".yaml", ".yml")


def parse_plan_source(
    source: Source, library: PrimitiveLibrary | None = None, garment: str | None = None
) -> Plan:
    """A plan from text of either form: YAML when it looks like a mapping with steps, else the text form."""
    if source.name.endswith(YAML_SUFFIXES) or (
        not source.name.endswith(PLAN_TEXT_SUFFIXES) and "steps:" in source.text
    ):
        doc = parse_yaml(source.text, source.name)
        if is_task_document(doc):
            raise DslError(
                [
                    doc.diagnostic(
                        "task-not-plan",
                        "this is a task file, not a plan",
                        (),
                        hint="run a task with --task ID; `clasp tasks show ID` prints its example plan",
                    )
                ]
            )
        return plan_from_yaml_doc(doc, library, garment)
    return parse_plan_text(source.text, source.name, garment)


def load_plan(path: str | Path, library: PrimitiveLibrary | None = None) -> tuple[Plan, Source]:
    source = read_source(path)
    return parse_plan_source(source, library), source


@dataclass
class LoadedTask:
    task: TaskSpec
    example: Plan
    source: Source
    path: Path


def task_from_doc(doc: YamlDocument, path: Path, library: PrimitiveLibrary) -> LoadedTask:
    """Schema-validate a task document and read its example plan; raises DslError."""
    if not isinstance(doc.data, dict):
        raise DslError(
            [
                doc.diagnostic(
                    "schema",
                    "a task file is a mapping",
                    (),
                    hint="`clasp tasks new ID` writes a skeleton to start from",
                )
            ]
        )
    from clasp_cli.dsl.task_spec import TaskSpec

    try:
        task = TaskSpec.model_validate(doc.data)
    except ValidationError as exc:
        raise DslError(validation_diagnostics(doc, exc)) from None
    problems: list[Diagnostic] = []
    if path.stem != task.id and path.suffix in YAML_SUFFIXES:
        problems.append(
            doc.diagnostic(
                "task-file-name",
                f"task {task.id!r} is in a file named {path.name!r}",
                ("id",),
                hint=f"rename the file to {task.id}.yaml",
            )
        )
    steps = steps_from_yaml(doc.data.get("example_plan"), doc, ("example_plan",), library, problems)
    if problems:
        raise DslError(problems)
    example = Plan(garment=task.garment, instruction=task.instructions[0], steps=steps)
    return LoadedTask(task, example, doc.source, path)


def load_task(path: str | Path, library: PrimitiveLibrary | None = None) -> LoadedTask:
    path = Path(path)
    source = read_source(path)
    return task_from_doc(parse_yaml(source.text, source.name), path, library or default_primitives())


def check_task(loaded: LoadedTask, library: PrimitiveLibrary | None = None) -> list[Diagnostic]:
    """Semantic checks of a task: its example plan against its scene, its criterion's descriptors."""
    task = loaded.task
    ctx = CheckContext(library=library or default_primitives(), scene=task.scene, source=loaded.source)
    out = check_plan(loaded.example, ctx)
    for name in task.point_refs():
        if name not in task.descriptors():
            guess = closest_descriptor(task.garment, name)
            out.append(
                loaded.source.diagnostic(
                    "error",
                    "unknown-descriptor",
                    f'success criterion: "{name}" is not a keypoint of {task.garment}',
                    None,
                    "success.folds",
                    f'did you mean "{guess}"?' if guess else None,
                )
            )
    if len(loaded.example.steps) > task.max_steps:
        out.append(
            loaded.source.diagnostic(
                "warning",
                "over-budget",
                f"the example plan has {len(loaded.example.steps)} steps, over max_steps {task.max_steps}",
                None,
                "example_plan",
            )
        )
    return out


def is_task_document(doc: YamlDocument) -> bool:
    return isinstance(doc.data, dict) and ("family" in doc.data or "example_plan" in doc.data)


def validate_path(
    path: str | Path,
    task: TaskSpec | None = None,
    keypoints: KeypointSet | None = None,
    library: PrimitiveLibrary | None = None,
) -> list[Diagnostic]:
    """Every diagnostic for one plan, task or workspace file (the first hundred: DslError caps its own);
    never raises for bad content."""
    library = library or default_primitives()
    path = Path(path)
    try:
        source = read_source(path)
        if path.suffix in YAML_SUFFIXES:
            doc = parse_yaml(source.text, source.name)
            if is_task_document(doc):
                return capped(check_task(task_from_doc(doc, path, library), library))
            # A plan has steps, a workspace never: only a document without them may be a robot cell, and
            # only then is the workspace module (numpy) imported, so `clasp validate plan.yaml` stays
            # light (issue 19).
            if isinstance(doc.data, dict) and "steps" not in doc.data:
                from clasp_cli.robot.workspace import is_workspace_data, workspace_diagnostics

                if is_workspace_data(doc.data):  # a robot cell for `clasp execute`
                    return capped(workspace_diagnostics(doc))
            plan = plan_from_yaml_doc(doc, library)
        else:
            plan = parse_plan_text(source.text, source.name)
    except DslError as exc:
        return exc.diagnostics
    ctx = CheckContext(
        library=library, scene=task.scene if task else None, keypoints=keypoints, source=source
    )
    out = check_plan(plan, ctx)
    if task is not None and plan.garment != task.garment:
        out.insert(
            0,
            source.diagnostic(
                "error",
                "garment-mismatch",
                f"the plan is for a {plan.garment}, the task {task.id} for a {task.garment}",
            ),
        )
    return capped(out)
