# tests/unit/app: image I/O, the YAML loaders (the simulator's too) and the real-time pacer,
# ssl-target and ssl-detect (libraries and binaries).
ssl_add_test(ssl_image_io_test
  SOURCES image_io_test.cpp
  LIBS ssl::io
  LABELS unit)

ssl_add_test(ssl_target_yaml_test
  SOURCES target_yaml_test.cpp
  LIBS ssl::config
  LABELS unit)

ssl_add_test(ssl_target_tool_test
  SOURCES ssl_target_test.cpp
  LIBS ssl::targetsvg ssl::render ssl::io
  LABELS unit)
# The test also runs the built binary.
target_compile_definitions(ssl_target_tool_test PRIVATE SSL_TARGET_EXE="$<TARGET_FILE:ssl-target>")
add_dependencies(ssl_target_tool_test ssl-target)

ssl_add_test(ssl_camera_info_yaml_test
  SOURCES camera_info_yaml_test.cpp
  LIBS ssl::config
  LABELS unit)

ssl_add_test(ssl_detect_app_test
  SOURCES detect_app_test.cpp
  LIBS ssl::detectapp
  LABELS unit)

ssl_add_test(ssl_detect_tool_test
  SOURCES ssl_detect_test.cpp
  LIBS ssl::render ssl::io
  LABELS unit)
# The test runs the built binary.
target_compile_definitions(ssl_detect_tool_test PRIVATE SSL_DETECT_EXE="$<TARGET_FILE:ssl-detect>")
add_dependencies(ssl_detect_tool_test ssl-detect)
# A cross build runs the tools through its emulator (tool_run.hpp).
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(GET CMAKE_CROSSCOMPILING_EMULATOR 0 ssl_tool_emulator)
  foreach(t ssl_target_tool_test ssl_detect_tool_test)
    target_compile_definitions(${t} PRIVATE SSL_TOOL_EMULATOR="${ssl_tool_emulator}")
  endforeach()
endif()

ssl_add_test(ssl_camera_model_from_info_test
  SOURCES camera_model_from_info_test.cpp
  LIBS ssl::config
  LABELS unit)

ssl_add_test(ssl_extrinsics_yaml_test
  SOURCES extrinsics_yaml_test.cpp
  LIBS ssl::config
  LABELS unit)

ssl_add_test(ssl_controller_yaml_test
  SOURCES controller_yaml_test.cpp
  LIBS ssl::config ssl::control
  LABELS unit)
target_include_directories(ssl_controller_yaml_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/control)

ssl_add_test(ssl_service_config_test
  SOURCES service_config_test.cpp
  LIBS ssl::service_config
  LABELS unit)

# The start-up checks on configuration files: owner and write bits (sshd's StrictModes rule),
# regular files of at most 1 MiB.
ssl_add_test(ssl_config_files_test
  SOURCES config_files_test.cpp
  LIBS ssl::service_config ssl::config ssl::yaml
  LABELS unit)

# yaml-cpp stays behind the loaders' public headers.
ssl_add_test(ssl_config_headers_test
  SOURCES config_headers_test.cpp
  LABELS unit)

# The simulator's vehicle and world files (app/sim_io).
ssl_add_test(ssl_sim_yaml_test
  SOURCES sim_yaml_test.cpp
  LIBS ssl::sim_io
  LABELS unit)

ssl_add_test(ssl_sim_pacer_test
  SOURCES real_time_pacer_test.cpp
  LIBS ssl::sim_io
  LABELS unit)

ssl_add_test(ssl_sim_bridge_test
  SOURCES sim_bridge_test.cpp
  LIBS ssl_sim_bridge_support
  LABELS unit)
