// ROS camera_info YAML loader: strict schema (required fields, matrix shapes, finite numbers).
#include "config/camera_info_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_support.hpp"

namespace ssl::config {
namespace {

using detail::describe;
using detail::entries;
using detail::Entries;
using detail::Failure;
using detail::lineOf;

class Parser {
 public:
  explicit Parser(const YAML::Node& root) : root_line_(lineOf(root, 1)) {}

  static std::optional<Failure> integer(const YAML::Node& node, const std::string& field,
                                        int fallback, int* out) {
    int v = 0;
    if (!node.IsScalar() || !YAML::convert<int>::decode(node, v) || v <= 0) {
      return Failure{lineOf(node, fallback),
                     field + ": expected a positive integer, got " + describe(node)};
    }
    *out = v;
    return std::nullopt;
  }

  static std::optional<Failure> string(const YAML::Node& node, const std::string& field,
                                       int fallback, std::string* out) {
    if (!node.IsScalar()) {
      return Failure{lineOf(node, fallback), field + ": expected a string, got " + describe(node)};
    }
    *out = node.Scalar();
    return std::nullopt;
  }

  // {rows: R, cols: C, data: [...]} with R * C values; `want_rows` / `want_cols` 0 = any.
  static std::optional<Failure> matrix(const YAML::Node& node, const std::string& field,
                                       int fallback, int want_rows, int want_cols,
                                       std::vector<double>* out) {
    const int line = lineOf(node, fallback);
    Entries m;
    if (auto f = entries(node, field, line, {"rows", "cols", "data"}, &m)) return f;
    // Reported at the matrix's key: block-style maps start on the line after it.
    if (auto f = detail::requireKeys(m, field, {"rows", "cols", "data"}, fallback)) return f;
    int rows = 0;
    int cols = 0;
    if (auto f = integer(m.nodes["rows"], field + ".rows", line, &rows)) return f;
    if (auto f = integer(m.nodes["cols"], field + ".cols", line, &cols)) return f;
    if ((want_rows != 0 && rows != want_rows) || (want_cols != 0 && cols != want_cols)) {
      return Failure{m.lines["rows"],
                     field + ": expected " + (want_rows != 0 ? std::to_string(want_rows) : "N") +
                         "x" + (want_cols != 0 ? std::to_string(want_cols) : "N") + ", got " +
                         std::to_string(rows) + "x" + std::to_string(cols)};
    }
    const YAML::Node& data = m.nodes["data"];
    const int data_line = m.lines["data"];
    if (!data.IsSequence()) {
      return Failure{data_line, field + ".data: expected a list of numbers, got " + describe(data)};
    }
    const long long count = static_cast<long long>(rows) * cols;
    if (static_cast<long long>(data.size()) != count) {
      return Failure{data_line, field + ": rows * cols = " + std::to_string(count) +
                                    " but data has " + std::to_string(data.size()) + " values"};
    }
    out->clear();
    for (std::size_t i = 0; i < data.size(); ++i) {
      double v = 0.0;
      if (!data[i].IsScalar() || !YAML::convert<double>::decode(data[i], v) || !std::isfinite(v)) {
        return Failure{lineOf(data[i], data_line), field + ".data[" + std::to_string(i) +
                                                       "]: expected a finite number, got " +
                                                       describe(data[i])};
      }
      out->push_back(v);
    }
    return std::nullopt;
  }

  std::optional<Failure> camera(const YAML::Node& root, CameraInfo* c) const {
    if (root.IsNull() || !root.IsDefined()) return Failure{1, "empty document"};
    Entries top;
    if (auto f = entries(
            root, "", 1,
            {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
             "distortion_coefficients", "rectification_matrix", "projection_matrix"},
            &top)) {
      return f;
    }
    if (auto f = detail::requireKeys(
            top, "",
            {"image_width", "image_height", "camera_matrix", "distortion_model",
             "distortion_coefficients", "rectification_matrix", "projection_matrix"},
            root_line_)) {
      return f;
    }
    auto& n = top.nodes;
    auto& l = top.lines;
    if (auto f = integer(n["image_width"], "image_width", l["image_width"], &c->image_width)) {
      return f;
    }
    if (auto f = integer(n["image_height"], "image_height", l["image_height"], &c->image_height)) {
      return f;
    }
    if (n.count("camera_name") != 0) {
      if (auto f = string(n["camera_name"], "camera_name", l["camera_name"], &c->camera_name)) {
        return f;
      }
    }
    std::vector<double> v;
    if (auto f = matrix(n["camera_matrix"], "camera_matrix", l["camera_matrix"], 3, 3, &v)) {
      return f;
    }
    std::copy(v.begin(), v.end(), c->camera_matrix.begin());
    if (!(c->fx() > 0.0) || !(c->fy() > 0.0)) {
      return Failure{l["camera_matrix"], "camera_matrix: fx and fy must be > 0"};
    }
    if (auto f = string(n["distortion_model"], "distortion_model", l["distortion_model"],
                        &c->distortion_model)) {
      return f;
    }
    if (c->distortion_model.empty()) {
      return Failure{l["distortion_model"], "distortion_model: must not be empty"};
    }
    if (auto f = matrix(n["distortion_coefficients"], "distortion_coefficients",
                        l["distortion_coefficients"], 1, 0, &c->distortion_coefficients)) {
      return f;
    }
    if (auto f = matrix(n["rectification_matrix"], "rectification_matrix",
                        l["rectification_matrix"], 3, 3, &v)) {
      return f;
    }
    std::copy(v.begin(), v.end(), c->rectification_matrix.begin());
    if (auto f =
            matrix(n["projection_matrix"], "projection_matrix", l["projection_matrix"], 3, 4, &v)) {
      return f;
    }
    std::copy(v.begin(), v.end(), c->projection_matrix.begin());
    return std::nullopt;
  }

 private:
  int root_line_;
};

}  // namespace

Result<CameraInfo> parseCameraInfoYaml(const std::string& text, const std::string& name) {
  CameraInfo c;
  if (auto err = detail::parseDocument(
          text, name, [&](const YAML::Node& root) { return Parser(root).camera(root, &c); })) {
    return *err;
  }
  return c;
}

Result<CameraInfo> loadCameraInfoYaml(const std::string& path) {
  Result<std::string> text = detail::readFile(path);
  if (!text) return text.error();
  return parseCameraInfoYaml(*text, path);
}

}  // namespace ssl::config
