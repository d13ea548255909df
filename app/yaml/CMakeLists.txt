# ssl::yaml: the one reader of YAML sections every configuration loader uses (typed fields
# with units and ranges, strict maps, FILE:LINE: field: message errors) and the bounded
# reading of a configuration file. yaml-cpp stays behind the loaders: only their .cpp files
# include these headers.
add_library(ssl_yaml
  node_text.cpp
  entries.cpp
  value.cpp
  section.cpp
  document.cpp
  read_file.cpp
)
add_library(ssl::yaml ALIAS ssl_yaml)
target_include_directories(ssl_yaml PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_yaml PUBLIC yaml-cpp ssl::base PRIVATE ssl::warnings)
