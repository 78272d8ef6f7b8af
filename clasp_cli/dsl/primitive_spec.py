"""Primitive specifications: the data in primitives/*.yaml that defines the plan language's vocabulary.

A spec names a primitive, says what arguments it takes (type and arity), what must be held before it
(`requires`) and what it does to what is held (`effect`); the checker is generic over these fields, so a
new primitive file extends the language without code changes in the parser or checker.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from clasp_cli.paths import data_dir

ArgumentType = Literal["keypoint", "target", "number", "arm"]


class ArgumentSpec(BaseModel):
    # defer_build (every model here): validators are built on first validation, not on import; the
    # cached library is unpickled without them (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)

    type: ArgumentType = Field(
        description="keypoint: a descriptor; target: a descriptor, between(...), across(...) or a "
        "receptacle; number: a number (see unit); arm: left or right."
    )
    min: int = Field(0, ge=0, description="Fewest arguments.")
    max: int = Field(0, ge=0, description="Most arguments.")
    match_held: bool = Field(
        False,
        description="The number of arguments must equal the number of held points (a single "
        "receptacle applies to all held points).",
    )
    unit: str | None = Field(None, description="Unit of a number argument at the surface (e.g. deg).")
    range: tuple[float, float] | None = Field(None, description="Allowed [low, high] of a number argument.")

    @model_validator(mode="after")
    def _bounds(self) -> ArgumentSpec:
        if self.max < self.min:
            raise ValueError(f"max ({self.max}) is smaller than min ({self.min})")
        return self


class ParameterSpec(BaseModel):
    model_config = ConfigDict(extra="forbid", defer_build=True)

    default: float
    unit: str = Field(description="SI unit (m, s, deg, 1 for ratios).")
    description: str
    by_family: dict[Literal["fold", "flatten", "hang", "place"], float] = Field(
        default_factory=lambda: {},
        description="Values that differ from the default in a task family (the family's tasks, derived "
        "ones included, use them), e.g. flattening grasps one layer where folds take the stack.",
    )


def unnamed_contact_label(primitive: str, k: int) -> str:
    """The held label of the k-th (from 1) contact of a step that names none (its spec's `holds`)."""
    return f"{primitive} point {k}"


class PrimitiveSpec(BaseModel):
    """One action primitive of the plan language."""

    model_config = ConfigDict(extra="forbid", defer_build=True)

    name: str = Field(pattern=r"^[a-z_][a-z0-9_]*$")
    description: str = Field(description="One or two sentences; the LLM prompt shows it.")
    arguments: ArgumentSpec
    requires: Literal["none", "free_arms", "held", "two_held"] = Field(
        "none",
        description="What must hold before the step: free_arms (one free arm per argument), held "
        "(something held), two_held (both arms hold).",
    )
    effect: Literal["acquire", "release", "keep"] = Field(
        "keep", description="acquire: the arguments become held; release: let go; keep: no change."
    )
    holds: int | None = Field(
        None,
        ge=1,
        le=2,
        description="For a step that acquires without naming its contact points (no arguments): how many "
        "arms it closes on the garment, e.g. grasp_extremes() picks the silhouette's two ends.",
    )
    example: str = Field(description='A call in the text form, e.g. grasp("top left").')
    # not `dict`: a builtin factory's signature costs the first model build 2.5 ms (models.Step.args)
    parameters: dict[str, ParameterSpec] = Field(default_factory=lambda: {})

    def param(self, name: str, family: str | None = None) -> float:
        """The parameter's value; in a task `family` that sets its own (`by_family`), that one."""
        spec = self.parameters[name]
        return next((value for key, value in spec.by_family.items() if key == family), spec.default)

    def arms_used(self, args: int) -> int:
        """How many arms a step of this primitive with `args` arguments closes or needs free."""
        return self.holds if self.holds is not None and args == 0 else args

    def arity_text(self) -> str:
        a = self.arguments
        return str(a.min) if a.min == a.max else f"{a.min} to {a.max}"


class PrimitiveLibrary:
    """All primitive specs, by name."""

    def __init__(self, specs: dict[str, PrimitiveSpec], sources: dict[str, Path] | None = None):
        self.specs = specs
        self.sources = sources or {}

    def __contains__(self, name: str) -> bool:
        return name in self.specs

    def __getitem__(self, name: str) -> PrimitiveSpec:
        return self.specs[name]

    def names(self) -> list[str]:
        return list(self.specs)

    def with_parameters(self, values: dict[str, dict[str, float]]) -> PrimitiveLibrary:
        """A copy in which `values[primitive][parameter]` replaces that parameter's value in every task
        family (a robot cell's own limits, e.g. how high its arms reach)."""
        specs = dict(self.specs)
        for name, changes in values.items():
            if name not in specs:
                raise ValueError(f"no primitive {name!r}; the primitives are {', '.join(specs)}")
            parameters = dict(specs[name].parameters)
            for key, value in changes.items():
                if key not in parameters:
                    known = ", ".join(parameters)
                    raise ValueError(f"{name} has no parameter {key!r}; its parameters are {known}")
                parameters[key] = parameters[key].model_copy(
                    update={"default": float(value), "by_family": {}}
                )
            specs[name] = specs[name].model_copy(update={"parameters": parameters})
        return PrimitiveLibrary(specs, self.sources)

    @classmethod
    def from_dir(cls, folder: Path) -> PrimitiveLibrary:
        # Imported here so that a spec file error is reported through the same loader as any YAML file.
        from clasp_cli.dsl.yaml_source import load_yaml_model

        specs: dict[str, PrimitiveSpec] = {}
        sources: dict[str, Path] = {}
        for path in sorted(folder.glob("*.yaml")):
            spec = load_yaml_model(path, PrimitiveSpec)
            if spec.name != path.stem:
                raise ValueError(f"{path}: primitive name {spec.name!r} differs from the file name")
            specs[spec.name] = spec
            sources[spec.name] = path
        return cls(specs, sources)


@lru_cache(maxsize=1)
def reader_stamp() -> str:
    """The code that turns library files into models: this package's modules and the garment ontology
    (edited, they may read the same files differently), and the versions of pydantic and PyYAML."""
    import pydantic_core
    import yaml
    from pydantic.version import VERSION

    from clasp_cli.cache import code_stamp

    here = Path(__file__).resolve().parent
    sources = [*sorted(here.glob("*.py")), here.parent / "garments" / "ontology.py"]
    return code_stamp(sources, VERSION, pydantic_core.__version__, yaml.__version__)


def primitives_key() -> str:
    """What default_primitives() is a function of: the shipped files and the code reading them."""
    from clasp_cli.cache import digest, files_key

    return digest(files_key([data_dir("primitives")]), reader_stamp())


@lru_cache(maxsize=1)
def default_primitives() -> PrimitiveLibrary:
    """The shipped primitive library (primitives/*.yaml), from the user cache when neither those files
    nor the code reading them changed: parsing nine YAML files with PyYAML's pure-Python parser and
    building the specs' validators took 17 ms of every `clasp validate` (issue 19). The models are
    unpickled as they were validated; their own validators are built only when something validates."""
    from clasp_cli.cache import cached

    return cached("primitives", primitives_key(), lambda: PrimitiveLibrary.from_dir(data_dir("primitives")))
