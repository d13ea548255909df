// SimCamera: camera pose from the vehicle state, rendering through core/render, sensor noise.
#include "sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "sim/random.hpp"

namespace ssl::sim {
namespace {

// Camera axes in the body frame for a forward-looking mount: x_cam -> body y,
// y_cam -> body z, z_cam -> body x.
Eigen::Matrix3d forwardAxes() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitY();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

std::optional<std::string> nonNegative(const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) return std::string(name) + ": must be >= 0";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validateOptics(const WaterOptics& o) {
  if (auto e = nonNegative("attenuation_per_m", o.attenuation_per_m)) return e;
  if (auto e = nonNegative("backscatter_dn", o.backscatter_dn)) return e;
  return std::nullopt;
}

std::optional<std::string> validateCamera(const CameraParams& p) {
  const render::PinholeIntrinsics& k = p.intrinsics;
  if (k.width <= 0 || k.height <= 0 || k.width > 8192 || k.height > 8192) {
    return "intrinsics: width and height must be in [1, 8192]";
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy)) {
    return "intrinsics: fx and fy must be > 0";
  }
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy)) return "intrinsics: cx and cy must be finite";
  if (!p.position_m.allFinite()) return "position_m: must be finite";
  if (!std::isfinite(p.heading_rad) || !std::isfinite(p.pitch_rad) || !std::isfinite(p.roll_rad)) {
    return "mounting angles must be finite";
  }
  if (!(p.fps > 0.0) || !(p.fps <= 1000.0)) return "fps: must be in (0, 1000]";
  if (p.supersample < 1 || p.supersample > 16) return "supersample: must be in [1, 16]";
  for (const auto& [name, v] : {std::pair{"paper_dn", p.paper_dn}, std::pair{"ink_dn", p.ink_dn},
                                std::pair{"background_dn", p.background_dn}}) {
    if (!(v >= 0.0 && v <= 255.0)) return std::string(name) + ": must be in [0, 255]";
  }
  if (!(p.spot_falloff >= 0.0 && p.spot_falloff <= 1.0)) return "spot_falloff: must be in [0, 1]";
  if (auto e = nonNegative("blur_sigma_px", p.blur_sigma_px)) return e;
  if (auto e = nonNegative("noise_sigma_dn", p.noise_sigma_dn)) return e;
  return std::nullopt;
}

SimCamera::SimCamera(const CameraParams& params, const WaterOptics& optics, TargetGeometry target,
                     std::uint64_t seed)
    : params_(params), optics_(optics), target_(std::move(target)), seed_(seed) {
  T_body_cam_.linear() = (Eigen::AngleAxisd(params.heading_rad, Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(params.pitch_rad, Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(params.roll_rad, Eigen::Vector3d::UnitX()))
                             .toRotationMatrix() *
                         forwardAxes();
  T_body_cam_.translation() = params.position_m;
}

std::int64_t SimCamera::periodNs() const { return std::llround(1e9 / params_.fps); }

FrameEvent SimCamera::frame(std::uint32_t sequence, std::int64_t t_ns, const VehicleState& vehicle,
                            const TargetTrack::State& target) const {
  FrameEvent f;
  f.sequence = sequence;
  f.t_sample_ns = t_ns;
  f.target_present = target.present;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.linear() = vehicle.q_world_body.toRotationMatrix();
  T_world_body.translation() = vehicle.p_world_m;
  f.T_world_cam = T_world_body * T_body_cam_;
  f.T_cam_target = f.T_world_cam.inverse() * target.T_world_target;
  return f;
}

TargetGeometry SimCamera::distractorGeometry(const Distractor& d) {
  TargetGeometry g;
  g.name = d.kind == DistractorKind::kSingleCircle ? "single-circle" : "ring-texture";
  g.p = 0.5;  // the target's self-similarity: a single circle is a true landmark
  g.patterns = {Pattern{PatternRole::kLarge, d.radius_m, Eigen::Vector2d::Zero()}};
  g.sheet = Sheet{2.5 * d.radius_m, 2.5 * d.radius_m, Eigen::Vector2d::Zero()};
  return g;
}

render::SheetTexture SimCamera::distractorTexture(const Distractor& d) {
  return d.kind == DistractorKind::kRingTexture ? render::SheetTexture::kRings
                                                : render::SheetTexture::kSelfSimilar;
}

double SimCamera::distractorRingPeriod(const Distractor& d) { return d.radius_m / 5.0; }

void SimCamera::setDistractors(const std::vector<Distractor>& distractors) {
  distractors_.clear();
  for (const Distractor& d : distractors) {
    distractors_.push_back(PlacedDistractor{distractorGeometry(d), distractorTexture(d),
                                            distractorRingPeriod(d), d.pose.toIsometry()});
  }
}

Image<std::uint8_t> SimCamera::render(const FrameEvent& frame) const {
  render::RenderOptions o;
  o.supersample = params_.supersample;
  o.paper_dn = static_cast<float>(params_.paper_dn);
  o.ink_dn = static_cast<float>(params_.ink_dn);
  o.attenuation_per_m = static_cast<float>(optics_.attenuation_per_m);
  o.backscatter_dn = static_cast<float>(optics_.backscatter_dn);
  o.spot_falloff = static_cast<float>(params_.spot_falloff);
  o.spot_x = static_cast<float>(params_.intrinsics.cx);
  o.spot_y = static_cast<float>(params_.intrinsics.cy);
  o.blur_sigma_px = static_cast<float>(params_.blur_sigma_px);
  o.noise_sigma_dn = 0.0F;  // added below, with a cheaper generator (see the benchmark)
  o.background_dn = static_cast<float>(params_.background_dn);
  o.background_image = background_.view();

  Eigen::Isometry3d T = frame.T_cam_target;
  if (!frame.target_present) {
    // Put the sheet behind the camera, facing away: every ray misses it.
    T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.0, 0.0, -1000.0);
  }
  std::vector<render::SceneSheet> others;
  others.reserve(distractors_.size());
  for (const PlacedDistractor& d : distractors_) {
    others.push_back(render::SceneSheet{&d.geometry, d.texture, d.ring_period_m,
                                        frame.T_world_cam.inverse() * d.T_world_sheet});
  }
  o.other_sheets = others;
  Image<std::uint8_t> img = render::renderTarget(target_, params_.intrinsics, T, o);

  if (params_.noise_sigma_dn > 0.0) {
    Rng rng(deriveSeed(seed_, frame.sequence));
    const auto sigma = static_cast<float>(params_.noise_sigma_dn);
    for (int y = 0; y < img.height(); ++y) {
      std::uint8_t* row = img.view().row(y);
      for (int x = 0; x < img.width(); ++x) {
        const float v = static_cast<float>(row[x]) + sigma * rng.gaussianFast();
        row[x] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0F, 255.0F)));
      }
    }
  }
  return img;
}

}  // namespace ssl::sim
