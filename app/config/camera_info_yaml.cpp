// ROS camera_info YAML loader: strict schema (required fields, matrix shapes, finite numbers).
#include "config/camera_info_yaml.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "yaml/document.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::config {
namespace {

using yaml::Fail;
using yaml::Failure;
using yaml::Section;

constexpr yaml::Style kStyle{yaml::Style::At::kValue};

// An int > 0: "expected a positive integer".
Fail positiveInteger(const Section& s, const std::string& key, int* out) {
  const yaml::Value v = s.value(key);
  long long n = 0;
  if (!v.decode(&n) || !std::in_range<int>(n) || n <= 0) return v.expected("a positive integer");
  *out = static_cast<int>(n);
  return std::nullopt;
}

// {rows: R, cols: C, data: [...]} with R * C values; `want_rows` / `want_cols` 0 = any.
Fail matrix(const Section& parent, const std::string& key, int want_rows, int want_cols,
            std::vector<double>* out) {
  Section m;
  if (auto f = parent.open(key, {"rows", "cols", "data"}, &m)) return f;
  // Reported at the matrix's key: block-style maps start on the line after it.
  if (auto f = m.require({"rows", "cols", "data"}, parent.keyLine(key))) return f;
  int rows = 0;
  int cols = 0;
  if (auto f = positiveInteger(m, "rows", &rows)) return f;
  if (auto f = positiveInteger(m, "cols", &cols)) return f;
  const std::string& field = m.path();
  if ((want_rows != 0 && rows != want_rows) || (want_cols != 0 && cols != want_cols)) {
    return Failure{m.keyLine("rows"),
                   field + ": expected " + (want_rows != 0 ? std::to_string(want_rows) : "N") +
                       "x" + (want_cols != 0 ? std::to_string(want_cols) : "N") + ", got " +
                       std::to_string(rows) + "x" + std::to_string(cols)};
  }
  const yaml::Value data = m.value("data");
  if (!data.isList()) {
    return m.bad("data", "expected a list of numbers, got " + yaml::describe(data.node()));
  }
  const long long count = static_cast<long long>(rows) * cols;
  if (static_cast<long long>(data.size()) != count) {
    return Failure{m.keyLine("data"), field + ": rows * cols = " + std::to_string(count) +
                                          " but data has " + std::to_string(data.size()) +
                                          " values"};
  }
  out->clear();
  for (std::size_t i = 0; i < data.size(); ++i) {
    double v = 0.0;
    if (auto f = data.item(i).real(&v)) return f;
    out->push_back(v);
  }
  return std::nullopt;
}

Fail readCameraInfo(const YAML::Node& root, CameraInfo* c) {
  if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
  Section top;
  if (auto f = Section::open(
          root, "", 1,
          {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
           "distortion_coefficients", "rectification_matrix", "projection_matrix"},
          &top, kStyle)) {
    return f;
  }
  if (auto f =
          top.require({"image_width", "image_height", "camera_matrix", "distortion_model",
                       "distortion_coefficients", "rectification_matrix", "projection_matrix"})) {
    return f;
  }
  if (auto f = positiveInteger(top, "image_width", &c->image_width)) return f;
  if (auto f = positiveInteger(top, "image_height", &c->image_height)) return f;
  if (auto f = top.string("camera_name", &c->camera_name)) return f;
  std::vector<double> v;
  if (auto f = matrix(top, "camera_matrix", 3, 3, &v)) return f;
  std::copy(v.begin(), v.end(), c->camera_matrix.begin());
  if (!(c->fx() > 0.0) || !(c->fy() > 0.0)) {
    return top.bad("camera_matrix", "fx and fy must be > 0");
  }
  if (auto f = top.string("distortion_model", &c->distortion_model)) return f;
  if (c->distortion_model.empty()) return top.bad("distortion_model", "must not be empty");
  if (auto f = matrix(top, "distortion_coefficients", 1, 0, &c->distortion_coefficients)) {
    return f;
  }
  if (auto f = matrix(top, "rectification_matrix", 3, 3, &v)) return f;
  std::copy(v.begin(), v.end(), c->rectification_matrix.begin());
  if (auto f = matrix(top, "projection_matrix", 3, 4, &v)) return f;
  std::copy(v.begin(), v.end(), c->projection_matrix.begin());
  return std::nullopt;
}

}  // namespace

Result<CameraInfo> parseCameraInfoYaml(const std::string& text, const std::string& name) {
  CameraInfo c;
  if (auto err = yaml::parseDocument(
          text, name, [&](const YAML::Node& root) { return readCameraInfo(root, &c); })) {
    return *err;
  }
  return c;
}

Result<CameraInfo> loadCameraInfoYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseCameraInfoYaml(*text, path);
}

}  // namespace ssl::config
