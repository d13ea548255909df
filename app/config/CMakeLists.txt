# ssl::config: YAML configuration loaders (target description, camera calibration and model, extrinsics, controller).
add_library(ssl_config
  target_yaml.cpp
  camera_info_yaml.cpp
  camera_model_from_info.cpp
  extrinsics_yaml.cpp
  yaml_support.cpp
  controller_yaml.cpp
)
add_library(ssl::config ALIAS ssl_config)
target_include_directories(ssl_config PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_config PUBLIC ssl::ssl ssl::geometry ssl::base ssl::control Eigen3::Eigen PRIVATE yaml-cpp ssl::warnings)
