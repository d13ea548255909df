ssl_add_test(ssl_camera_model_test SOURCES camera_model_test.cpp LIBS ssl::geometry LABELS unit)
ssl_add_test(ssl_p3p_test SOURCES p3p_test.cpp LIBS ssl::geometry LABELS unit)
