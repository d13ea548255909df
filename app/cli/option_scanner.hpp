// The command-line scanning the programs share (ssl-detect, ssl-target, auv-homing): options,
// their values, positional arguments, and the value checks, with one wording for each error.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.hpp"

namespace ssl::cli {

// An option a program takes: its name ("--window", "-h") and whether a value follows it.
struct OptionSpec {
  std::string_view name;
  bool takes_value = false;
};

// Called for each option in command-line order, with its value ("" for a flag). Returns an
// error message (the whole message: it names the option and the value) or nothing.
using OnOption =
    std::function<std::optional<std::string>(std::string_view name, const std::string& value)>;

// One pass over the arguments (argv[1..]). "--" ends the options; an argument that does not
// start with '-', or is "-" alone, is positional. Errors: "unknown option 'X'", "X needs a
// value", or on_option's. Returns the positional arguments, in order.
Result<std::vector<std::string>> scanOptions(std::span<const std::string_view> args,
                                             std::span<const OptionSpec> options,
                                             const OnOption& on_option);

// The whole string as an integer (no spaces, no '+'), or nothing.
std::optional<int> parseInt(std::string_view s);
// The whole string as a finite number, or nothing.
std::optional<double> parseNumber(std::string_view s);
// Sets a file-name option once: "X given twice", "X: empty file name".
std::optional<std::string> setOnce(std::optional<std::string>* slot, std::string_view name,
                                   const std::string& value);

}  // namespace ssl::cli
