# tests/unit/control: PID, thruster allocation, failsafes, the homing state machine (with a
# small plant closing the loop), and a no-allocation check of the controller's step.
ssl_add_test(ssl_control_test
  SOURCES pid_test.cpp thruster_allocator_test.cpp
  LIBS ssl::control
  LABELS unit)
