# tests/fuzz/: libFuzzer targets (preset fuzz), one per input format; scripts/ci-fuzz.sh runs
# each for a bounded time from its seed corpus in corpus/<target>/. The libraries are built
# with -fsanitize=fuzzer-no-link (the preset's flags); only these executables link libFuzzer.

# ssl_add_fuzzer(NAME SOURCES a.cpp LIBS ssl::x)
function(ssl_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} ssl::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

ssl_add_fuzzer(image_decode_fuzzer SOURCES image_decode_fuzzer.cpp LIBS ssl::io)
ssl_add_fuzzer(config_yaml_fuzzer SOURCES config_yaml_fuzzer.cpp
  LIBS ssl::service_config ssl::config ssl::sim_io)
ssl_add_fuzzer(calibration_yaml_fuzzer SOURCES calibration_yaml_fuzzer.cpp LIBS ssl::config)
ssl_add_fuzzer(dronecan_decode_fuzzer SOURCES dronecan_decode_fuzzer.cpp LIBS ssl::dronecan)
ssl_add_fuzzer(dronecan_transfer_fuzzer SOURCES dronecan_transfer_fuzzer.cpp LIBS ssl::dronecan)
ssl_add_fuzzer(dronecan_services_fuzzer SOURCES dronecan_services_fuzzer.cpp
  LIBS ssl::node_services ssl::hal_mock)
ssl_add_fuzzer(candump_log_fuzzer SOURCES candump_log_fuzzer.cpp LIBS ssl::hal)
ssl_add_fuzzer(v4l2_frame_fuzzer SOURCES v4l2_frame_fuzzer.cpp LIBS ssl::v4l2)

# The generator of the binary seed corpora (DroneCAN payloads and traces from our encoders,
# V4L2 buffers with libjpeg-turbo's JPEGs); run by hand when a message type or pixel format is
# added: `cmake --build build/fuzz --target make_seeds && build/fuzz/tests/fuzz/make_seeds
# tests/fuzz/corpus`.
pkg_check_modules(TURBOJPEG_SEEDS REQUIRED IMPORTED_TARGET libturbojpeg)
add_executable(make_seeds EXCLUDE_FROM_ALL tools/make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE ssl::dronecan PkgConfig::TURBOJPEG_SEEDS ssl::warnings)
