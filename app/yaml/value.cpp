// Value: typed reading of one YAML node.
#include "yaml/value.hpp"

#include <cmath>

#include "yaml/node_text.hpp"

namespace ssl::yaml {

Failure Value::bad(const std::string& message) const {
  return Failure{line_, field_ + ": " + message};
}

Failure Value::expected(const std::string& what) const {
  return bad("expected " + what + ", got " + describe(node_));
}

bool Value::decode(double* out) const {
  double v = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v) || !std::isfinite(v)) {
    return false;
  }
  *out = v;
  return true;
}

bool Value::decode(long long* out) const {
  long long v = 0;
  if (!node_.IsScalar() || !YAML::convert<long long>::decode(node_, v)) return false;
  *out = v;
  return true;
}

bool Value::decode(bool* out) const {
  bool v = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v)) return false;
  *out = v;
  return true;
}

Fail Value::real(double* out) const {
  if (!decode(out)) return expected("a finite number");
  return std::nullopt;
}

Fail Value::boolean(bool* out) const {
  if (!decode(out)) return expected("true or false");
  return std::nullopt;
}

Fail Value::string(std::string* out) const {
  if (!node_.IsScalar()) return expected("a string");
  *out = node_.Scalar();
  return std::nullopt;
}

Value Value::item(std::size_t i) const {
  YAML::Node n = node_[i];
  const int line = lineOf(n, line_);
  return Value(std::move(n), field_ + "[" + std::to_string(i) + "]", line);
}

}  // namespace ssl::yaml
