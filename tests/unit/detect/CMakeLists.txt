find_package(Threads REQUIRED)
ssl_add_test(ssl_kernel_test SOURCES match_kernel_test.cpp LIBS ssl::detect LABELS unit)
ssl_add_test(ssl_kernel_paths_test SOURCES kernel_paths_test.cpp LIBS ssl::detect LABELS unit)
ssl_add_test(ssl_peaks_test SOURCES peaks_test.cpp LIBS ssl::detect LABELS unit)
# The tests below render targets and use the projection helpers of tests/support/render_cases.
ssl_add_test(ssl_radius_estimator_test
  SOURCES radius_estimator_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases
  LABELS unit)
ssl_add_test(ssl_role_assigner_test
  SOURCES role_assigner_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases
  LABELS unit)
ssl_add_test(ssl_detector_test SOURCES detector_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases Threads::Threads
  LABELS unit)
# Replaces the global operator new to count allocations: must be its own executable.
ssl_add_test(ssl_detector_alloc_test
  SOURCES detector_alloc_test.cpp
  LIBS ssl::detect ssl::render ssl_test_render_cases
  LABELS unit)
