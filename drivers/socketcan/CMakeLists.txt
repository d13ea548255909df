# ssl::socketcan: hal::CanBus on a Linux raw CAN socket.
add_library(ssl_socketcan
  src/can_error_report.cpp
  src/socketcan_bus.cpp
)
add_library(ssl::socketcan ALIAS ssl_socketcan)
target_include_directories(ssl_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_socketcan PUBLIC ssl::hal ssl::base ssl::driver_support
  PRIVATE ssl::warnings)
