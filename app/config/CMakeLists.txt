# ssl::config: YAML configuration loaders (target description, camera calibration and model,
# extrinsics, controller) and the start-up check of their files' ownership and permissions.
add_library(ssl_config
  target_yaml.cpp
  camera_info_yaml.cpp
  camera_model_from_info.cpp
  extrinsics_yaml.cpp
  yaml_support.cpp
  controller_yaml.cpp
  file_security.cpp
)
add_library(ssl::config ALIAS ssl_config)
target_include_directories(ssl_config PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_config PUBLIC ssl::ssl ssl::geometry ssl::base ssl::control Eigen3::Eigen
  PRIVATE yaml-cpp ssl::warnings)

# ssl::service_config: auv-homing's configuration file. A target of its own because it pulls in
# the drivers' and the simulator's configuration types and the simulator's loaders (ssl_sim_io
# itself links ssl_config): ssl-detect and ssl-target need none of it.
add_library(ssl_service_config service_config.cpp)
add_library(ssl::service_config ALIAS ssl_service_config)
target_link_libraries(ssl_service_config
  PUBLIC ssl::config ssl::control ssl::tracking ssl::geometry ssl::hal ssl::vehicle ssl::sim ssl::gpiod
         ssl::socketcan ssl::v4l2 ssl::ssl ssl::base Eigen3::Eigen
  PRIVATE ssl::sim_io yaml-cpp ssl::warnings)
