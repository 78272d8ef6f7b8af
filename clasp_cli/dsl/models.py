"""The plan model: one pydantic model behind both surface forms (.clasp text and .yaml).

A Plan is a garment and an ordered list of Steps; a Step is a primitive name and its arguments. Which
primitives exist and what they accept is data (primitives/*.yaml, see primitive_spec.py); the semantic
checker (checker.py) enforces it. Source positions ride along as private attributes, so they never take
part in equality: text -> model -> YAML -> model compares equal.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

from clasp_cli.dsl.arms import ARMS  # noqa: F401 - the plan language's arm names (one definition)
from clasp_cli.dsl.diagnostics import Span
from clasp_cli.dsl.types import GarmentName
from clasp_cli.garments.ontology import canonical_descriptor, category_list


class _Located(BaseModel):
    """A model that remembers where in a source file it came from, without that affecting equality."""

    # defer_build (every model here): validators are built on first validation, not on import; a command
    # that only unpickles cached tasks never builds them (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)
    _span: Span | None = PrivateAttr(default=None)

    def __eq__(self, other: object) -> bool:
        # pydantic compares private attributes too; source positions must not make two plans differ.
        return type(self) is type(other) and self.__dict__ == other.__dict__

    __hash__ = None  # type: ignore[assignment]


class _Arg(_Located):
    pass


class KeypointArg(_Arg):
    """A semantic keypoint, by its descriptor ("left sleeve")."""

    kind: Literal["keypoint"] = "keypoint"
    name: str = Field(min_length=1)

    @property
    def label(self) -> str:
        return self.name


class BetweenArg(_Arg):
    """The point at `fraction` of the way from keypoint `start` to keypoint `end`."""

    kind: Literal["between"] = "between"
    start: str = Field(min_length=1)
    end: str = Field(min_length=1)
    fraction: float = Field(ge=0.0, le=1.0, description="0 is `start`, 1 is `end`.")

    @property
    def label(self) -> str:
        return f"{self.fraction:g} from {self.start} to {self.end}"


class AcrossArg(_Arg):
    """The mirror image of keypoint `point` across the line through keypoints `start` and `end` (on the
    table): where `point` lands when the garment is folded along that line. "Fold the towel along its
    diagonal" lays "top left" at across("top left", "top right", "bottom left"), which is "bottom right"
    only on a square towel."""

    kind: Literal["across"] = "across"
    point: str = Field(min_length=1)
    start: str = Field(min_length=1)
    end: str = Field(min_length=1)

    @property
    def label(self) -> str:
        return f"{self.point} across {self.start} to {self.end}"


class ReceptacleArg(_Arg):
    """A receptacle of the scene (hanger, box)."""

    kind: Literal["receptacle"] = "receptacle"
    name: str = Field(min_length=1)

    @property
    def label(self) -> str:
        return self.name


class ArmArg(_Arg):
    kind: Literal["arm"] = "arm"
    name: Literal["left", "right"]

    @property
    def label(self) -> str:
        return self.name


class NumberArg(_Arg):
    kind: Literal["number"] = "number"
    value: float

    @property
    def label(self) -> str:
        return f"{self.value:g}"

    @field_validator("value")
    @classmethod
    def _finite(cls, value: float) -> float:
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError("must be a finite number")
        return value


Argument = Annotated[
    KeypointArg | BetweenArg | AcrossArg | ReceptacleArg | ArmArg | NumberArg, Field(discriminator="kind")
]


class Step(_Located):
    primitive: str = Field(min_length=1, description="Primitive name, e.g. grasp (see primitives/).")
    # `lambda: []`, not `list`: pydantic reads a default factory's signature, and a builtin's (parsed from
    # its text signature) compiles the tokenizer's regular expressions: 2.5 ms of the first build (issue 19).
    args: list[Argument] = Field(default_factory=lambda: [])
    _path: str | None = PrivateAttr(default=None)

    def keypoint_names(self) -> list[str]:
        """Every descriptor this step mentions, including those inside between(...) and across(...)."""
        names: list[str] = []
        for arg in self.args:
            if isinstance(arg, KeypointArg):
                names.append(arg.name)
            elif isinstance(arg, BetweenArg):
                names += [arg.start, arg.end]
            elif isinstance(arg, AcrossArg):
                names += [arg.point, arg.start, arg.end]
        return names


class Plan(BaseModel):
    """A plan in the CLASP language."""

    model_config = ConfigDict(extra="forbid", defer_build=True)

    garment: GarmentName = Field(description=f"Garment category: {category_list()} (aliases accepted).")
    instruction: str | None = Field(None, description="The instruction the plan carries out (one line).")
    steps: list[Step] = Field(default_factory=lambda: [])  # not `list`: see Step.args

    @field_validator("instruction")
    @classmethod
    def _one_line(cls, value: str | None) -> str | None:
        if value is None:
            return None
        value = " ".join(value.split())
        return value or None

    @model_validator(mode="after")
    def _canonical_descriptors(self) -> Plan:
        # Store canonical names ("left cuff" -> "left sleeve"); unknown names stay for the checker to report.
        def fix(name: str) -> str:
            return canonical_descriptor(self.garment, name) or name

        for step in self.steps:
            for arg in step.args:
                if isinstance(arg, KeypointArg):
                    arg.name = fix(arg.name)
                elif isinstance(arg, BetweenArg):
                    arg.start, arg.end = fix(arg.start), fix(arg.end)
                elif isinstance(arg, AcrossArg):
                    arg.point, arg.start, arg.end = fix(arg.point), fix(arg.start), fix(arg.end)
        return self
