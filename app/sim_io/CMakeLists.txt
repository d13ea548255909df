# ssl::sim_io: what the application adds to the simulator (ssl::sim stays pure): reading its
# vehicle and world files (ssl::yaml, so errors read FILE:LINE: field: message; a world's
# target and background image files) and pacing the lock-step world against the wall clock.
add_library(ssl_sim_io
  sim_yaml.cpp
  real_time_pacer.cpp
)
add_library(ssl::sim_io ALIAS ssl_sim_io)
target_include_directories(ssl_sim_io PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_sim_io PUBLIC ssl::sim ssl::base
  PRIVATE ssl::config ssl::io ssl::yaml ssl::warnings)
