# ssl::control: the homing controller (states, PIDs, thruster allocation, failsafes), the target
# identification gate in front of it and the IMU attitude as it reads it. Pure:
# time is passed in, nothing is allocated per step.
add_library(ssl_control
  pid.cpp
  thruster_allocator.cpp
  failsafe.cpp
  depth_stuck_monitor.cpp
  controller_config.cpp
  current_observer.cpp
  homing_controller.cpp
  target_identification.cpp
  euler_attitude.cpp
  tunable_param.cpp
)
add_library(ssl::control ALIAS ssl_control)
target_include_directories(ssl_control PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_control PUBLIC ssl::base Eigen3::Eigen PRIVATE ssl::warnings)
