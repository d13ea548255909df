# ssl::target: the vocabulary every module shares: the target's geometry (TargetGeometry,
# Pattern, Sheet, the self-similar wave) and the detector's output (Landmark). Its own small
# library so that geometry, render and tracking do not link the detector's SIMD kernels. Like
# ssl::base it stays in namespace ssl: these are the project's nouns, not a module's.
add_library(ssl_target
  target.cpp
  landmark.cpp
)
add_library(ssl::target ALIAS ssl_target)
target_include_directories(ssl_target PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_target PUBLIC ssl::base Eigen3::Eigen PRIVATE ssl::warnings)
