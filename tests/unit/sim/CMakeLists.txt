# tests/unit/sim: the simulator's physics, sensors, target track, camera and world.
ssl_add_test(ssl_sim_vehicle_test
  SOURCES vehicle_model_test.cpp
  LIBS ssl::sim
  LABELS unit)
