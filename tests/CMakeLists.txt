# tests/: GoogleTest suites (one label each: unit, quality, ablation) and the benchmark.
include(GoogleTest)

# ssl_add_test(NAME SOURCES a.cpp b.cpp LIBS ssl::x LABELS unit)
function(ssl_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ssl::warnings)
  target_compile_definitions(${name} PRIVATE
    SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SSL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit/ssl)
add_subdirectory(unit/render)
add_subdirectory(unit/app)
add_subdirectory(unit/geometry)
add_subdirectory(unit/hal)
add_subdirectory(unit/sim)
add_subdirectory(quality)
if(SSL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
