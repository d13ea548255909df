# tests/unit/auv_homing: the homing service's support libraries (telemetry, RT set-up, systemd).
ssl_add_test(ssl_rt_setup_test
  SOURCES rt_setup_test.cpp
  LIBS ssl::os_support
  LABELS unit)

ssl_add_test(ssl_systemd_notify_test
  SOURCES systemd_notify_test.cpp
  LIBS ssl::os_support
  LABELS unit)
