// The tuning file: text out (formatTuningFile), text in with FILE:LINE checks, atomic write.
#include "config/tuning_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>
#include <vector>

#include "yaml/document.hpp"
#include "yaml/entries.hpp"
#include "yaml/read_file.hpp"
#include "yaml/value.hpp"

namespace ssl::config {
namespace {

constexpr const char* kPrefix = "controller.";

std::string fullName(control::TunableParam p) {
  return kPrefix + std::string(control::tunableSpec(p).name);
}

std::string number(double v) {
  char buf[32];
  (void)std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

Status errnoError(const std::string& what, const std::string& path) {
  return Error{path + ": " + what + ": " + std::generic_category().message(errno)};
}

}  // namespace

std::string formatTuningFile(const TuningValues& values) {
  std::string out =
      "# Live-tuned parameters, saved by auv-homing (DroneCAN param.ExecuteOpcode SAVE).\n"
      "# Loaded over the configuration's controller section at start-up; each value must lie\n"
      "# within the range that section allows it (see core/control/tunable_param.hpp).\n";
  for (std::size_t i = 0; i < control::kTunableCount; ++i) {
    if (!values.present[i]) continue;
    out += fullName(static_cast<control::TunableParam>(i)) + ": " + number(values.value[i]) + "\n";
  }
  return out;
}

Result<TuningValues> readTuningText(const std::string& text, const std::string& name,
                                    const control::ControllerConfig& config) {
  std::vector<std::string> allowed;
  for (std::size_t i = 0; i < control::kTunableCount; ++i) {
    const auto p = static_cast<control::TunableParam>(i);
    if (control::tunableApplies(config, p)) allowed.push_back(fullName(p));
  }
  TuningValues tuned;
  std::optional<Error> err =
      yaml::parseDocument(text, name, [&](const YAML::Node& root) -> yaml::Fail {
        if (root.IsNull()) return std::nullopt;  // an empty file: no tuning
        yaml::Entries e;
        if (auto f = yaml::entries(root, "", 1, allowed, &e)) return f;
        for (const auto& [key, node] : e.nodes) {
          const auto p = control::findTunable(key.substr(std::strlen(kPrefix)));
          const yaml::Value v(node, key, e.lines.at(key));
          double x = 0.0;
          if (control::tunableSpec(*p).integer) {
            long long n = 0;
            if (auto f = v.integer(&n)) return f;
            x = static_cast<double>(n);
          } else if (auto f = v.real(&x)) {
            return f;
          }
          const control::TunableRange r =
              control::tunableRange(*p, control::tunableValue(config, *p));
          if (!(x >= r.min && x <= r.max)) {
            return v.bad("must be within " + number(r.min) + ".." + number(r.max) +
                         " (the range the configuration allows), got " + number(x));
          }
          tuned.value[static_cast<std::size_t>(*p)] = x;
          tuned.present[static_cast<std::size_t>(*p)] = true;
        }
        return std::nullopt;
      });
  if (err) return *err;
  return tuned;
}

Result<TuningValues> readTuningFile(const std::string& path,
                                    const control::ControllerConfig& configured) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return TuningValues{};
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return readTuningText(*text, path, configured);
}

void applyTuning(const TuningValues& tuning, control::ControllerConfig& config) {
  for (std::size_t i = 0; i < control::kTunableCount; ++i) {
    if (tuning.present[i]) {
      control::setTunable(config, static_cast<control::TunableParam>(i), tuning.value[i]);
    }
  }
}

Status writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return errnoError("cannot create", tmp);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Status s = errnoError("cannot write", tmp);
      ::close(fd);
      ::unlink(tmp.c_str());
      return s;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    Status s = errnoError("cannot flush", tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    return s;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    Status s = errnoError("cannot rename over " + path, tmp);
    ::unlink(tmp.c_str());
    return s;
  }
  // The rename itself is durable once the directory is flushed.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

}  // namespace ssl::config
