# sim-bridge: the simulated world on the vehicle's real interfaces (v4l2loopback, SocketCAN,
# gpio-sim), for auv-homing with hal: linux in the kernel-test VM (tests/kernel, issue 18).
# In app/, not sim/: it uses the Linux drivers, and sim/ depends on core and hal only.
add_library(ssl_sim_bridge_support bridge_options.cpp bus_observer.cpp)
target_include_directories(ssl_sim_bridge_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssl_sim_bridge_support PUBLIC ssl::base ssl::dronecan
  PRIVATE ssl::cli ssl::warnings)

add_executable(sim-bridge main.cpp)
target_link_libraries(sim-bridge PRIVATE ssl_sim_bridge_support ssl::sim_hal ssl::sim ssl::control
  ssl::sim_io ssl::v4l2 ssl::socketcan ssl::hal ssl::warnings)
