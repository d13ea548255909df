# tests/unit/sim: the simulator's physics, sensors, target track, camera and world.
ssl_add_test(ssl_sim_vehicle_test
  SOURCES vehicle_model_test.cpp
  LIBS ssl::sim
  LABELS unit)

ssl_add_test(ssl_sim_sensors_test
  SOURCES sensors_test.cpp random_test.cpp
  LIBS ssl::sim
  LABELS unit)

ssl_add_test(ssl_sim_target_track_test
  SOURCES target_track_test.cpp
  LIBS ssl::sim
  LABELS unit)

# The camera test runs the detector on the rendered frames.
ssl_add_test(ssl_sim_camera_test
  SOURCES sim_camera_test.cpp
  LIBS ssl::sim ssl::detect
  LABELS unit)

ssl_add_test(ssl_sim_world_test
  SOURCES sim_world_test.cpp
  LIBS ssl::sim
  LABELS unit)

# The simulator behind the HAL, read by hal/vehicle's devices.
ssl_add_test(ssl_sim_hal_test
  SOURCES sim_hal_test.cpp
  LIBS ssl::sim_hal ssl::vehicle
  LABELS unit)

ssl_add_test(ssl_sim_purity_test
  SOURCES sim_purity_test.cpp
  LABELS unit)

# Replaces the global operator new to count allocations: its own executable.
ssl_add_test(ssl_sim_alloc_test
  SOURCES sim_alloc_test.cpp
  LIBS ssl::sim_hal
  LABELS unit)

# A world's vehicle errors (model mismatch): the perturbed vehicle, camera, thrust and gyro.
ssl_add_test(ssl_sim_vehicle_errors_test
  SOURCES vehicle_errors_test.cpp
  LIBS ssl::sim
  LABELS unit)
