// The manifest of a recording: writing its lines, parsing them with errors that name the line.
#include "recording/recording_manifest.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <istream>
#include <sstream>

namespace ssl::recording {
namespace {

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// The rest of the line after the keyword, trimmed (paths may hold spaces).
std::string restOf(std::string_view line, std::string_view keyword) {
  std::string_view r = line.substr(line.find(keyword) + keyword.size());
  while (!r.empty() && (r.front() == ' ' || r.front() == '\t')) r.remove_prefix(1);
  while (!r.empty() && (r.back() == ' ' || r.back() == '\t' || r.back() == '\r'))
    r.remove_suffix(1);
  return std::string(r);
}

template <typename T>
bool number(std::string_view s, T& out, int base = 10) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out, base);
  return ec == std::errc{} && p == end;
}

bool realNumber(std::string_view s, double& out) {
  // from_chars for double is in GCC 12's libstdc++.
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc{} && p == end;
}

bool safeRelativePath(std::string_view f) {
  if (f.empty() || f.front() == '/') return false;
  std::size_t i = 0;
  while (i <= f.size()) {
    const std::size_t j = std::min(f.find('/', i), f.size());
    if (f.substr(i, j - i) == "..") return false;
    i = j + 1;
  }
  return true;
}

}  // namespace

const char* frameFormatName(FrameFormat f) { return f == FrameFormat::kPng ? "png" : "raw"; }
const char* frameFormatExtension(FrameFormat f) { return f == FrameFormat::kPng ? ".png" : ".pgm"; }
std::optional<FrameFormat> parseFrameFormat(std::string_view name) {
  if (name == "png") return FrameFormat::kPng;
  if (name == "raw") return FrameFormat::kRaw;
  return std::nullopt;
}

std::string formatHeader(const RecordingHeader& h) {
  std::ostringstream o;
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", h.frame_rate_hz);
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(h.config_hash));
  o << "ssl-homing-recording " << kManifestVersion << "\n"
    << "camera " << h.width << " " << h.height << " " << fps << "\n"
    << "frames " << frameFormatName(h.format) << "\n"
    << "start_ns " << h.start_ns << "\n"
    << "tick_ns " << h.tick_ns << "\n"
    << "config_hash " << hash << "\n";
  if (!h.config_path.empty()) o << "config " << h.config_path << "\n";
  if (!h.sim_vehicle_path.empty()) o << "sim_vehicle " << h.sim_vehicle_path << "\n";
  if (!h.sim_world_path.empty()) o << "sim_world " << h.sim_world_path << "\n";
  return o.str();
}

std::string formatFrameLine(const ManifestFrame& f) {
  return "frame " + std::to_string(f.index) + " " + std::to_string(f.sequence) + " " +
         std::to_string(f.t_capture_ns) + " " + f.file;
}

std::string formatEndLine(const RecordingEnd& e) {
  return "end " + std::to_string(e.end_ns) + " frames " + std::to_string(e.frames) + " skipped " +
         std::to_string(e.skipped) + " dropped " + std::to_string(e.dropped) + " can " +
         std::to_string(e.can) + " can_dropped " + std::to_string(e.can_dropped) +
         " write_errors " + std::to_string(e.write_errors);
}

Result<Manifest> parseManifest(std::istream& in, const std::string& name) {
  Manifest m;
  m.path = name;
  std::string line;
  int n = 0;
  bool have_magic = false, have_camera = false, have_frames = false, have_start = false;
  auto at = [&](int line_number, const std::string& msg) {
    return name + ":" + std::to_string(line_number) + ": " + msg;
  };
  while (std::getline(in, line)) {
    ++n;
    const std::vector<std::string_view> t = tokens(line);
    if (t.empty() || t[0].front() == '#') continue;
    const std::string_view key = t[0];
    if (!have_magic) {
      int version = 0;
      if (key != "ssl-homing-recording" || t.size() != 2 || !number(t[1], version)) {
        return Error{at(n, "not an ssl-homing recording (expected \"ssl-homing-recording " +
                               std::to_string(kManifestVersion) + "\")")};
      }
      if (version != kManifestVersion) {
        return Error{at(n, "recording format version " + std::to_string(version) +
                               ", this program reads version " + std::to_string(kManifestVersion))};
      }
      have_magic = true;
      continue;
    }
    RecordingHeader& h = m.header;
    if (key == "frame") {
      if (!have_camera || !have_frames || !have_start) {
        return Error{at(n, "frame line before the header's camera, frames and start_ns lines")};
      }
      ManifestFrame f;
      f.line = n;
      if (t.size() != 5 || !number(t[1], f.index) || !number(t[2], f.sequence) ||
          !number(t[3], f.t_capture_ns)) {
        m.errors.push_back(at(n, "frame: expected \"frame INDEX SEQUENCE T_CAPTURE_NS FILE\""));
        continue;
      }
      f.file = std::string(t[4]);
      if (!safeRelativePath(f.file)) {
        m.errors.push_back(
            at(n, "frame: file \"" + f.file + "\" must be a relative path inside the recording"));
        continue;
      }
      if (!m.frames.empty() &&
          (f.index <= m.frames.back().index || f.t_capture_ns < m.frames.back().t_capture_ns)) {
        m.errors.push_back(at(n, "frame " + std::to_string(f.index) +
                                     ": index or capture time goes backwards (after frame " +
                                     std::to_string(m.frames.back().index) + ")"));
        continue;
      }
      m.frames.push_back(std::move(f));
    } else if (key == "camera") {
      double fps = 0.0;
      if (t.size() != 4 || !number(t[1], h.width) || !number(t[2], h.height) ||
          !realNumber(t[3], fps) || h.width <= 0 || h.height <= 0 || h.width > 16384 ||
          h.height > 16384 || !(fps >= 0.0)) {
        return Error{at(n, "camera: expected \"camera WIDTH HEIGHT FPS\" (sizes 1..16384)")};
      }
      h.frame_rate_hz = fps;
      have_camera = true;
    } else if (key == "frames") {
      const std::optional<FrameFormat> f =
          t.size() == 2 ? parseFrameFormat(t[1]) : std::optional<FrameFormat>{};
      if (!f) return Error{at(n, "frames: expected \"frames png\" or \"frames raw\"")};
      h.format = *f;
      have_frames = true;
    } else if (key == "start_ns" || key == "tick_ns") {
      std::int64_t v = 0;
      if (t.size() != 2 || !number(t[1], v) || (key == "tick_ns" && v < 0)) {
        return Error{at(n, std::string(key) + ": expected an integer (ns)")};
      }
      if (key == "start_ns") {
        h.start_ns = v;
        have_start = true;
      } else {
        h.tick_ns = v;
      }
    } else if (key == "config_hash") {
      if (t.size() != 2 || !number(t[1], h.config_hash, 16)) {
        return Error{at(n, "config_hash: expected 16 hex digits")};
      }
    } else if (key == "config") {
      h.config_path = restOf(line, key);
    } else if (key == "sim_vehicle") {
      h.sim_vehicle_path = restOf(line, key);
    } else if (key == "sim_world") {
      h.sim_world_path = restOf(line, key);
    } else if (key == "end") {
      RecordingEnd e;
      bool ok = t.size() == 14 && number(t[1], e.end_ns);
      const std::pair<const char*, std::uint64_t*> fields[] = {
          {"frames", &e.frames},           {"skipped", &e.skipped},
          {"dropped", &e.dropped},         {"can", &e.can},
          {"can_dropped", &e.can_dropped}, {"write_errors", &e.write_errors}};
      for (std::size_t i = 0; ok && i < 6; ++i) {
        ok = t[2 + 2 * i] == fields[i].first && number(t[3 + 2 * i], *fields[i].second);
      }
      if (!ok) {
        m.errors.push_back(at(n,
                              "end: expected \"end END_NS frames N skipped N dropped N can N "
                              "can_dropped N write_errors N\""));
        continue;
      }
      m.end = e;
    } else {
      std::string shown(key.substr(0, 40));
      m.errors.push_back(
          at(n, "unknown record \"" + shown + "\" (expected frame, end or a header line)"));
    }
  }
  if (in.bad()) return Error{name + ": read error"};
  if (!have_magic) return Error{name + ": empty (not an ssl-homing recording)"};
  if (!have_camera) return Error{name + ": no camera line"};
  if (!have_frames) return Error{name + ": no frames line"};
  if (!have_start) return Error{name + ": no start_ns line"};
  return m;
}

Result<Manifest> loadManifest(const std::string& dir) {
  const std::string path = dir + "/" + kManifestFile;
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open (is " + dir + " a recording?)"};
  return parseManifest(in, path);
}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

Result<std::uint64_t> hashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open"};
  std::ostringstream s;
  s << in.rdbuf();
  return fnv1a64(s.str());
}

}  // namespace ssl::recording
