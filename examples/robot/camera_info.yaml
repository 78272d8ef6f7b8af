# camera_calibration's format (ROS); `k: [...]` from a CameraInfo message works too
image_width: 224
image_height: 224
camera_name: clasp_example
camera_matrix:
  rows: 3
  cols: 3
  data:
  - 298.6667
  - 0
  - 111.5
  - 0
  - 298.6667
  - 111.5
  - 0
  - 0
  - 1
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data:
  - 0
  - 0
  - 0
  - 0
  - 0
