# ssl::cli: the command-line scanning the programs share (options, values, positional
# arguments, one wording for each error).
add_library(ssl_cli option_scanner.cpp)
add_library(ssl::cli ALIAS ssl_cli)
target_include_directories(ssl_cli PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_cli PUBLIC ssl::base PRIVATE ssl::warnings)
