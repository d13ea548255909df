// readFile: a configuration file's content, refusing what is not a small regular file.
#pragma once

#include <cstddef>
#include <string>

#include "base/result.hpp"

namespace ssl::yaml {

// The most a configuration file (YAML) may hold: the largest shipped is a few kB; anything
// near this is not a configuration (a log, an image, /dev/zero behind a symbolic link).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;  // 1 MiB

// The whole content of the regular file at `path`. Refuses, naming the file, what cannot be
// opened ("path: cannot open"), what is not a regular file ("path:
// not a regular file (a directory)": a FIFO or a device would block or never end) and what is
// larger than `max_bytes` ("path: larger than 1048576 bytes: not a configuration file").
Result<std::string> readFile(const std::string& path, std::size_t max_bytes = kMaxConfigFileBytes);

}  // namespace ssl::yaml
