# ssl::geometry: camera models (pinhole + plumb_bob, equidistant fish-eye), P3P, landmark pose.
add_library(ssl_geometry
  camera_model.cpp
  circle_pose.cpp
  p3p.cpp
  landmark_pose.cpp
  outline_ellipse.cpp
  pose_refinement.cpp
)
add_library(ssl::geometry ALIAS ssl_geometry)
target_include_directories(ssl_geometry PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_geometry PUBLIC ssl::base ssl::target Eigen3::Eigen PRIVATE ssl::warnings)
