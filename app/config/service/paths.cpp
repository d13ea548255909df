// Paths in auv-homing.yaml: relative to the file's own directory.
#include <filesystem>

#include "config/service/section_readers.hpp"

namespace ssl::config::service_sections {

std::string resolvePath(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

yaml::Fail readPath(const yaml::Section& s, const std::string& key, const std::string& base_dir,
                    std::string* out, bool allow_empty) {
  if (!s.has(key)) return std::nullopt;
  std::string raw;
  if (auto f = allow_empty ? s.textOrEmpty(key, &raw) : s.text(key, &raw)) return f;
  *out = raw.empty() ? std::string() : resolvePath(base_dir, raw);
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
