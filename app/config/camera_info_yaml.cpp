// ROS camera_info YAML loader: strict schema (required fields, matrix shapes, finite numbers).
#include "config/camera_info_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace ssl::config {
namespace {

// A parse failure: the 1-based line and "field: message"; the file name is added at the top.
struct Failure {
  int line = 1;
  std::string message;
};

int lineOf(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// Entries of a map by key with the line of each key; refuses non-maps, unknown and
// duplicate keys.
struct Entries {
  std::map<std::string, YAML::Node> nodes;
  std::map<std::string, int> lines;
};

std::optional<Failure> entries(const YAML::Node& node, const std::string& path, int line,
                               const std::vector<std::string>& allowed, Entries* out) {
  std::string keys;
  for (const std::string& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
  const std::string label = path.empty() ? "" : path + ": ";
  if (!node.IsMap()) {
    return Failure{lineOf(node, line),
                   label + "expected a map with keys " + keys + ", got " + describe(node)};
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const int key_line = lineOf(it->first, line);
    if (!it->first.IsScalar()) return Failure{key_line, label + "keys must be plain names"};
    const std::string& k = it->first.Scalar();
    const std::string field = path.empty() ? k : path + "." + k;
    bool known = false;
    for (const std::string& a : allowed) known = known || a == k;
    if (!known) return Failure{key_line, field + ": unknown key (expected one of: " + keys + ")"};
    if (out->nodes.count(k) != 0) return Failure{key_line, field + ": duplicate key"};
    out->nodes[k] = it->second;
    out->lines[k] = key_line;
  }
  return std::nullopt;
}

class Parser {
 public:
  explicit Parser(const YAML::Node& root) : root_line_(lineOf(root, 1)) {}

  [[nodiscard]] std::optional<Failure> required(const Entries& e, const std::string& key) const {
    if (e.nodes.count(key) == 0) return Failure{root_line_, key + ": missing required field"};
    return std::nullopt;
  }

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
    for (const char* k : {"rows", "cols", "data"}) {
      // Reported at the matrix's key: block-style maps start on the line after it.
      if (m.nodes.count(k) == 0) {
        return Failure{fallback, field + "." + k + ": missing required field"};
      }
    }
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
    for (const char* k : {"image_width", "image_height", "camera_matrix", "distortion_model",
                          "distortion_coefficients", "rectification_matrix", "projection_matrix"}) {
      if (auto f = required(top, k)) return f;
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

Error located(const std::string& name, int line, const std::string& message) {
  return Error{name + ":" + std::to_string(line) + ": " + message};
}

}  // namespace

Result<CameraInfo> parseCameraInfoYaml(const std::string& text, const std::string& name) {
  CameraInfo c;
  // yaml-cpp reports errors by throwing; nothing escapes this function.
  try {
    const YAML::Node root = YAML::Load(text);
    const Parser parser(root);
    if (auto f = parser.camera(root, &c)) return located(name, f->line, f->message);
  } catch (const YAML::Exception& e) {
    return located(name, e.mark.line >= 0 ? e.mark.line + 1 : 1, "YAML syntax error: " + e.msg);
  }
  return c;
}

Result<CameraInfo> loadCameraInfoYaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{path + ": read error"};
  return parseCameraInfoYaml(text.str(), path);
}

}  // namespace ssl::config
