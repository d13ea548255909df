# ssl::gpiod: hal::GpioInput / GpioOutput on libgpiod 1.6 (the v1 C API; gpiod_v1.cpp is the
# only file that calls it).
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod>=1.5)
add_library(ssl_gpiod
  src/gpiod_line.cpp
  src/gpiod_v1.cpp
)
add_library(ssl::gpiod ALIAS ssl_gpiod)
target_include_directories(ssl_gpiod PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_gpiod PUBLIC ssl::hal ssl::base
  PRIVATE ssl::driver_support PkgConfig::LIBGPIOD ssl::warnings)
