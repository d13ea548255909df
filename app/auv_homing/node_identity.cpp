// nodeIdentity: parse the version, the commit and /etc/machine-id.
#include "node_identity.hpp"

#include <cstdlib>
#include <fstream>

namespace ssl::auv_homing {
namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

NodeIdentity nodeIdentity(const std::string& version, const std::string& vcs_commit,
                          const std::string& machine_id_path) {
  NodeIdentity id;
  // "MAJOR.MINOR[...]": each part 0..255, else 0.0 (unknown).
  const char* s = version.c_str();
  char* end = nullptr;
  const unsigned long major = std::strtoul(s, &end, 10);
  if (end != s && *end == '.' && major < 256) {
    const char* m = end + 1;
    const unsigned long minor = std::strtoul(m, &end, 10);
    if (end != m && minor < 256) {
      id.software_major = static_cast<std::uint8_t>(major);
      id.software_minor = static_cast<std::uint8_t>(minor);
    }
  }
  // The first 8 hex digits: SoftwareVersion.vcs_commit is 32 bits (the specification: "the
  // short git commit hash").
  if (vcs_commit.size() >= 8) {
    std::uint32_t v = 0;
    bool ok = true;
    for (std::size_t i = 0; i < 8; ++i) {
      const int d = hexDigit(vcs_commit[i]);
      ok = ok && d >= 0;
      v = (v << 4) | static_cast<std::uint32_t>(d < 0 ? 0 : d);
    }
    if (ok) {
      id.vcs_commit = v;
      id.has_vcs_commit = true;
    }
  }
  std::ifstream in(machine_id_path);
  std::string line;
  if (in && std::getline(in, line) && line.size() == 32) {
    std::array<std::uint8_t, 16> uid{};
    bool ok = true;
    for (std::size_t i = 0; i < 16 && ok; ++i) {
      const int hi = hexDigit(line[2 * i]);
      const int lo = hexDigit(line[2 * i + 1]);
      ok = hi >= 0 && lo >= 0;
      uid[i] = static_cast<std::uint8_t>((hi << 4) | (lo < 0 ? 0 : lo));
    }
    if (ok) id.unique_id = uid;
  }
  return id;
}

}  // namespace ssl::auv_homing
