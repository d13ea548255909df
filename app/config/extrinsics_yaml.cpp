// Camera extrinsics YAML: translation and mounting angles relative to a forward-looking camera.
#include "config/extrinsics_yaml.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "config/extrinsics_reader.hpp"
#include "yaml/document.hpp"
#include "yaml/node_text.hpp"
#include "yaml/read_file.hpp"
#include "yaml/section.hpp"

namespace ssl::config {
namespace {

using yaml::Fail;
using yaml::Section;

// Three finite numbers: "expected a list of 3 numbers".
Fail vector3(const yaml::Value& v, std::array<double, 3>* out) {
  if (!v.isList() || v.size() != 3) {
    return v.bad("expected a list of 3 numbers, got " + yaml::describe(v.node()));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (auto f = v.item(i).real(&(*out)[i])) return f;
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

yaml::Fail readExtrinsics(const YAML::Node& node, const std::string& path, int line,
                          Eigen::Isometry3d* out) {
  Section s;
  if (auto f = Section::open(node, path, line, {"translation_m", "mount_rpy_deg"}, &s,
                             yaml::Style{yaml::Style::At::kValue})) {
    return f;
  }
  if (auto f = s.require({"translation_m"})) return f;
  std::array<double, 3> t{};
  if (auto f = vector3(s.value("translation_m"), &t)) return f;
  std::array<double, 3> rpy{};
  if (s.has("mount_rpy_deg")) {
    if (auto f = vector3(s.value("mount_rpy_deg"), &rpy)) return f;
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
  if (auto err = yaml::parseDocument(text, name, [&](const YAML::Node& root) {
        return detail::readExtrinsics(root, "", 1, &T);
      })) {
    return *err;
  }
  return T;
}

}  // namespace ssl::config

namespace ssl::config {

Result<Eigen::Isometry3d> loadExtrinsicsYaml(const std::string& path) {
  Result<std::string> text = yaml::readFile(path);
  if (!text) return text.error();
  return parseExtrinsicsYaml(*text, path);
}

}  // namespace ssl::config
