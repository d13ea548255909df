# ssl::hal: hardware interfaces and value types, the DroneCAN protocol, vehicle devices, mocks.
# Pure code: standard library only (and ssl::base), no OS headers, no threads.
add_library(ssl_hal
  src/gpio_debouncer.cpp
)
add_library(ssl::hal ALIAS ssl_hal)
target_include_directories(ssl_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_hal PUBLIC ssl::base PRIVATE ssl::warnings)
target_compile_features(ssl_hal PUBLIC cxx_std_20)
