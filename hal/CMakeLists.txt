# ssl::hal: hardware interfaces and value types, the DroneCAN protocol, vehicle devices, mocks.
# Pure code: standard library only (and ssl::base), no OS headers, no threads.
add_library(ssl_hal
  src/candump_log.cpp
  src/gpio_debouncer.cpp
  src/dronecan/bit_stream.cpp
  src/dronecan/float16.cpp
  src/dronecan/transfer_encoder.cpp
  src/dronecan/transfer_receiver.cpp
  src/dronecan/msg/ahrs.cpp
  src/dronecan/msg/air_data.cpp
  src/dronecan/msg/esc.cpp
  src/dronecan/msg/protocol.cpp
  src/dronecan/node.cpp
  src/dronecan/node_monitor.cpp
  src/rx_check.cpp
  src/vehicle/collision_sensor.cpp
  src/vehicle/depth_sensor.cpp
  src/vehicle/gpio_devices.cpp
  src/vehicle/imu.cpp
  src/vehicle/thrusters.cpp
)
add_library(ssl::hal ALIAS ssl_hal)
target_include_directories(ssl_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_hal PUBLIC ssl::base PRIVATE ssl::warnings)
target_compile_features(ssl_hal PUBLIC cxx_std_20)

add_subdirectory(mock)
