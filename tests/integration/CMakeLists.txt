# tests/integration: the homing service on the simulator, lock-step (deterministic, no timing).
ssl_add_test(ssl_homing_service_test
  SOURCES homing_service_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)

# Its own executable: it replaces the global operator new.
ssl_add_test(ssl_homing_service_alloc_test
  SOURCES homing_service_alloc_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)
target_include_directories(ssl_homing_service_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The service's threads for real (what CI runs under ThreadSanitizer: label tsan).
ssl_add_test(ssl_homing_service_threads_test
  SOURCES homing_service_threads_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS tsan)
