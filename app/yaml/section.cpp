// Section: typed, strict reading of one YAML map.
#include "yaml/section.hpp"

#include <cmath>
#include <numbers>

#include "yaml/node_text.hpp"

namespace ssl::yaml {

std::optional<std::string> Range::check(double v) const {
  switch (kind_) {
    case Kind::kAny:
      return std::nullopt;
    case Kind::kPositive:
      if (v > 0.0) return std::nullopt;
      return "must be > 0";
    case Kind::kNonNegative:
      if (v >= 0.0) return std::nullopt;
      return "must be >= 0";
    case Kind::kWithin:
      if (v >= lo_ && v <= hi_) return std::nullopt;
      return "must be in [" + numberText(lo_) + ", " + numberText(hi_) + "]";
  }
  return std::nullopt;
}

Fail Section::open(const YAML::Node& node, const std::string& path, int line,
                   const std::vector<std::string>& keys, Section* out, Style style, Lines* lines) {
  out->path_ = path;
  out->line_ = lineOf(node, line);
  out->style_ = style;
  out->lines_ = lines;
  if (auto f = entries(node, path, line, keys, &out->e_)) return f;
  if (lines != nullptr) {
    for (const auto& [k, l] : out->e_.lines) (*lines)[fieldPath(path, k)] = l;
  }
  return std::nullopt;
}

Fail Section::open(const std::string& key, const std::vector<std::string>& keys,
                   Section* out) const {
  if (auto f = open(node(key), field(key), keyLine(key), keys, out, style_, lines_)) return f;
  // With Style::At::kKey a missing field is reported where the section is named, not at its
  // first entry.
  if (style_.at == Style::At::kKey) out->line_ = keyLine(key);
  return std::nullopt;
}

Section Section::absent(const std::string& path, int line, Style style) {
  Section s;
  s.path_ = path;
  s.line_ = line;
  s.style_ = style;
  return s;
}

std::string Section::field(const std::string& key) const { return fieldPath(path_, key); }

Value Section::value(const std::string& key) const {
  const YAML::Node& n = node(key);
  const int line = style_.at == Style::At::kKey ? keyLine(key) : lineOf(n, keyLine(key));
  return Value(n, field(key), line);
}

Failure Section::bad(const std::string& key, const std::string& message) const {
  return Failure{keyLine(key), field(key) + ": " + message};
}

Fail Section::require(const std::vector<std::string>& keys) const { return require(keys, line_); }

Fail Section::require(const std::vector<std::string>& keys, int line) const {
  return requireKeys(e_, path_, keys, line);
}

std::string Section::got(const YAML::Node& node, double v) const {
  return ", got " + (style_.got_as_read ? numberText(v) : node.Scalar());
}

Fail Section::real(const std::string& key, double* out, const Range& range, double scale) const {
  if (!has(key)) return std::nullopt;
  double v = 0.0;
  if (auto f = value(key).real(&v)) return f;
  if (auto m = range.check(v)) return bad(key, *m + got(node(key), v));
  *out = v * scale;
  return std::nullopt;
}

Fail Section::degrees(const std::string& key, double* out_rad, const Range& range) const {
  return real(key, out_rad, range, std::numbers::pi / 180.0);
}

Fail Section::millis(const std::string& key, std::int64_t* out_ns, const Range& range) const {
  if (!has(key)) return std::nullopt;
  double ms = 0.0;
  if (auto f = real(key, &ms, range)) return f;
  if (ms > 1e9) return bad(key, "must be at most 1e9 ms" + got(node(key), ms));
  *out_ns = std::llround(ms * 1e6);
  return std::nullopt;
}

Fail Section::integer(const std::string& key, long long lo, long long hi, long long* out) const {
  if (!has(key)) return std::nullopt;
  long long v = 0;
  const Value val = value(key);
  if (!val.decode(&v)) return val.expected("an integer");
  if (v < lo || v > hi) {
    return bad(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                        node(key).Scalar());
  }
  *out = v;
  return std::nullopt;
}

Fail Section::wholeNumber(const std::string& key, int* out) const {
  if (!has(key)) return std::nullopt;
  double v = 0.0;
  if (auto f = value(key).real(&v)) return f;
  if (v != std::floor(v) || std::abs(v) > 1e9) {
    return bad(key, "expected an integer, got " + numberText(v));
  }
  *out = static_cast<int>(v);
  return std::nullopt;
}

Fail Section::boolean(const std::string& key, bool* out) const {
  if (!has(key)) return std::nullopt;
  return value(key).boolean(out);
}

Fail Section::text(const std::string& key, std::string* out) const {
  if (!has(key)) return std::nullopt;
  const Value v = value(key);
  if (!v.node().IsScalar() || v.node().Scalar().empty()) return v.expected("a text");
  *out = v.node().Scalar();
  return std::nullopt;
}

Fail Section::textOrEmpty(const std::string& key, std::string* out) const {
  if (!has(key)) return std::nullopt;
  const Value v = value(key);
  if (v.node().IsNull()) {
    out->clear();
    return std::nullopt;
  }
  if (!v.node().IsScalar()) return v.expected("a text");
  *out = v.node().Scalar();
  return std::nullopt;
}

Fail Section::string(const std::string& key, std::string* out) const {
  if (!has(key)) return std::nullopt;
  return value(key).string(out);
}

Fail Section::numbers(const std::string& key, std::size_t size, std::vector<double>* out,
                      const Range& range) const {
  if (!has(key)) return std::nullopt;
  const Value list = value(key);
  if (!list.isList() || (size != 0 && list.size() != size) || list.size() == 0) {
    const std::string want =
        size != 0 ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
    return list.bad(
        "expected " + want + ", got " +
        (list.isList() ? std::to_string(list.size()) + " elements" : describe(list.node())));
  }
  std::vector<double> v(list.size(), 0.0);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Value item = list.item(i);
    if (auto f = item.real(&v[i])) return f;
    // At the list's line, as the loaders always did.
    if (auto m = range.check(v[i])) {
      return Failure{list.line(), item.field() + ": " + *m + got(item.node(), v[i])};
    }
  }
  *out = std::move(v);
  return std::nullopt;
}

}  // namespace ssl::yaml
