// Helpers shared by the YAML loaders of ssl_config: positions, messages, strict maps, file reading.
#include "config/yaml_support.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

namespace ssl::config::detail {

int lineOf(const YAML::Node& node, int fallback) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

namespace {

std::string fieldPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

std::optional<Failure> entries(const YAML::Node& node, const std::string& path, int line,
                               const std::vector<std::string>& allowed, Entries* out) {
  std::string keys;
  for (const std::string& k : allowed) keys += (keys.empty() ? "" : ", ") + k;
  const std::string label = path.empty() ? "" : path + ": ";
  const int node_line = lineOf(node, line);
  if (!node.IsMap()) {
    return Failure{node_line,
                   label + "expected a map with keys " + keys + ", got " + describe(node)};
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const int key_line = lineOf(it->first, node_line);
    if (!it->first.IsScalar()) return Failure{key_line, label + "keys must be plain names"};
    const std::string& k = it->first.Scalar();
    const std::string field = fieldPath(path, k);
    bool known = false;
    for (const std::string& a : allowed) known = known || a == k;
    if (!known) return Failure{key_line, field + ": unknown key (expected one of: " + keys + ")"};
    if (out->nodes.count(k) != 0) return Failure{key_line, field + ": duplicate key"};
    out->nodes[k] = it->second;
    out->lines[k] = key_line;
  }
  return std::nullopt;
}

std::optional<Failure> requireKeys(const Entries& e, const std::string& path,
                                   const std::vector<std::string>& required, int line) {
  for (const std::string& r : required) {
    if (e.nodes.count(r) == 0)
      return Failure{line, fieldPath(path, r) + ": missing required field"};
  }
  return std::nullopt;
}

int lineForMessage(const std::map<std::string, int>& lines, const std::string& message,
                   int fallback) {
  std::string field = message.substr(0, message.find(':'));
  while (!field.empty()) {
    if (auto it = lines.find(field); it != lines.end()) return it->second;
    const std::size_t cut = field.find_last_of(".[");
    if (cut == std::string::npos) break;
    field.resize(cut);
  }
  return fallback;
}

Error located(const std::string& name, int line, const std::string& message) {
  return Error{name + ":" + std::to_string(line) + ": " + message};
}

std::optional<Error> parseDocument(
    const std::string& text, const std::string& name,
    const std::function<std::optional<Failure>(const YAML::Node& root)>& read) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (auto f = read(root)) return located(name, f->line, f->message);
  } catch (const YAML::Exception& e) {
    return located(name, e.mark.line >= 0 ? e.mark.line + 1 : 1, "YAML syntax error: " + e.msg);
  }
  return std::nullopt;
}

Result<std::string> readFile(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused just below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Error{path + ": cannot open"};
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Error{path + ": cannot stat: " + std::strerror(errno)};
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a file";
    return Error{path + ": not a regular file (" + kind + ")"};
  }
  const std::string too_large = path + ": larger than " + std::to_string(max_bytes) +
                                " bytes: not a configuration file (or give a smaller one)";
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) return Error{too_large};
  // Read to the end, up to one byte over the limit: the file may grow after fstat.
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > max_bytes) return Error{too_large};
      text.resize(std::min(max_bytes + 1, text.size() + 4096));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Error{path + ": read error: " + std::strerror(errno)};
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace ssl::config::detail
