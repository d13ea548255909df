# ssl::base: value types shared by every module (Result, strided images).
add_library(ssl_base INTERFACE)
add_library(ssl::base ALIAS ssl_base)
target_include_directories(ssl_base INTERFACE ${PROJECT_SOURCE_DIR}/core)
target_compile_features(ssl_base INTERFACE cxx_std_20)
