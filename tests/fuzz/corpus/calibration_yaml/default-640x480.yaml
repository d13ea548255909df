# The default camera: ideal 640x480 pinhole, what render::PinholeIntrinsics{} renders with.
# ROS camera_info format (as camera_calibration writes it); load with
# ssl::config::loadCameraInfoYaml, use with `ssl-detect --camera default-640x480.yaml`.
# Pixel (0, 0) is the centre of the top-left pixel, so the principal point of an ideal
# 640x480 camera is (319.5, 239.5).
image_width: 640
image_height: 480
camera_name: default-640x480
# K = [fx 0 cx; 0 fy cy; 0 0 1], row-major, pixels.
camera_matrix:
  rows: 3
  cols: 3
  data: [500.0, 0.0, 319.5, 0.0, 500.0, 239.5, 0.0, 0.0, 1.0]
# plumb_bob: k1, k2, t1, t2, k3 (all zero: no distortion).
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
# Monocular camera: no rectification.
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
# P = K [I | 0].
projection_matrix:
  rows: 3
  cols: 4
  data: [500.0, 0.0, 319.5, 0.0, 0.0, 500.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
