// Value: one YAML node being read, with its field path and the line its messages name.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "yaml/failure.hpp"

namespace ssl::yaml {

// The typed readers return "field: expected <what>, got <the node as describe() shows it>" at
// line(); they leave *out alone when they fail.
class Value {
 public:
  Value(YAML::Node node, std::string field, int line)
      : node_(std::move(node)), field_(std::move(field)), line_(line) {}

  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] int line() const { return line_; }

  // "field: message" at line().
  [[nodiscard]] Failure bad(const std::string& message) const;
  // "field: expected <what>, got <describe(node)>" at line().
  [[nodiscard]] Failure expected(const std::string& what) const;

  // Decoding alone (no message): false when the node is not a scalar of that type.
  [[nodiscard]] bool decode(double* out) const;  // finite numbers only
  [[nodiscard]] bool decode(long long* out) const;
  [[nodiscard]] bool decode(bool* out) const;

  // A finite number: "expected a finite number".
  Fail real(double* out) const;
  // An integer that `T` holds: "expected an integer".
  template <typename T>
  Fail integer(T* out) const {
    long long v = 0;
    if (!decode(&v) || !std::in_range<T>(v)) return expected("an integer");
    *out = static_cast<T>(v);
    return std::nullopt;
  }
  // true or false (YAML's spellings): "expected true or false".
  Fail boolean(bool* out) const;
  // Any scalar, empty included: "expected a string".
  Fail string(std::string* out) const;
  // One of `options` by name: "expected one of a, b".
  template <typename E>
  Fail choice(const std::vector<std::pair<std::string, E>>& options, E* out) const {
    std::string names;
    for (const auto& [name, value] : options) {
      names += (names.empty() ? "" : ", ") + name;
      if (node_.IsScalar() && node_.Scalar() == name) {
        *out = value;
        return std::nullopt;
      }
    }
    return expected("one of " + names);
  }

  // A list's elements: "field[i]", at the element's own line (this one's when it has none).
  [[nodiscard]] bool isList() const { return node_.IsSequence(); }
  [[nodiscard]] std::size_t size() const { return node_.size(); }
  [[nodiscard]] Value item(std::size_t i) const;

 private:
  YAML::Node node_;
  std::string field_;
  int line_;
};

}  // namespace ssl::yaml
