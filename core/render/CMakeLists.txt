# ssl::render: renders the target through a pinhole camera with underwater degradations.
add_library(ssl_render
  target_renderer.cpp
)
add_library(ssl::render ALIAS ssl_render)
target_include_directories(ssl_render PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_render PUBLIC ssl::target ssl::base Eigen3::Eigen PRIVATE ssl::warnings)
