"""Motion layer: waypoints -> geometric path -> TOPP-RA timing -> synchronised samples -> export.

Works on paths of any dimension: the Cartesian gripper positions used today, or joint positions of
a future joint-space (IK) model. No pybullet, no torch. See docs/motion.md.
"""

from clasp_cli.motion.dual_arm import (
    GRIPPER_ACTIONS,
    ArmPlan,
    GripperAction,
    GripperEvent,
    plan_step,
    synchronise,
    synchronise_trajectories,
)
from clasp_cli.motion.errors import InfeasibleMotion
from clasp_cli.motion.export import (
    FORMAT,
    TrajectoryFileError,
    export_trajectory,
    load_trajectory,
    trajectory_document,
)
from clasp_cli.motion.limits import MotionLimits
from clasp_cli.motion.path import PATH_MODES, GeometricPath, PathMode, dedupe_waypoints, make_path
from clasp_cli.motion.timing import time_parameterize
from clasp_cli.motion.trajectory import Trajectory, steps_for

__all__ = [
    "FORMAT",
    "GRIPPER_ACTIONS",
    "PATH_MODES",
    "ArmPlan",
    "GeometricPath",
    "GripperAction",
    "GripperEvent",
    "InfeasibleMotion",
    "MotionLimits",
    "PathMode",
    "Trajectory",
    "TrajectoryFileError",
    "dedupe_waypoints",
    "export_trajectory",
    "load_trajectory",
    "make_path",
    "plan_step",
    "steps_for",
    "synchronise",
    "synchronise_trajectories",
    "time_parameterize",
    "trajectory_document",
]
