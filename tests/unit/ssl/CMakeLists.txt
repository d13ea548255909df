ssl_add_test(ssl_kernel_test SOURCES match_kernel_test.cpp LIBS ssl::ssl LABELS unit)
