# ssl::vehicle: the vehicle's devices, each on its DroneCAN messages or GPIO line: Thrusters
# (esc.RawCommand out, esc.Status in), Imu, DepthSensor, CollisionSensor, KillSwitch,
# LeakSensor, Lights. What the service's CAN thread and the simulator's nodes share.
add_library(ssl_vehicle
  src/collision_sensor.cpp
  src/depth_sensor.cpp
  src/gpio_devices.cpp
  src/imu.cpp
  src/thrusters.cpp
)
add_library(ssl::vehicle ALIAS ssl_vehicle)
target_include_directories(ssl_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_vehicle PUBLIC ssl::dronecan ssl::hal ssl::base PRIVATE ssl::warnings)
