"""JSON Schemas generated from the pydantic models, for editors (yaml-language-server) and tools.

The YAML plan form's schema is built from the primitive specs, so a new primitive file shows up in the
editor's completion too.
"""

from __future__ import annotations

from collections.abc import Callable
from types import GenericAlias
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, create_model

from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, PrimitiveSpec, default_primitives, primitives_key
from clasp_cli.dsl.scene import RECEPTACLES
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS

_ALL_DESCRIPTORS = tuple(dict.fromkeys(d for names in DESCRIPTORS.values() for d in names))
Descriptor = Literal[_ALL_DESCRIPTORS]  # type: ignore[valid-type]
Receptacle = Literal[RECEPTACLES]  # type: ignore[valid-type]
Garment = Literal[CATEGORIES]  # type: ignore[valid-type]


class BetweenYaml(BaseModel):
    # defer_build: its validator is never used, only its JSON schema, built when asked for (issue 19).
    model_config = ConfigDict(extra="forbid", title="Between", defer_build=True)
    between: tuple[Descriptor, Descriptor, Annotated[float, Field(ge=0, le=1)]]


def _arg_type(spec: PrimitiveSpec) -> Any:
    a = spec.arguments
    if a.type == "keypoint":
        return Descriptor | BetweenYaml
    if a.type == "target":
        return Descriptor | Receptacle | BetweenYaml
    if a.type == "arm":
        return Literal["left", "right"]
    low, high = a.range if a.range else (None, None)
    return Annotated[float, Field(ge=low, le=high)]


def _list_of(item: Any) -> Any:
    """list[item] for an item type built at run time (to the type checker a value, not a type)."""
    return GenericAlias(list, (item,))


def _step_model(spec: PrimitiveSpec) -> type[BaseModel]:
    a = spec.arguments
    arguments = Field(min_length=a.min, max_length=a.max, description=spec.description)
    fields: dict[str, Any] = {spec.name: (_list_of(_arg_type(spec)), arguments)}
    return create_model(f"{spec.name.capitalize()}Step", __config__=ConfigDict(extra="forbid"), **fields)


def step_union(library: PrimitiveLibrary) -> Any:
    models = tuple(_step_model(library[name]) for name in library.names())
    union: Any = models[0]
    for model in models[1:]:
        union = union | model
    return union


def plan_yaml_schema(library: PrimitiveLibrary | None = None) -> dict:
    """Schema of the YAML plan form (what people write in plan.yaml)."""
    library = library or default_primitives()
    model = create_model(
        "PlanYaml",
        __config__=ConfigDict(extra="forbid", title="CLASP plan"),
        garment=(Garment, Field(description="Garment category.")),
        instruction=(str | None, Field(None, description="The instruction the plan carries out.")),
        steps=(_list_of(step_union(library)), Field(description="One-key mappings: primitive -> arguments.")),
    )
    return model.model_json_schema()


def task_schema(library: PrimitiveLibrary | None = None) -> dict:
    from clasp_cli.dsl.task_spec import TaskSpec

    library = library or default_primitives()
    step = step_union(library)
    model = create_model(
        "TaskYaml",
        __base__=TaskSpec,
        example_plan=(_list_of(step), Field(min_length=1, description="Steps in the YAML plan form.")),
    )
    schema = model.model_json_schema()
    schema["title"] = "CLASP task"
    return schema


def primitive_schema() -> dict:
    return PrimitiveSpec.model_json_schema()


def _keypoints_schema() -> dict:
    from clasp_cli.dsl.keypoints import KeypointSet

    return KeypointSet.model_json_schema()


def _plan_model_schema() -> dict:
    from clasp_cli.dsl.models import Plan

    return Plan.model_json_schema()


def _cached(kind: str, make: Callable[[], dict]) -> Callable[[], dict]:
    """`make`, its result kept in the user cache (clasp_cli/cache.py): generating a schema builds pydantic
    models, 8 ms of `clasp schema plan`'s start (issue 19). The key, primitives_key(), covers all a
    schema here depends on: the primitive files, this package's code and pydantic's version."""

    def schema() -> dict:
        from clasp_cli.cache import cached

        return cached(f"schema-{kind}", primitives_key(), make)

    return schema


SCHEMAS = {
    "plan": _cached("plan", plan_yaml_schema),
    "task": _cached("task", task_schema),
    "primitive": _cached("primitive", primitive_schema),
    "keypoints": _cached("keypoints", _keypoints_schema),
    "plan-model": _cached("plan-model", _plan_model_schema),
    "workspace": lambda: _robot_schema("workspace"),
    "multidof": lambda: _robot_schema("multidof"),
    "waypoints": lambda: _robot_schema("waypoints"),
    "joint-trajectory": lambda: _robot_schema("joint-trajectory"),
}


def _robot_schema(kind: str) -> dict:
    """The robot-side files' schemas (clasp_cli/robot/), imported only when asked for."""
    if kind == "workspace":
        from clasp_cli.robot.workspace import Workspace

        return Workspace.model_json_schema()
    from clasp_cli.robot.formats import SCHEMAS as TRAJECTORY_SCHEMAS

    return TRAJECTORY_SCHEMAS[kind].model_json_schema()
