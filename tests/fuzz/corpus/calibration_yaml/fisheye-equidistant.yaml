image_width: 320
image_height: 240
camera_name: fisheye
camera_matrix: {rows: 3, cols: 3, data: [160, 0, 159.5, 0, 160, 119.5, 0, 0, 1]}
distortion_model: equidistant
distortion_coefficients: {rows: 1, cols: 4, data: [0.05, -0.01, 0.002, 0.0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [160, 0, 159.5, 0, 0, 160, 119.5, 0, 0, 0, 1, 0]}
