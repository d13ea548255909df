# ssl::sim_io: the simulator's YAML loaders (yaml-cpp, with app/config's helpers, so errors
# read FILE:LINE: field: message) and its real-time pacer (the wall clock lives here, never
# in ssl::sim).
add_library(ssl_sim_io
  src/sim_yaml.cpp
  src/real_time_pacer.cpp
)
add_library(ssl::sim_io ALIAS ssl_sim_io)
target_include_directories(ssl_sim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_sim_io PUBLIC ssl::sim ssl::base
  PRIVATE ssl::config ssl::appcommon yaml-cpp ssl::warnings)
