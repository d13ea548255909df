# ssl::sim_hal: the simulated world behind the HAL interfaces (hal::CanBus with the vehicle's
# DroneCAN nodes, hal::Camera with rendered frames), built on ssl::hal's public API only.
# Standard library only besides its dependencies: no OS headers; waiting in the camera's
# acquire() goes through an injected sleep function.
add_library(ssl_sim_hal
  src/sim_can_network.cpp
  src/sim_vehicle_nodes.cpp
  src/sim_camera_device.cpp
  src/sim_hal.cpp
)
add_library(ssl::sim_hal ALIAS ssl_sim_hal)
target_include_directories(ssl_sim_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_sim_hal PUBLIC ssl::sim ssl::hal ssl::dronecan ssl::rt ssl::base PRIVATE ssl::warnings)
