// Section: one map of a YAML file read field by field (typed, with units and ranges), strictly.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "yaml/entries.hpp"
#include "yaml/failure.hpp"
#include "yaml/value.hpp"

namespace ssl::yaml {

// How a loader's messages read. The loaders agree on the wording of each kind of error, and
// differ in two ways their tests (and their users' habits) pin down:
struct Style {
  // The line of a value of the wrong type, and of a missing field of a sub-section: the key
  // naming it (auv-homing.yaml), or where the value itself starts (the calibration, target,
  // controller and simulator files). The same line unless the value has a line of its own.
  enum class At : std::uint8_t { kKey, kValue };
  At at = At::kKey;
  // ", got X" after a range message: the value as written ("1e-3"), or the number as read and
  // printed back ("0.001", the simulator's files).
  bool got_as_read = false;
};

// A number's limits, which a value outside gets as its message ("must be > 0").
class Range {
 public:
  Range() = default;  // any number
  static Range positive() { return Range(Kind::kPositive, 0.0, 0.0); }
  static Range nonNegative() { return Range(Kind::kNonNegative, 0.0, 0.0); }
  static Range within(double lo, double hi) { return Range(Kind::kWithin, lo, hi); }

  // nullopt when `v` is in range, else what it must be: "must be > 0", "must be >= 0",
  // "must be in [lo, hi]".
  [[nodiscard]] std::optional<std::string> check(double v) const;

 private:
  enum class Kind : std::uint8_t { kAny, kPositive, kNonNegative, kWithin };
  Range(Kind kind, double lo, double hi) : kind_(kind), lo_(lo), hi_(hi) {}
  Kind kind_ = Kind::kAny;
  double lo_ = 0.0;
  double hi_ = 0.0;
};

// A map being read: its field path ("can.imu"), its line and its entries. Unknown and
// duplicate keys are refused when it is opened; each reader below does nothing when its key
// is absent (the default stays) and reports the first wrong value as "path.key: message".
// Readers are const: a section is read, the results go to the caller's structs.
class Section {
 public:
  // Field path -> line of every key read, for messages that come later (a validator's
  // "patterns[1].radius_m: ..." is placed with lineForMessage()).
  using Lines = std::map<std::string, int>;

  // Opens the map `node` at field path `path` ("" for the document root), `line` standing
  // for its position when it has none; only `keys` are allowed. `lines`, when given, records
  // the line of each key (and of every sub-section's keys).
  static Fail open(const YAML::Node& node, const std::string& path, int line,
                   const std::vector<std::string>& keys, Section* out, Style style = {},
                   Lines* lines = nullptr);
  // Opens the sub-map `key` of this section (which must have it), with this one's style.
  Fail open(const std::string& key, const std::vector<std::string>& keys, Section* out) const;
  // A section standing for an absent map (at `path`, reported at `line`): it has no keys.
  static Section absent(const std::string& path, int line, Style style = {});

  [[nodiscard]] const std::string& path() const { return path_; }
  // Where a missing field of this section is reported.
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] const Style& style() const { return style_; }
  [[nodiscard]] Lines* lines() const { return lines_; }
  [[nodiscard]] bool has(const std::string& key) const { return e_.nodes.count(key) != 0; }
  [[nodiscard]] std::size_t size() const { return e_.nodes.size(); }
  [[nodiscard]] const YAML::Node& node(const std::string& key) const { return e_.nodes.at(key); }
  [[nodiscard]] int keyLine(const std::string& key) const { return e_.lines.at(key); }
  [[nodiscard]] std::string field(const std::string& key) const;
  // The value of `key` (present), its messages at the line the style says.
  [[nodiscard]] Value value(const std::string& key) const;
  // "path.key: message" at the key's line.
  [[nodiscard]] Failure bad(const std::string& key, const std::string& message) const;

  // The first of `keys` that is absent: "path.key: missing required field" at line() (or at
  // `line`).
  [[nodiscard]] Fail require(const std::vector<std::string>& keys) const;
  [[nodiscard]] Fail require(const std::vector<std::string>& keys, int line) const;

  // A finite number in `range`, times `scale` (the range applies to the number as written).
  Fail real(const std::string& key, double* out, const Range& range = {}, double scale = 1.0) const;
  // A key in degrees ("heading_deg") into radians.
  Fail degrees(const std::string& key, double* out_rad, const Range& range = {}) const;
  // A key in milliseconds ("timeout_ms", at most 1e9) into integer nanoseconds.
  Fail millis(const std::string& key, std::int64_t* out_ns, const Range& range) const;
  // An integer in lo..hi ("must be in lo..hi, got X").
  Fail integer(const std::string& key, long long lo, long long hi, long long* out) const;
  template <typename T>
  Fail integer(const std::string& key, long long lo, long long hi, T* out) const {
    auto v = static_cast<long long>(*out);
    if (auto f = integer(key, lo, hi, &v)) return f;
    *out = static_cast<T>(v);
    return std::nullopt;
  }
  // An integer that `T` holds, no other limit.
  template <typename T>
  Fail integer(const std::string& key, T* out) const {
    if (!has(key)) return std::nullopt;
    return value(key).integer(out);
  }
  // A whole number written as any number ("2", "2.0"), |v| <= 1e9: the simulator's integers.
  Fail wholeNumber(const std::string& key, int* out) const;
  Fail boolean(const std::string& key, bool* out) const;
  // A non-empty text ("expected a text"); textOrEmpty() also takes "" and an empty value
  // (`key:`, which clears *out).
  Fail text(const std::string& key, std::string* out) const;
  Fail textOrEmpty(const std::string& key, std::string* out) const;
  // Any scalar ("expected a string"), "" included.
  Fail string(const std::string& key, std::string* out) const;
  template <typename E>
  Fail choice(const std::string& key, const std::vector<std::pair<std::string, E>>& options,
              E* out) const {
    if (!has(key)) return std::nullopt;
    return value(key).choice(options, out);
  }
  // A list of exactly `size` finite numbers (0: any length but empty), each in `range`:
  // "expected a list of 3 numbers, got 2 elements", "key[1]: must be >= 0, got -1".
  Fail numbers(const std::string& key, std::size_t size, std::vector<double>* out,
               const Range& range = {}) const;

 private:
  // ", got X" of a range message, as the style says.
  [[nodiscard]] std::string got(const YAML::Node& node, double v) const;

  std::string path_;
  int line_ = 1;
  Style style_;
  Lines* lines_ = nullptr;
  Entries e_;
};

}  // namespace ssl::yaml
