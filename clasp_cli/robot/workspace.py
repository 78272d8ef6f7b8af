"""The robot's workspace file: where the table, the camera, the arms and the receptacles are.

Validated like task files (pydantic, located errors: `clasp validate workspace.yaml`). Frames:
- `base`: the robot's base frame (`frame`, e.g. base_link); trajectories are exported in it.
- `table`: the task frame every plan and primitive works in (metres, z up, table top at z = 0, the robot
  at -y facing +y: clasp_cli/dsl/scene.py), placed in the base frame by `table`.
- the camera's optical frame (OpenCV: x right, y down, z forward), placed in the base frame by
  `camera.to_base`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from clasp_cli.dsl.arms import HOME
from clasp_cli.dsl.scene import BoxSpec, HangerSpec, SceneSpec

Vec3 = tuple[float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Pose(_Strict):
    """A rigid transform: a translation and one rotation form (a quaternion, roll-pitch-yaw, or a matrix)."""

    translation: Vec3 = Field((0.0, 0.0, 0.0), description="x, y, z in metres.")
    rotation: tuple[float, float, float, float] | None = Field(
        None, description="Unit quaternion (x, y, z, w), ROS's order."
    )
    rpy_deg: Vec3 | None = Field(None, description="Fixed-axis roll, pitch, yaw in degrees (as URDF).")
    matrix: list[list[float]] | None = Field(
        None, description="4x4 row-major homogeneous matrix (then leave translation out)."
    )

    @model_validator(mode="after")
    def _one_rotation(self) -> Pose:
        given = [name for name in ("rotation", "rpy_deg", "matrix") if getattr(self, name) is not None]
        if len(given) > 1:
            raise ValueError(f"give one rotation form, not {' and '.join(given)}")
        if self.matrix is not None and tuple(self.translation) != (0.0, 0.0, 0.0):
            raise ValueError("a matrix already holds the translation: leave translation out")
        self.transform()  # a non-rigid matrix or a non-unit quaternion is an error here, located
        return self

    def transform(self) -> np.ndarray:
        from clasp_cli.robot.transforms import check_rigid, make_transform, quaternion_matrix, rpy_matrix

        if self.matrix is not None:
            return check_rigid(np.array(self.matrix, dtype=float), "matrix")
        if self.rotation is not None:
            rotation = quaternion_matrix(self.rotation)
        elif self.rpy_deg is not None:
            rotation = rpy_matrix(*(math.radians(a) for a in self.rpy_deg))
        else:
            rotation = np.eye(3)
        return make_transform(rotation, self.translation)


class TablePlacement(_Strict):
    """Where the task frame lies in the robot's base frame: the table is level, so a point and a yaw."""

    origin: Vec3 = Field(
        (0.0, 0.0, 0.0), description="The task frame's origin (the table point under the camera) in base, m."
    )
    yaw_deg: float = Field(0.0, description="Rotation of the task frame about base z, degrees.")

    def transform(self) -> np.ndarray:
        from clasp_cli.robot.transforms import make_transform, yaw_matrix

        return make_transform(yaw_matrix(math.radians(self.yaw_deg)), self.origin)


class CameraPlacement(_Strict):
    """The depth camera (both may also be given on the command line, which wins)."""

    info: str | None = Field(
        None, description="A ROS CameraInfo YAML (path relative to this file) with the intrinsics."
    )
    intrinsics: tuple[float, float, float, float] | None = Field(
        None, description="fx, fy, cx, cy in pixels."
    )
    to_base: Pose | None = Field(None, description="The camera's optical frame in the base frame.")


class ArmMount(_Strict):
    """One arm: its robot description and where its base stands in the robot's base frame."""

    model: Literal["panda"] = Field("panda", description="Robot description (panda: pybullet_data's Franka).")
    base: Pose = Field(default_factory=Pose, description="The arm's base link in the robot's base frame.")
    home: Vec3 | None = Field(None, description="Where its gripper waits, in the task frame (m).")


def _default_arms() -> dict[str, ArmMount]:
    """Two Pandas on the table 0.55 m either side of the garment's centre, facing each other: the
    mounting that played the most of the shipped tasks' example plans of those tried
    (benchmarks/robot_reach.py; docs/robot.md, "What two Pandas beside the table reach")."""
    return {
        "left": ArmMount(base=Pose(translation=(-0.55, 0.0, 0.0), rpy_deg=(0, 0, 0.0))),
        "right": ArmMount(base=Pose(translation=(0.55, 0.0, 0.0), rpy_deg=(0, 0, 180.0))),
    }


class Workspace(_Strict):
    """What `clasp execute` needs to know of the real cell besides the depth frame."""

    frame: str = Field("base_link", description="Name of the robot's base frame (frame_id of the exports).")
    table: TablePlacement = Field(default_factory=TablePlacement)
    camera: CameraPlacement = Field(default_factory=CameraPlacement)
    arms: dict[Literal["left", "right"], ArmMount] = Field(
        default_factory=_default_arms, description="The two arms, by the name plans use for them."
    )
    hanger: HangerSpec | None = Field(
        default_factory=lambda: HangerSpec(position=(0.0, 0.42, 0.55), length=0.8),
        description="A hanger bar, in the task frame (null: the cell has none).",
    )
    box: BoxSpec | None = Field(
        default_factory=lambda: BoxSpec(position=(0.0, 0.58), inner_size=(0.62, 0.58), wall_height=0.10),
        description="An open box, in the task frame (null: the cell has none).",
    )
    max_tool_tilt_deg: float = Field(
        45.0, ge=0.0, le=75.0,
        description="How far a gripper may lean from pointing straight down at the table, degrees: near "
        "the edge of an arm's reach the fingers lean outward so the wrist stays within reach (0: always "
        "straight down).",
    )  # fmt: skip
    max_lifted_tilt_deg: float = Field(
        85.0, ge=0.0, le=90.0,
        description="The same 0.5 m or more above the table (growing from max_tool_tilt_deg at 0.2 m): "
        "lifted, the hand has no table to touch, and the lifts over a hanger bar or a box wall (up to "
        "0.95 m) need the lean: the fingers point out nearly level there.",
    )  # fmt: skip
    primitive_parameters: dict[str, dict[str, float]] = Field(
        default_factory=lambda: {"moveto": {"max_carry_height": 0.95, "hang_clearance_ratio": 0.0}},
        description="Primitive parameters (primitives/*.yaml) this cell plays with instead of the "
        "simulator's, by primitive and parameter name; those not named keep the simulator's values, and a "
        "file without this key gets the built-in cell's. The built-in cell's two Pandas lift no higher than "
        "0.95 m and cross the hanger bar only 6 cm beyond it (hang_clearance): the simulator's 0.99 m, "
        "and carrying long garments further beyond the bar, are out of their reach over the bar's far side.",
    )  # fmt: skip
    control_rate_hz: float = Field(120.0, gt=0, le=2000, description="Trajectory samples per second.")
    clearance_m: float = Field(
        0.004, gt=0, le=0.05, description="Depth closer than the table by more than this is cloth (mm noise)."
    )

    @field_validator("primitive_parameters")
    @classmethod
    def _known_parameters(cls, value: dict[str, dict[str, float]]) -> dict[str, dict[str, float]]:
        from clasp_cli.dsl.primitive_spec import default_primitives

        default_primitives().with_parameters(value)  # names a primitive or parameter it lacks: ValueError
        return value

    @model_validator(mode="after")
    def _both_arms(self) -> Workspace:
        missing = [arm for arm in ("left", "right") if arm not in self.arms]
        if missing:
            raise ValueError(f"arms: {' and '.join(missing)} missing; plans use both arms by name")
        return self

    def primitives(self):
        """The primitive library with this cell's limits in place of the simulator's."""
        from clasp_cli.dsl.primitive_spec import default_primitives

        return default_primitives().with_parameters(self.primitive_parameters)

    def mounts(self):
        """Per arm: (robot description, its base's pose in the base frame), for robot/kinematics.py."""
        from clasp_cli.robot.kinematics import ARM_MODELS

        return {arm: (ARM_MODELS[m.model], m.base.transform()) for arm, m in self.arms.items()}

    def dual_arm(self):
        """The two arms' kinematics (robot/kinematics.py DualArm) as this workspace mounts them."""
        from clasp_cli.robot.kinematics import DualArm

        return DualArm(self.mounts(), self.max_tool_tilt_deg, self.max_lifted_tilt_deg)

    def robot_name(self) -> str:
        """The arm model(s) the joint names belong to (a joint trajectory's `robot`), e.g. panda."""
        return "+".join(sorted({mount.model for mount in self.arms.values()}))

    def base_from_table(self) -> np.ndarray:
        return self.table.transform()

    def scene(self) -> SceneSpec:
        return SceneSpec(hanger=self.hanger, box=self.box)

    def home(self) -> dict[str, np.ndarray]:
        return {
            arm: np.array(mount.home if mount.home is not None else HOME[arm], dtype=float)
            for arm, mount in self.arms.items()
        }


# Keys only a workspace file has (plans and task files have none of them): how `clasp validate` knows one.
WORKSPACE_KEYS = frozenset(
    {"frame", "table", "camera", "arms", "control_rate_hz", "clearance_m", "primitive_parameters"}
)


def is_workspace_data(data) -> bool:
    return isinstance(data, dict) and bool(WORKSPACE_KEYS & set(data)) and not {"steps", "family"} & set(data)


def workspace_diagnostics(doc) -> list:
    """Located diagnostics of a parsed workspace document (clasp_cli/dsl/yaml_source.YamlDocument)."""
    from pydantic import ValidationError

    from clasp_cli.dsl.yaml_source import validation_diagnostics

    try:
        Workspace.model_validate(doc.data)
    except ValidationError as exc:
        return validation_diagnostics(doc, exc)
    return []


def load_workspace(path: str | Path | None) -> tuple[Workspace, Path | None]:
    """The workspace file (DslError with located diagnostics), or the default workspace for None."""
    if path is None:
        return Workspace(), None
    from clasp_cli.dsl.yaml_source import load_yaml_model

    return load_yaml_model(path, Workspace), Path(path)
