# sim/: the simulated world (vehicle physics, water, target, sensors, camera). ssl::sim is pure
# (standard library, Eigen and core only: no I/O, no clock, deterministic for a seed);
# ssl::sim_io (sim/io) loads its YAML files and paces it against real time; ssl::sim_hal
# (sim/hal) puts it behind the HAL interfaces (DroneCAN nodes on a virtual bus, a camera).
add_library(ssl_sim
  src/random.cpp
  src/vehicle_params.cpp
  src/vehicle_model.cpp
  src/water_current.cpp
  src/sensors.cpp
  src/target_track.cpp
  src/sim_camera.cpp
  src/sim_world.cpp
)
add_library(ssl::sim ALIAS ssl_sim)
target_include_directories(ssl_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_sim PUBLIC ssl::render ssl::ssl ssl::base Eigen3::Eigen
  PRIVATE ssl::warnings)

add_subdirectory(io)
add_subdirectory(hal)
