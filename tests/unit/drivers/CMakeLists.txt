# tests/unit/drivers: the drivers' hardware-free parts (decoders, conversions, error text).
ssl_add_test(ssl_driver_support_test
  SOURCES sys_error_test.cpp
  LIBS ssl::driver_support
  LABELS unit)

ssl_add_test(ssl_can_error_report_test
  SOURCES can_error_report_test.cpp
  LIBS ssl::socketcan
  LABELS unit)

ssl_add_test(ssl_v4l2_formats_test
  SOURCES v4l2_formats_test.cpp frame_conversion_test.cpp
  LIBS ssl::v4l2
  LABELS unit)

# The MJPEG path is tested here, on frames encoded by libjpeg-turbo: vivid has no MJPEG.
pkg_check_modules(TURBOJPEG_TEST REQUIRED IMPORTED_TARGET libturbojpeg)
ssl_add_test(ssl_mjpeg_decoder_test
  SOURCES mjpeg_decoder_test.cpp
  LIBS ssl::v4l2 PkgConfig::TURBOJPEG_TEST
  LABELS unit)
