ssl_add_test(ssl_camera_model_test SOURCES camera_model_test.cpp LIBS ssl::geometry LABELS unit)
ssl_add_test(ssl_p3p_test SOURCES p3p_test.cpp LIBS ssl::geometry LABELS unit)
ssl_add_test(ssl_landmark_pose_test SOURCES landmark_pose_test.cpp
  LIBS ssl::geometry ssl::detect ssl::render ssl_test_render_cases LABELS unit)
# The rendered frames through the detector: label quality (minutes under qemu and ASan).
ssl_add_test(ssl_landmark_pose_rendered_test SOURCES landmark_pose_rendered_test.cpp
  LIBS ssl::geometry ssl::detect ssl::render ssl_test_render_cases LABELS quality)
ssl_add_test(ssl_circle_pose_test SOURCES circle_pose_test.cpp
  LIBS ssl::geometry ssl::detect ssl::render ssl_test_render_cases LABELS unit)
