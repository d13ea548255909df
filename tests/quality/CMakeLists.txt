# tests/quality: detection acceptance figures on rendered targets and real photographs.
ssl_add_test(ssl_detection_quality_test
  SOURCES detection_quality_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases
  LABELS quality)
ssl_add_test(ssl_negatives_test
  SOURCES negatives_test.cpp
  LIBS ssl::detect ssl::io
  LABELS quality)
# The detector's outlines as circle poses, and their shape error (issue 14).
ssl_add_test(ssl_circle_pose_quality_test
  SOURCES circle_pose_quality_test.cpp
  LIBS ssl::geometry ssl::detect ssl::render ssl_test_render_cases
  LABELS quality)
# The ablation measures what each part of the detector buys (same code paths as the tests
# above): its own label, kept out of the sanitizer run, where it takes ~8 minutes.
ssl_add_test(ssl_ablation_test
  SOURCES ablation_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases
  LABELS ablation)
