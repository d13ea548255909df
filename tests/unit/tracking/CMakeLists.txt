# Unit tests of core/tracking (fast), the allocation test (its own executable: it replaces the
# global operator new), and the synthetic sequences of issue 4 (integration: ~15 s).
ssl_add_test(ssl_tracking_random_test SOURCES random_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_quaternion_mean_test
  SOURCES quaternion_mean_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_likelihood_test
  SOURCES landmark_likelihood_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_projector_test
  SOURCES target_projector_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_filter_test SOURCES particle_filter_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_alloc_test
  SOURCES particle_filter_alloc_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracker_sequences_test
  SOURCES tracker_sequences_test.cpp LIBS ssl::tracking LABELS integration)
# The IMU history and the vehicle's motion between frames from it, and the ROI schedule (lifted
# out of the homing service).
ssl_add_test(ssl_tracking_attitude_history_test
  SOURCES attitude_history_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_vehicle_motion_test
  SOURCES vehicle_motion_test.cpp LIBS ssl::tracking LABELS unit)
ssl_add_test(ssl_tracking_roi_schedule_test
  SOURCES roi_schedule_test.cpp LIBS ssl::tracking LABELS unit)
# The outline term of the likelihood in the last metre (one or two patterns in view).
ssl_add_test(ssl_tracker_outline_test
  SOURCES tracker_outline_test.cpp LIBS ssl::tracking LABELS quality)
# The face normal the controller steers by (sign, frame, sigma; against a synthetic truth).
ssl_add_test(ssl_tracking_face_normal_test
  SOURCES face_normal_test.cpp LIBS ssl::tracking LABELS unit)
