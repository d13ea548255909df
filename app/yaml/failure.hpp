// Failure: where a YAML document is wrong (its line) and how ("field: message").
#pragma once

#include <optional>
#include <string>

namespace ssl::yaml {

// A parse failure: the 1-based line and "field: message"; parseDocument() adds the file name.
struct Failure {
  int line = 1;
  std::string message;
};

// What every reader returns: nothing, or the first failure.
using Fail = std::optional<Failure>;

}  // namespace ssl::yaml
