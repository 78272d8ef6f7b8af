# A robot cell for `clasp execute` (schema: clasp schema workspace; check it: clasp validate).
# Frames: poses here are in the robot's base frame (`frame`), except the receptacles, which are in the
# task frame (z up, the table top at z = 0, the robot's side of the table toward -y).
frame: base_link
table:                     # where the task frame lies in the base frame (the table is level)
  origin: [0.0, 0.0, 0.0]
  yaw_deg: 0.0
camera:
  info: camera_info.yaml   # relative to this file; or intrinsics: [fx, fy, cx, cy]
  to_base:                 # the camera's optical frame (x right, y down, z forward) in base_link
    translation: [0.0, 0.0, 1.2]
    rotation: [1.0, 0.0, 0.0, 0.0]   # (x, y, z, w): looking straight down
arms:                      # pybullet_data's Franka Panda on the table, either side of the garment, facing each other
  left:
    model: panda
    base: {translation: [-0.55, 0.0, 0.0], rpy_deg: [0, 0, 0]}
  right:
    model: panda
    base: {translation: [0.55, 0.0, 0.0], rpy_deg: [0, 0, 180]}
hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}
box: {position: [0.0, 0.58], inner_size: [0.62, 0.58], wall_height: 0.10, wall_thickness: 0.04}
max_tool_tilt_deg: 45      # how far a hand may lean from straight down at the table, near the edge of reach
max_lifted_tilt_deg: 85    # and lifted 0.5 m or more (from 0.2 m the limit grows): over the bar, into the box
control_rate_hz: 120       # trajectory samples per second
clearance_m: 0.0015        # depth this much above the table is cloth (raise it for a noisy camera)
primitive_parameters:      # primitives/*.yaml values this cell plays with instead of the simulator's
  moveto:
    max_carry_height: 0.95   # the Pandas' reach over the bar's far side (the simulator lifts to 0.99 m)
    hang_clearance_ratio: 0  # cross the bar only hang_clearance (6 cm) beyond it, within their reach
