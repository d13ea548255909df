# tests/integration: the homing service on the simulator, lock-step (deterministic, no timing).
ssl_add_test(ssl_homing_service_test
  SOURCES homing_service_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)
