# auv-homing: the homing service (app/auv_homing). ssl_homing_service holds everything but
# main() so the integration tests can link it.
find_package(Threads REQUIRED)
add_library(ssl_homing_service
  homing_service.cpp
  service_runner.cpp
  sim_params.cpp
)
add_library(ssl::homing_service ALIAS ssl_homing_service)
target_include_directories(ssl_homing_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssl_homing_service
  PUBLIC ssl::ssl ssl::geometry ssl::tracking ssl::control ssl::rt ssl::hal ssl::sim_hal ssl::sim
  PRIVATE ssl::config Threads::Threads ssl::warnings)

add_executable(auv-homing main.cpp)
target_link_libraries(auv-homing PRIVATE ssl::homing_service ssl::hal_mock ssl::sim_io
  Threads::Threads ssl::warnings)
target_compile_definitions(auv-homing PRIVATE SSL_VERSION="${PROJECT_VERSION}"
  SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
