# A calibration in the exact layout ROS camera_calibration writes (ost.yaml) for a
# 640x480 camera with barrel distortion. Illustrative values (typical of a small board
# camera behind a flat port), not the calibration of a particular camera: calibrate yours
# (README, "Deploying to the vehicle") and point the configuration at its file.
image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [612.43188, 0.00000, 321.80374, 0.00000, 611.90452, 236.49711, 0.00000, 0.00000, 1.00000]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.291274, 0.094157, 0.000721, -0.000453, 0.000000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.00000, 0.00000, 0.00000, 0.00000, 1.00000, 0.00000, 0.00000, 0.00000, 1.00000]
projection_matrix:
  rows: 3
  cols: 4
  data: [528.08264, 0.00000, 322.74817, 0.00000, 0.00000, 571.36194, 236.09158, 0.00000, 0.00000, 0.00000, 1.00000, 0.00000]
