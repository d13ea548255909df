# ssl::io: reading and writing PGM and PNG images (namespace ssl::io).
add_library(ssl_io
  image_io.cpp
)
add_library(ssl::io ALIAS ssl_io)
target_include_directories(ssl_io PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_io PUBLIC ssl::base PRIVATE PNG::PNG ssl::warnings)
