# ssl-detect: detects the target's landmarks in PGM/PNG images and prints JSON Lines.
# ssl_detectapp holds everything but main() so the tests can link it.
add_library(ssl_detectapp
  detect_options.cpp
  landmark_json.cpp
  debug_overlay.cpp
)
add_library(ssl::detectapp ALIAS ssl_detectapp)
target_include_directories(ssl_detectapp PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_detectapp PUBLIC ssl::detect ssl::geometry ssl::base PRIVATE ssl::cli ssl::warnings)

add_executable(ssl-detect
  main.cpp
)
target_link_libraries(ssl-detect PRIVATE ssl::detectapp ssl::detect ssl::render ssl::config
  ssl::io ssl::warnings)
target_compile_definitions(ssl-detect PRIVATE SSL_VERSION="${PROJECT_VERSION}")
install(TARGETS ssl-detect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
