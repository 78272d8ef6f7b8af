"""The PyBullet cloth world: scenes (table, hanger, box), the garment soft body, two grippers, the
stability guard, and the top-down depth camera with its numpy renderer.

Names are loaded on first use (PEP 562), so `import clasp_cli.sim` costs nothing and the physics worker
(clasp_cli/sim/worker.py) imports only numpy and pybullet. Neither pybullet nor cv2 is imported until a
ClothScene is built or a picture is drawn.
"""

from __future__ import annotations

from clasp_cli.lazy import lazy_getattr

_EXPORTS = {
    "ARMS": "grippers",
    "HOME": "grippers",
    "GraspResult": "grippers",
    "GripperState": "grippers",
    "MoveResult": "grippers",
    "SimStatus": "guard",
    "STATES": "initial",
    "ClothParams": "params",
    "GuardLimits": "params",
    "Workspace": "params",
    "choose_dt": "params",
    "Camera": "camera",
    "depth_to_png": "render",
    "project_keypoints": "render",
    "render_depth": "render",
    "ClothScene": "scene",
    "ExecutionBackend": "protocol",
}

__all__ = sorted(_EXPORTS)

# The physics backend everything uses unless told otherwise (clasp_cli/sim/backends.py lists them); here,
# in the light package module, so command-line defaults can name it without importing an engine.
DEFAULT_BACKEND = "pybullet"


__getattr__ = lazy_getattr(__name__, _EXPORTS)
