# tests/unit/render: the target renderer against pinhole geometry and its degradation models.
ssl_add_test(ssl_render_test
  SOURCES target_renderer_test.cpp
  LIBS ssl::render
  LABELS unit)
