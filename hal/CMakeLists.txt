# hal/: what the core and the app see of the hardware, in three libraries (pure code: standard
# library, ssl::base and core/rt's lock-free handoffs only, no OS headers, no threads; time
# passed in):
#   ssl::hal      - the interfaces and value types (Camera, CanBus, Gpio*, Clock, CanFrame, ...),
#                   the GPIO debouncer, RxCheck tables, candump -l logs, the cameras' FramePool;
#   ssl::dronecan - the DroneCAN (UAVCAN v0) transport, node and messages (hal/dronecan/);
#   ssl::vehicle  - the vehicle's devices on those: thrusters, IMU, depth, collision sensor,
#                   kill switch, leak sensor, lights (hal/vehicle/);
# and the mocks (hal/mock/). Split so that the interface layer reads in one sitting, and a
# program that needs only the interfaces (a driver) does not link the protocol.
add_library(ssl_hal
  src/candump_log.cpp
  src/frame_pool.cpp
  src/gpio_debouncer.cpp
  src/rx_check.cpp
)
add_library(ssl::hal ALIAS ssl_hal)
target_include_directories(ssl_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_hal PUBLIC ssl::base ssl::rt PRIVATE ssl::warnings)
target_compile_features(ssl_hal PUBLIC cxx_std_20)

add_subdirectory(dronecan)
add_subdirectory(vehicle)
add_subdirectory(mock)
