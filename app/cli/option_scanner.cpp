// scanOptions and the value checks: from_chars and strtod on whole strings.
#include "cli/option_scanner.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace ssl::cli {

Result<std::vector<std::string>> scanOptions(std::span<const std::string_view> args,
                                             std::span<const OptionSpec> options,
                                             const OnOption& on_option) {
  std::vector<std::string> positional;
  bool options_done = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (options_done || a.empty() || a[0] != '-' || a == "-") {
      positional.emplace_back(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    const auto spec = std::find_if(options.begin(), options.end(),
                                   [&](const OptionSpec& o) { return o.name == a; });
    if (spec == options.end()) return Error{"unknown option '" + std::string(a) + "'"};
    std::string value;
    if (spec->takes_value) {
      if (i + 1 >= args.size()) return Error{std::string(a) + " needs a value"};
      value = std::string(args[++i]);
    }
    if (std::optional<std::string> e = on_option(a, value)) return Error{std::move(*e)};
  }
  return positional;
}

std::optional<int> parseInt(std::string_view s) {
  int v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc{} || ptr != end) return std::nullopt;
  return v;
}

std::optional<double> parseNumber(std::string_view s) {
  const std::string text(s);  // strtod needs the terminating NUL
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> setOnce(std::optional<std::string>* slot, std::string_view name,
                                   const std::string& value) {
  if (slot->has_value()) return std::string(name) + " given twice";
  if (value.empty()) return std::string(name) + ": empty file name";
  *slot = value;
  return std::nullopt;
}

}  // namespace ssl::cli
