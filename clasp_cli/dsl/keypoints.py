"""The one keypoints JSON format every command reads and writes.

{"garment": "tshirt", "image_size": [224, 224],
 "keypoints": {"left sleeve": {"u": 40.5, "v": 61.0, "visible": true, "score": 0.97}, ...}}
u is the column and v the row, in pixels of an image of image_size = [width, height].
"""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, PositiveInt, model_validator

from clasp_cli.dsl.types import GarmentName
from clasp_cli.garments.ontology import DESCRIPTORS, canonical_descriptor

MAX_KEYPOINTS_BYTES = 1_000_000  # a keypoints file lists a few dozen descriptors; far below this


class Keypoint(BaseModel):
    # defer_build (every model here): validators are built on first validation, not on import; a command
    # that reads no keypoints file never builds them (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)

    # Finite, and within a wide margin of any image (a keypoint may lie a little outside the view): a
    # coordinate such as 1e300 is a broken file, and it made `clasp plan` compute a wrong plan.
    u: float = Field(allow_inf_nan=False, ge=-1e5, le=1e5, description="Column in pixels (0 = left edge).")
    v: float = Field(allow_inf_nan=False, ge=-1e5, le=1e5, description="Row in pixels (0 = top edge).")
    visible: bool = Field(True, description="False when another layer of cloth covers the point.")
    score: float | None = Field(
        None,
        ge=0,
        le=1,
        description="Detector confidence in [0, 1]: from a calibrated checkpoint (the shipped one), the "
        "probability that the keypoint lies within the calibration's radius (8 px at 224 x 224) of the "
        "truth; otherwise the raw heatmap peak.",
    )


class KeypointSet(BaseModel):
    model_config = ConfigDict(extra="forbid", defer_build=True)

    garment: GarmentName = Field(description="Garment category (aliases accepted, stored canonical).")
    image_size: tuple[PositiveInt, PositiveInt] = Field(
        (224, 224), description="[width, height] of the image in pixels."
    )
    # not `dict`: a builtin factory's signature costs the first model build 2.5 ms (models.Step.args)
    keypoints: dict[str, Keypoint] = Field(default_factory=lambda: {})

    @model_validator(mode="after")
    def _descriptors(self) -> KeypointSet:
        renamed: dict[str, Keypoint] = {}
        for name, point in self.keypoints.items():
            canonical = canonical_descriptor(self.garment, name)
            if canonical is None:  # located at its key, as a field error would be
                from pydantic_core import InitErrorDetails, PydanticCustomError, ValidationError

                error = PydanticCustomError(
                    "unknown_keypoint",
                    "'{name}' is not a keypoint of {garment}",
                    {"name": name, "garment": self.garment},
                )
                raise ValidationError.from_exception_data(
                    type(self).__name__, [InitErrorDetails(type=error, loc=("keypoints", name), input=name)]
                )
            renamed[canonical] = point
        self.keypoints = renamed
        return self

    def visible_names(self) -> list[str]:
        """Visible descriptors, in the ontology's order."""
        return [n for n in DESCRIPTORS[self.garment] if n in self.keypoints and self.keypoints[n].visible]

    def to_json(self) -> str:
        return json.dumps(self.model_dump(mode="json", exclude_none=True), indent=2) + "\n"

    @classmethod
    def load(cls, path: str | Path) -> KeypointSet:
        from clasp_cli.io_utils import read_bounded

        return cls.model_validate_json(read_bounded(path, MAX_KEYPOINTS_BYTES))
