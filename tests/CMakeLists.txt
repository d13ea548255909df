# tests/: GoogleTest suites (one label each: unit, quality, ablation, kernel) and the benchmark.
include(GoogleTest)

# tests/support: helpers shared by the test executables (alloc_counter.hpp: the counting global
# operator new; include_scan.hpp: the #include scanner of the purity tests).
add_library(ssl_test_support INTERFACE)
target_include_directories(ssl_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# render_cases.hpp: the projected truth of rendered targets (detector, pose and quality tests).
add_library(ssl_test_render_cases STATIC support/render_cases.cpp)
target_link_libraries(ssl_test_render_cases PUBLIC ssl_test_support ssl::render ssl::detect
  Eigen3::Eigen PRIVATE ssl::warnings)

# ssl_add_test(NAME SOURCES a.cpp b.cpp LIBS ssl::x LABELS unit)
function(ssl_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ssl_test_support
                                        ssl::warnings)
  target_compile_definitions(${name} PRIVATE
    SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SSL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
  # ssl_tests_<label> builds the tests of one label only (scripts/ci-cross.sh: the unit tests
  # of the cross build, not the whole tree). Not part of `all`: nothing changes for a full build.
  if(NOT TARGET ssl_tests_${T_LABELS})
    add_custom_target(ssl_tests_${T_LABELS})
  endif()
  add_dependencies(ssl_tests_${T_LABELS} ${name})
endfunction()

add_subdirectory(unit/base)
add_subdirectory(unit/core)
add_subdirectory(unit/repo)
add_subdirectory(unit/target)
add_subdirectory(unit/detect)
add_subdirectory(unit/render)
add_subdirectory(unit/app)
add_subdirectory(unit/geometry)
add_subdirectory(unit/rt)
add_subdirectory(unit/control)
add_subdirectory(unit/tracking)
add_subdirectory(unit/hal)
add_subdirectory(unit/drivers)
add_subdirectory(kernel)
add_subdirectory(unit/sim)
add_subdirectory(integration)
add_subdirectory(scenarios)
add_subdirectory(soak)
add_subdirectory(unit/auv_homing)
add_subdirectory(unit/recording)
add_subdirectory(quality)
add_subdirectory(package)
if(SSL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
