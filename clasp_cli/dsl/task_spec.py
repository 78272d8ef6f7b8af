"""Task files (tasks/*.yaml): a family, a garment, phrasings, the scene, the success criterion, an example.

The success criterion is declared independently of any plan (a plan is never used to make its own
target): a fold task declares its fold lines over keypoints of the flat garment, and so on.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from clasp_cli.dsl.loop_policy import LoopPolicy
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.dsl.types import GarmentName
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS, category_list

FAMILIES: tuple[str, ...] = ("fold", "flatten", "hang", "place")
TASK_ID = re.compile(rf"^({'|'.join(FAMILIES)})-({'|'.join(CATEGORIES)})(-[a-z0-9]+)*$")


class _Strict(BaseModel):
    # defer_build (every model here): validators are built on first validation, not on import; `clasp
    # validate plan.clasp` and a cached task library never build them (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)


class BetweenPoint(_Strict):
    between: tuple[str, str, float] = Field(
        description="[first descriptor, second descriptor, fraction 0..1]"
    )

    @field_validator("between")
    @classmethod
    def _fraction(cls, value: tuple[str, str, float]) -> tuple[str, str, float]:
        if not 0.0 <= value[2] <= 1.0:
            raise ValueError(f"fraction {value[2]} is outside [0, 1]")
        return value


PointRef = str | BetweenPoint  # a descriptor of the flat garment, or a point between two


class FoldLine(_Strict):
    """A fold: the line through two points, and a point on the side that moves over it."""

    through: tuple[PointRef, PointRef] = Field(description="Two points the fold line passes through.")
    moving: PointRef = Field(description="A point on the side of the line that is folded over.")
    shift: float = Field(
        0.0,
        description="Metres to move the line toward the moving side (a margin m left uncovered is m/2).",
    )


class FoldCriterion(_Strict):
    criterion: Literal["fold"] = "fold"
    folds: list[FoldLine] = Field(min_length=1, description="Applied in order to the flat garment.")
    threshold: float = Field(0.06, gt=0, description="Success when the normalised fold error is below.")
    symmetric: bool = Field(True, description="Also accept the mirror image (symmetric garments).")


class FlattenCriterion(_Strict):
    criterion: Literal["flatten"] = "flatten"
    threshold: float = Field(0.9, gt=0, le=1.5, description="Success when normalised coverage reaches it.")


class HangCriterion(_Strict):
    criterion: Literal["hang"] = "hang"
    clearance: float = Field(0.01, ge=0, description="Every particle at least this high above the table, m.")
    settle_time: float = Field(2.0, ge=0, description="Seconds the garment hangs still before judging.")


class PlaceCriterion(_Strict):
    criterion: Literal["place"] = "place"
    min_floor_coverage: float = Field(
        0.5, ge=0, le=1, description="Coverage of the garment's flat area that must lie on the box floor."
    )
    max_height: float = Field(0.08, gt=0, description="Highest particle above the box floor, m.")
    settle_time: float = Field(1.0, ge=0)


SuccessCriterion = Annotated[
    FoldCriterion | FlattenCriterion | HangCriterion | PlaceCriterion, Field(discriminator="criterion")
]


class TaskSpec(_Strict):
    """One benchmark task, written by hand in tasks/<id>.yaml."""

    id: str = Field(description="<family>-<garment>[-suffix], e.g. fold-towel-diagonal; the file's name.")
    family: Literal["fold", "flatten", "hang", "place"]
    garment: GarmentName = Field(description=category_list())
    split: Literal["seen", "unseen"] = Field(
        description="seen: its example plan may be shown to planners; unseen: never."
    )
    requirement: Literal["direction", "position", "times"] | None = Field(
        None, description="For unseen-requirement folding tasks: what is new about the requirement."
    )
    description: str | None = None
    instructions: list[str] = Field(min_length=1, description="Phrasings of the instruction.")
    scene: SceneSpec = Field(default_factory=SceneSpec)
    initial_state: Literal["flat", "rotated", "crumpled"] = Field(
        "flat",
        description=(
            "How the garment starts, drawn from the trial's seed: flat (the canonical pose, shifted up to"
            " 5 cm and turned up to 15 degrees), rotated (any yaw, anywhere in view) or crumpled (a rotated"
            " garment picked up and dropped once or twice)."
        ),
    )
    success: SuccessCriterion
    max_steps: int = Field(12, ge=1, description="Step budget for a plan.")
    loop: LoopPolicy | None = Field(
        None, description="Closed-loop settings that differ from the family's defaults (docs/loop.md)."
    )
    example_plan: list[dict[str, Any] | str] = Field(
        min_length=1, description="Steps in the YAML plan form (garment taken from the task)."
    )

    @model_validator(mode="after")
    def _consistent(self) -> TaskSpec:
        if not TASK_ID.fullmatch(self.id):
            raise ValueError(
                f"id {self.id!r} must look like <family>-<garment>[-suffix], e.g. fold-towel-diagonal"
            )
        family, garment = self.id.split("-")[:2]
        if family != self.family or garment != self.garment:
            raise ValueError(
                f"id {self.id!r} does not match family {self.family!r} and garment {self.garment!r}"
            )
        needs = {"hang": "hanger", "place": "box"}.get(self.family)
        if needs and getattr(self.scene, needs) is None:
            raise ValueError(f"a {self.family} task needs a {needs} in its scene")
        expected = {"fold": "fold", "flatten": "flatten", "hang": "hang", "place": "place"}[self.family]
        if self.success.criterion != expected:
            raise ValueError(f"a {self.family} task is judged by the {expected} criterion")
        return self

    def point_refs(self) -> list[str]:
        """Descriptors the success criterion mentions (for checking them against the ontology)."""
        refs: list[str] = []
        if isinstance(self.success, FoldCriterion):
            for fold in self.success.folds:
                for point in (*fold.through, fold.moving):
                    refs += [point] if isinstance(point, str) else list(point.between[:2])
        return refs

    def descriptors(self) -> tuple[str, ...]:
        return DESCRIPTORS[self.garment]
