"""Scene descriptions, as task files declare them: the table, and optionally a hanger and an open box.

World frame: metres, z up, table top at z = 0; the camera looks straight down at the origin; image u runs
along +x and image v along -y, so the garment's opening (collar, waist) toward the image top points to +y.
"""

from __future__ import annotations

from typing import ClassVar

from pydantic import BaseModel, ConfigDict, Field

from clasp_cli.dsl.arms import BOX_FLOOR_THICKNESS


class _Strict(BaseModel):
    # defer_build (every model here): validators are built on first validation, not on import (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)


class HangerSpec(_Strict):
    """A horizontal bar the garment is hung over."""

    position: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.45), description="Centre of the bar in metres (x, y, z); z is its height over the table."
    )
    yaw_deg: float = Field(0.0, description="Bar direction about the vertical axis, degrees from +x.")
    length: float = Field(0.7, gt=0, description="Bar length in metres.")
    radius: float = Field(0.01, gt=0, description="Bar radius in metres.")


class BoxSpec(_Strict):
    """An open box standing on the table: a floor and four walls."""

    position: tuple[float, float] = Field(
        (0.0, 0.0), description="Centre of the box floor on the table (x, y), m."
    )
    yaw_deg: float = Field(0.0, description="Box rotation about the vertical axis, degrees.")
    inner_size: tuple[float, float] = Field((0.45, 0.45), description="Inside width and depth (x, y), m.")
    wall_height: float = Field(0.12, gt=0, description="Wall height in metres.")
    wall_thickness: float = Field(
        0.04, gt=0, description="Wall thickness, m. Thin walls (1 cm) let cloth nodes end up inside them."
    )

    FLOOR_THICKNESS: ClassVar[float] = BOX_FLOOR_THICKNESS


class SceneSpec(_Strict):
    """What stands on the table besides the garment."""

    table: bool = Field(True, description="The table plane at z = 0 (always present in simulation).")
    hanger: HangerSpec | None = Field(None, description="A hanger bar, for hanging tasks.")
    box: BoxSpec | None = Field(None, description="An open box, for placing tasks.")

    def floor_z(self) -> float:
        """Height of the surface cloth rests on: the box floor's top, else the table (0)."""
        return BoxSpec.FLOOR_THICKNESS if self.box is not None else 0.0

    def receptacles(self) -> tuple[str, ...]:
        """Names a plan may use as moveto targets in this scene."""
        return tuple(name for name in ("hanger", "box") if getattr(self, name) is not None)


RECEPTACLES: tuple[str, ...] = ("hanger", "box")  # the scene objects a plan may name as targets
