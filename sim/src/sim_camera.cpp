// SimCamera: camera pose from the vehicle state, rendering through core/render, sensor noise.
#include "sim/sim_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "geometry/camera_model.hpp"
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

bool hasDistortion(const CameraParams& p) {
  return std::any_of(p.distortion.begin(), p.distortion.end(), [](double k) { return k != 0.0; });
}

Result<geometry::CameraModel> lensOf(const CameraParams& p) {
  const render::PinholeIntrinsics& k = p.intrinsics;
  return geometry::CameraModel::create({k.width, k.height, k.fx, k.fy, k.cx, k.cy},
                                       geometry::DistortionModel::kPlumbBob, p.distortion);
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
  if (hasDistortion(p)) {
    Result<geometry::CameraModel> lens = lensOf(p);
    if (!lens) return "distortion: " + lens.error().message;
  }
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
  if (!hasDistortion(params)) return;
  Result<geometry::CameraModel> lens = lensOf(params);
  if (!lens) return;  // validateCamera refuses it; render() then draws the ideal camera
  // Each image pixel's ideal (undistorted) pixel, then the canvas that holds them all.
  const render::PinholeIntrinsics& k = params.intrinsics;
  remap_.assign(2 * static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height),
                std::numeric_limits<float>::quiet_NaN());
  double x0 = 0.0, y0 = 0.0, x1 = k.width - 1.0, y1 = k.height - 1.0;
  // The canvas is at most 3 image widths and heights: a stronger lens folds back there anyway.
  const double lo_x = -k.width, hi_x = 2.0 * k.width, lo_y = -k.height, hi_y = 2.0 * k.height;
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const std::optional<Eigen::Vector2d> u = lens->undistortPoint(Eigen::Vector2d(x, y));
      if (!u || !(u->x() > lo_x && u->x() < hi_x && u->y() > lo_y && u->y() < hi_y)) continue;
      const std::size_t i = 2 * (static_cast<std::size_t>(y) * k.width + x);
      remap_[i] = static_cast<float>(u->x());
      remap_[i + 1] = static_cast<float>(u->y());
      x0 = std::min(x0, u->x());
      x1 = std::max(x1, u->x());
      y0 = std::min(y0, u->y());
      y1 = std::max(y1, u->y());
    }
  }
  const int left = static_cast<int>(std::ceil(-x0)) + 2;
  const int top = static_cast<int>(std::ceil(-y0)) + 2;
  canvas_ = k;
  canvas_.cx = k.cx + left;
  canvas_.cy = k.cy + top;
  canvas_.width = left + static_cast<int>(std::ceil(x1)) + 3;
  canvas_.height = top + static_cast<int>(std::ceil(y1)) + 3;
  for (std::size_t i = 0; i < remap_.size(); i += 2) {
    remap_[i] += static_cast<float>(left);
    remap_[i + 1] += static_cast<float>(top);
  }
  distorted_ = true;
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
  Image<std::uint8_t> img;
  if (!distorted_) {
    img = render::renderTarget(target_, params_.intrinsics, T, o);
  } else {
    // The ideal view on the canvas, without the lights' falloff (applied below at the image's
    // own pixels, so it is the same with and without a lens), resampled through the lens.
    o.spot_falloff = 0.0F;
    const Image<std::uint8_t> ideal = render::renderTarget(target_, canvas_, T, o);
    const int w = params_.intrinsics.width;
    const int h = params_.intrinsics.height;
    const double r_max_px = 0.5 * std::hypot(w, h);
    img = Image<std::uint8_t>(w, h);
    for (int y = 0; y < h; ++y) {
      std::uint8_t* row = img.view().row(y);
      for (int x = 0; x < w; ++x) {
        const std::size_t i = 2 * (static_cast<std::size_t>(y) * w + x);
        const float u = remap_[i];
        const float v = remap_[i + 1];
        double dn = params_.background_dn;
        if (!std::isnan(u)) {
          const int ux = std::clamp(static_cast<int>(u), 0, canvas_.width - 2);
          const int vy = std::clamp(static_cast<int>(v), 0, canvas_.height - 2);
          const double fx = std::clamp(u - static_cast<float>(ux), 0.0F, 1.0F);
          const double fy = std::clamp(v - static_cast<float>(vy), 0.0F, 1.0F);
          const auto at = [&ideal](int cx, int cy) {
            return static_cast<double>(ideal.view().row(cy)[cx]);
          };
          dn = (at(ux, vy) * (1.0 - fx) + at(ux + 1, vy) * fx) * (1.0 - fy) +
               (at(ux, vy + 1) * (1.0 - fx) + at(ux + 1, vy + 1) * fx) * fy;
        }
        if (params_.spot_falloff != 0.0) {
          const double r =
              std::hypot(x - params_.intrinsics.cx, y - params_.intrinsics.cy) / r_max_px;
          dn *= 1.0 - params_.spot_falloff * r * r;
        }
        row[x] = static_cast<std::uint8_t>(std::lround(std::clamp(dn, 0.0, 255.0)));
      }
    }
  }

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
