# ssl::driver_support: what every driver shares (RAII file descriptor, errno text).
add_library(ssl_driver_support
  src/sys_error.cpp
  src/unique_fd.cpp
)
add_library(ssl::driver_support ALIAS ssl_driver_support)
target_include_directories(ssl_driver_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_driver_support PRIVATE ssl::warnings)
target_compile_features(ssl_driver_support PUBLIC cxx_std_20)
