# ssl::config: YAML configuration loaders (target description, camera calibration, controller).
add_library(ssl_config
  target_yaml.cpp
  camera_info_yaml.cpp
  yaml_support.cpp
  controller_yaml.cpp
)
add_library(ssl::config ALIAS ssl_config)
target_include_directories(ssl_config PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_config PUBLIC ssl::ssl ssl::base ssl::control PRIVATE yaml-cpp ssl::warnings)
