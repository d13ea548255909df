ssl_add_test(ssl_hal_interfaces_test SOURCES interfaces_test.cpp LIBS ssl::hal LABELS unit)
ssl_add_test(ssl_dronecan_codec_test SOURCES dronecan_codec_test.cpp LIBS ssl::hal LABELS unit)
