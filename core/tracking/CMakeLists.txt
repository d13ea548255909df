# ssl::tracking: the target tracker (particle filter over the target pose in the vehicle frame),
# the vehicle's motion between frames from the IMU history, and the ROI schedule of the frames.
add_library(ssl_tracking
  tracker_config.cpp
  track_estimate.cpp
  face_normal.cpp
  quaternion_mean.cpp
  target_projector.cpp
  landmark_likelihood.cpp
  particle_filter.cpp
  particle_filter_motion.cpp
  particle_filter_weighing.cpp
  particle_filter_resampling.cpp
  particle_filter_initialisation.cpp
  particle_filter_ambiguity.cpp
  particle_filter_estimate.cpp
  attitude_history.cpp
  vehicle_motion.cpp
  roi_schedule.cpp
)
add_library(ssl::tracking ALIAS ssl_tracking)
target_include_directories(ssl_tracking PUBLIC ${PROJECT_SOURCE_DIR}/core)
# geometry and ssl types (CameraModel, PoseEstimate, LandmarkList) are in the public headers.
target_link_libraries(ssl_tracking PUBLIC ssl::base ssl::target ssl::geometry Eigen3::Eigen
  PRIVATE ssl::warnings)
