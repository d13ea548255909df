// Camera extrinsics YAML: translation and mounting angles relative to a forward-looking camera.
#include "config/extrinsics_yaml.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "config/extrinsics_reader.hpp"

namespace ssl::config {
namespace {

using detail::describe;
using detail::Entries;
using detail::Failure;
using detail::lineOf;

std::optional<Failure> vector3(const YAML::Node& node, const std::string& field, int fallback,
                               std::array<double, 3>* out) {
  const int line = lineOf(node, fallback);
  if (!node.IsSequence() || node.size() != 3) {
    return Failure{line, field + ": expected a list of 3 numbers, got " + describe(node)};
  }
  for (std::size_t i = 0; i < 3; ++i) {
    double v = 0.0;
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], v) || !std::isfinite(v)) {
      return Failure{lineOf(node[i], line), field + "[" + std::to_string(i) +
                                                "]: expected a finite number, got " +
                                                describe(node[i])};
    }
    (*out)[i] = v;
  }
  return std::nullopt;
}

}  // namespace

Eigen::Matrix3d nominalForwardCamera() {
  // Columns: the camera's x (image right) = vehicle y, y (image down) = vehicle z,
  // z (optical axis) = vehicle x.
  Eigen::Matrix3d R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return R;
}

namespace detail {

std::optional<Failure> readExtrinsics(const YAML::Node& node, const std::string& path, int line,
                                      Eigen::Isometry3d* out) {
  Entries e;
  if (auto f = entries(node, path, line, {"translation_m", "mount_rpy_deg"}, &e)) return f;
  const std::string prefix = path.empty() ? "" : path + ".";
  if (auto f = requireKeys(e, path, {"translation_m"}, lineOf(node, line))) return f;
  std::array<double, 3> t{};
  if (auto f = vector3(e.nodes["translation_m"], prefix + "translation_m", e.lines["translation_m"],
                       &t)) {
    return f;
  }
  std::array<double, 3> rpy{};
  if (e.nodes.count("mount_rpy_deg") != 0) {
    if (auto f = vector3(e.nodes["mount_rpy_deg"], prefix + "mount_rpy_deg",
                         e.lines["mount_rpy_deg"], &rpy)) {
      return f;
    }
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Matrix3d mount = (Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  out->setIdentity();
  out->linear() = mount * nominalForwardCamera();
  out->translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return std::nullopt;
}

}  // namespace detail

Result<Eigen::Isometry3d> parseExtrinsicsYaml(const std::string& text, const std::string& name) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (auto err = detail::parseDocument(text, name, [&](const YAML::Node& root) {
        return detail::readExtrinsics(root, "", 1, &T);
      })) {
    return *err;
  }
  return T;
}

}  // namespace ssl::config

namespace ssl::config {

Result<Eigen::Isometry3d> loadExtrinsicsYaml(const std::string& path) {
  Result<std::string> text = detail::readFile(path);
  if (!text) return text.error();
  return parseExtrinsicsYaml(*text, path);
}

}  // namespace ssl::config
