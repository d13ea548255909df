# tests/unit/app: image I/O, the target YAML loader and ssl-target (library and binary).
ssl_add_test(ssl_image_io_test
  SOURCES image_io_test.cpp
  LIBS ssl::appcommon
  LABELS unit)

ssl_add_test(ssl_target_yaml_test
  SOURCES target_yaml_test.cpp
  LIBS ssl::config
  LABELS unit)

ssl_add_test(ssl_target_tool_test
  SOURCES ssl_target_test.cpp
  LIBS ssl::targetsvg ssl::render ssl::appcommon
  LABELS unit)
# The test also runs the built binary.
target_compile_definitions(ssl_target_tool_test PRIVATE SSL_TARGET_EXE="$<TARGET_FILE:ssl-target>")
add_dependencies(ssl_target_tool_test ssl-target)
