// JSON Lines output of ssl-detect: escaping and formatting (no JSON library needed for this).
#include "ssl_detect/landmark_json.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace ssl::app {
namespace {

// Length of the valid UTF-8 sequence starting at s[i] (RFC 3629: no overlongs, no
// surrogates, at most U+10FFFF), or 0 if the byte there does not start one.
std::size_t utf8SequenceLength(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80;
  unsigned char hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong
    if (b0 == 0xED) hi = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong
    if (b0 == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::string jsonString(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '"';
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8SequenceLength(text, i);
      if (n == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(text.substr(i, n));
        i += n;
      }
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          std::array<char, 8> buf{};
          (void)std::snprintf(buf.data(), buf.size(), "\\u%04x", static_cast<unsigned>(c));
          out += buf.data();
        } else {
          out += static_cast<char>(c);
        }
    }
    ++i;
  }
  out += '"';
  return out;
}

std::string jsonNumber(double value, int decimals) {
  if (!std::isfinite(value)) return "null";
  std::array<char, 64> buf{};
  const int n = std::snprintf(buf.data(), buf.size(), "%.*f", decimals, value);
  // Larger than 1e50 cannot come from an image; print it with an exponent rather than cut it.
  if (n < 0 || static_cast<std::size_t>(n) >= buf.size()) {
    (void)std::snprintf(buf.data(), buf.size(), "%.*e", decimals, value);
  }
  std::string s(buf.data());
  // "-0.000" is valid JSON but reads as a sign error in a coordinate.
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

namespace {

std::string vectorJson(std::initializer_list<double> v, int decimals) {
  std::string out = "[";
  bool first = true;
  for (double x : v) {
    if (!first) out += ", ";
    first = false;
    out += jsonNumber(x, decimals);
  }
  return out + "]";
}

}  // namespace

std::string poseJson(const geometry::PoseEstimate& pose) {
  std::string out = "{\"case\": " + std::to_string(pose.landmark_case);
  if (pose.landmark_case == 0) return out + "}";
  const Eigen::Vector3d& b = pose.bearing_cam;
  out += ", \"bearing\": " + vectorJson({b.x(), b.y(), b.z()}, 6) +
         ", \"range_m\": " + jsonNumber(pose.range_m, 4) +
         ", \"range_sigma_m\": " + jsonNumber(pose.range_sigma_m, 4);
  if (pose.num_candidates > 0) {  // case 3 (P3P), or case 2 with both outlines measured
    out += ", \"candidates\": [";
    for (int i = 0; i < pose.num_candidates; ++i) {
      const geometry::PoseCandidate& c = pose.candidates[static_cast<std::size_t>(i)];
      if (i > 0) out += ", ";
      const Eigen::Quaterniond& q = c.q_cam_target;
      const Eigen::Vector3d& t = c.t_cam_target;
      out += "{\"q\": " + vectorJson({q.w(), q.x(), q.y(), q.z()}, 6) +
             ", \"t\": " + vectorJson({t.x(), t.y(), t.z()}, 4) +
             ", \"reprojection_px\": " + jsonNumber(c.reprojection_px, 3) +
             ", \"outline_error\": " + jsonNumber(c.shape_error, 4) + "}";
    }
    out += "]";
  }
  if (pose.landmark_case == 1 && pose.circle.count > 0) {
    // The lone pattern's centre and plane normal (target +z, into the sheet), two-fold.
    out += ", \"circle\": {\"pattern\": \"";
    out += pose.circle_role == PatternRole::kSmall ? "small" : "large";
    out += "\", \"solutions\": [";
    for (int i = 0; i < pose.circle.count; ++i) {
      const geometry::CirclePose& c = pose.circle.solutions[static_cast<std::size_t>(i)];
      if (i > 0) out += ", ";
      out +=
          "{\"centre\": " + vectorJson({c.centre_cam.x(), c.centre_cam.y(), c.centre_cam.z()}, 4) +
          ", \"normal\": " + vectorJson({c.normal_cam.x(), c.normal_cam.y(), c.normal_cam.z()}, 5) +
          "}";
    }
    out += "]}";
  }
  return out + "}";
}

std::string landmarksJson(std::string_view image, int width, int height,
                          const LandmarkList& landmarks, const geometry::PoseEstimate* pose) {
  std::string out = "{\"image\": " + jsonString(image) + ", \"width\": " + std::to_string(width) +
                    ", \"height\": " + std::to_string(height) + ", \"landmarks\": [";
  bool first = true;
  for (const Landmark& l : landmarks) {
    if (!first) out += ", ";
    first = false;
    out += "{\"x\": " + jsonNumber(static_cast<double>(l.x), 3) +
           ", \"y\": " + jsonNumber(static_cast<double>(l.y), 3) +
           ", \"score\": " + jsonNumber(static_cast<double>(l.score), 4) +
           ", \"radius_px\": " + jsonNumber(static_cast<double>(l.radius_px), 3) +
           ", \"profile_fit\": " + jsonNumber(static_cast<double>(l.profile_fit), 4) +
           ", \"window\": " + std::to_string(l.window) +
           ", \"role\": " + jsonString(toString(l.role)) + "}";
  }
  out += "]";
  if (pose != nullptr) out += ", \"pose\": " + poseJson(*pose);
  out += "}";
  return out;
}

}  // namespace ssl::app
