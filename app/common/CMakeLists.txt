# ssl::appcommon: file I/O for images and command-line helpers.
add_library(ssl_appcommon
  image_io.cpp
)
add_library(ssl::appcommon ALIAS ssl_appcommon)
target_include_directories(ssl_appcommon PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_appcommon PUBLIC ssl::base PRIVATE PNG::PNG ssl::warnings)
