"""From a real camera to a real robot: frames, workspace, re-projection, the recorded executor, exports.

Nothing here imports a simulator: `clasp execute` runs detect -> plan -> validate -> primitives -> TOPP-RA
on a depth frame and writes trajectories in the robot's base frame (docs/robot.md).
"""
