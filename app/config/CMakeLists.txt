# ssl::config: YAML configuration loaders (target description, camera calibration and model,
# extrinsics, controller) and the start-up check of their files' ownership and permissions.
# They read YAML with ssl::yaml, privately: their headers do not include yaml-cpp.
add_library(ssl_config
  target_yaml.cpp
  camera_info_yaml.cpp
  camera_model_from_info.cpp
  extrinsics_yaml.cpp
  controller_yaml.cpp
  file_security.cpp
  tuning_file.cpp
)
add_library(ssl::config ALIAS ssl_config)
target_include_directories(ssl_config PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_config PUBLIC ssl::target ssl::geometry ssl::base ssl::control Eigen3::Eigen
  PRIVATE ssl::yaml ssl::warnings)

# ssl::service_config: auv-homing's configuration file, one reader per section (service/). A
# target of its own because it pulls in the drivers' and the simulator's configuration types,
# the thread policies (ssl::os_support) and the simulator's loaders (ssl::sim_io): ssl-detect
# and ssl-target need none of it.
add_library(ssl_service_config
  service_config.cpp
  service/paths.cpp
  service/sim_section.cpp
  service/controller_section.cpp
  service/camera_section.cpp
  service/target_section.cpp
  service/vision_section.cpp
  service/can_section.cpp
  service/gpio_section.cpp
  service/threads_section.cpp
  service/tracker_section.cpp
  service/telemetry_section.cpp
)
add_library(ssl::service_config ALIAS ssl_service_config)
target_link_libraries(ssl_service_config
  PUBLIC ssl::config ssl::control ssl::tracking ssl::geometry ssl::hal ssl::vehicle ssl::sim ssl::gpiod
         ssl::detect
         ssl::socketcan ssl::v4l2 ssl::os_support ssl::target ssl::base Eigen3::Eigen
  PRIVATE ssl::sim_io ssl::yaml ssl::warnings)
