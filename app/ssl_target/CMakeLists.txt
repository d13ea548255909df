# ssl-target: prints the target (true-scale SVG, PGM/PNG rasters) from a layout or a YAML file.
add_library(ssl_targetsvg
  target_svg.cpp
)
add_library(ssl::targetsvg ALIAS ssl_targetsvg)
target_include_directories(ssl_targetsvg PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_targetsvg PUBLIC ssl::target ssl::base PRIVATE ssl::warnings)

add_executable(ssl-target
  main.cpp
)
target_link_libraries(ssl-target PRIVATE ssl::targetsvg ssl::render ssl::config ssl::io ssl::cli
  ssl::warnings)
target_compile_definitions(ssl-target PRIVATE SSL_VERSION="${PROJECT_VERSION}")
install(TARGETS ssl-target RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
