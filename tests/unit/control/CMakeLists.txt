# tests/unit/control: PID, thruster allocation, failsafes, the current observer, the homing
# state machine (with a small plant closing the loop), the target identification gate, the IMU
# attitude's Euler angles, and a no-allocation check of the controller's step.
ssl_add_test(ssl_control_test
  SOURCES pid_test.cpp thruster_allocator_test.cpp failsafe_test.cpp homing_controller_test.cpp
          depth_stuck_monitor_test.cpp deadline_misses_test.cpp target_identification_test.cpp
          euler_attitude_test.cpp current_observer_test.cpp tunable_param_test.cpp
  LIBS ssl::control
  LABELS unit)
# Replaces operator new and wraps malloc to count allocations: its own executable.
ssl_add_test(ssl_control_alloc_test
  SOURCES homing_controller_alloc_test.cpp
  LIBS ssl::control
  LABELS unit)
target_link_options(ssl_control_alloc_test PRIVATE -Wl,--wrap=malloc)
