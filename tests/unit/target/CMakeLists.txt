ssl_add_test(ssl_target_test SOURCES target_test.cpp LIBS ssl::target LABELS unit)
