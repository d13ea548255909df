# tests/unit/drivers: the drivers' hardware-free parts (decoders, conversions, error text).
ssl_add_test(ssl_driver_support_test
  SOURCES sys_error_test.cpp
  LIBS ssl::driver_support
  LABELS unit)

ssl_add_test(ssl_can_error_report_test
  SOURCES can_error_report_test.cpp
  LIBS ssl::socketcan
  LABELS unit)
