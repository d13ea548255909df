# ssl::hal_mock: scriptable mock implementations of the hal interfaces (tests, --hal=mock).
add_library(ssl_hal_mock
  src/mock_camera.cpp
  src/mock_can_bus.cpp
  src/mock_gpio.cpp
)
add_library(ssl::hal_mock ALIAS ssl_hal_mock)
target_include_directories(ssl_hal_mock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_hal_mock PUBLIC ssl::hal ssl::base PRIVATE ssl::warnings)
