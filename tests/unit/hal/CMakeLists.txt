ssl_add_test(ssl_hal_interfaces_test SOURCES interfaces_test.cpp LIBS ssl::hal LABELS unit)
