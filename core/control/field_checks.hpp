// Field checks shared by the control module's validators (internal): messages of the form
// "field: must be ..., got X".
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "base/result.hpp"

namespace ssl::control::detail {

// `v` as a message shows it ("0.05", "-1", "inf", "nan").
inline std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline Status requirePositive(double v, const std::string& field) {
  if (!std::isfinite(v) || v <= 0.0) {
    return Error{field + ": must be finite and > 0, got " + formatNumber(v)};
  }
  return {};
}

inline Status requireNonNegative(double v, const std::string& field) {
  if (!std::isfinite(v) || v < 0.0) {
    return Error{field + ": must be finite and >= 0, got " + formatNumber(v)};
  }
  return {};
}

}  // namespace ssl::control::detail
