// Target renderer: supersampled ray casting onto the sheet plane, then per-pixel shading.
#include "render/target_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

namespace ssl::render {
namespace {

// Range given to rays that miss the target plane: far enough that the water's veiling light
// dominates when attenuation is on, as for open water behind the target.
constexpr double kMissRange_m = 10.0;
// Largest output accepted by renderSheet (same order as the image reader's limit).
constexpr double kMaxSheetPixels = static_cast<double>(std::int64_t{1} << 26);

// The sheet with everything that does not change per sample precomputed (squared radii,
// 1 / log p), so the per-sample cost is a few multiplies and, inside a pattern, one log.
class SheetModel {
 public:
  explicit SheetModel(const TargetGeometry& target,
                      SheetTexture texture = SheetTexture::kSelfSimilar, double ring_period_m = 0.0)
      : texture_(texture),
        inv_half_period_(ring_period_m > 0.0 ? 2.0 / ring_period_m : 0.0),
        x0_m_(target.sheet.centre_m.x() - target.sheet.width_m / 2.0),
        x1_m_(target.sheet.centre_m.x() + target.sheet.width_m / 2.0),
        y0_m_(target.sheet.centre_m.y() - target.sheet.height_m / 2.0),
        y1_m_(target.sheet.centre_m.y() + target.sheet.height_m / 2.0),
        p_(target.p),
        inv_log_p_(target.p > 0.0 && target.p < 1.0 ? 1.0 / std::log(target.p) : 0.0) {
    for (const Pattern& pat : target.patterns) {
      if (count_ == discs_.size()) break;
      discs_[count_++] =
          Disc{pat.centre_m.x(), pat.centre_m.y(), pat.radius_m, pat.radius_m * pat.radius_m};
    }
  }

  [[nodiscard]] float reflectance(double x_m, double y_m) const {
    if (!(x_m >= x0_m_ && x_m <= x1_m_ && y_m >= y0_m_ && y_m <= y1_m_)) return -1.0F;
    for (std::size_t i = 0; i < count_; ++i) {
      const Disc& d = discs_[i];
      const double dx = x_m - d.cx_m;
      const double dy = y_m - d.cy_m;
      const double rho2 = dx * dx + dy * dy;
      if (rho2 <= d.r2_m2) {
        if (texture_ == SheetTexture::kRings) return rings(std::sqrt(rho2));
        return wave(std::sqrt(rho2) / d.r_m);
      }
    }
    return 1.0F;
  }

 private:
  struct Disc {
    double cx_m, cy_m, r_m, r2_m2;
  };

  // Same as selfSimilarWave() but with 1 / log p precomputed (one log per sample, not two).
  [[nodiscard]] float wave(double x) const {
    if (inv_log_p_ == 0.0) return selfSimilarWave(x, p_);
    if (x <= 0.0 || x > 1.0) return 1.0F;
    const double l = std::log(x) * inv_log_p_;
    return static_cast<float>(std::floor(2.0 * (l - std::floor(l))));
  }

  // Concentric rings of constant width: ink from the centre out to half a period, paper to
  // the next, and so on.
  [[nodiscard]] float rings(double rho_m) const {
    return static_cast<float>(static_cast<std::int64_t>(std::floor(rho_m * inv_half_period_)) % 2);
  }

  SheetTexture texture_;
  double inv_half_period_;
  double x0_m_, x1_m_, y0_m_, y1_m_;
  double p_;
  double inv_log_p_;
  // A valid target has 3 patterns; room for a few more keeps odd test targets renderable
  // without a heap allocation per render.
  std::array<Disc, 8> discs_{};
  std::size_t count_ = 0;
};

// Sub-pixel offsets of an n x n grid about the pixel centre: (k + 0.5) / n - 0.5.
std::vector<double> subOffsets(int n) {
  std::vector<double> off(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) off[static_cast<std::size_t>(k)] = (k + 0.5) / n - 0.5;
  return off;
}

// Separable Gaussian blur with clamp-to-edge borders, in place on a float buffer.
void gaussianBlur(std::vector<float>& buf, int width, int height, float sigma_px) {
  const int radius = static_cast<int>(std::ceil(3.0F * sigma_px));
  if (radius <= 0) return;
  std::vector<float> kernel(static_cast<std::size_t>(2 * radius + 1));
  float sum = 0.0F;
  for (int i = -radius; i <= radius; ++i) {
    const float w = std::exp(-0.5F * static_cast<float>(i * i) / (sigma_px * sigma_px));
    kernel[static_cast<std::size_t>(i + radius)] = w;
    sum += w;
  }
  for (float& w : kernel) w /= sum;

  std::vector<float> tmp(buf.size());
  const auto idx = [width](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float acc = 0.0F;
      for (int i = -radius; i <= radius; ++i) {
        const int xi = std::clamp(x + i, 0, width - 1);
        acc += kernel[static_cast<std::size_t>(i + radius)] * buf[idx(xi, y)];
      }
      tmp[idx(x, y)] = acc;
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float acc = 0.0F;
      for (int i = -radius; i <= radius; ++i) {
        const int yi = std::clamp(y + i, 0, height - 1);
        acc += kernel[static_cast<std::size_t>(i + radius)] * tmp[idx(x, yi)];
      }
      buf[idx(x, y)] = acc;
    }
  }
}

// Bilinear sample of `bg` for frame pixel (x, y) of a width x height frame (pixel centres
// mapped onto pixel centres, clamped at the borders).
float backgroundAt(ImageView<const std::uint8_t> bg, int x, int y, int width, int height) {
  const double bx = std::clamp((x + 0.5) * bg.width / width - 0.5, 0.0, bg.width - 1.0);
  const double by = std::clamp((y + 0.5) * bg.height / height - 0.5, 0.0, bg.height - 1.0);
  const int x0 = static_cast<int>(bx);
  const int y0 = static_cast<int>(by);
  const int x1 = std::min(x0 + 1, bg.width - 1);
  const int y1 = std::min(y0 + 1, bg.height - 1);
  const double fx = bx - x0;
  const double fy = by - y0;
  const double top = bg.at(x0, y0) * (1.0 - fx) + bg.at(x1, y0) * fx;
  const double bottom = bg.at(x0, y1) * (1.0 - fx) + bg.at(x1, y1) * fx;
  return static_cast<float>(top * (1.0 - fy) + bottom * fy);
}

std::uint8_t toDn(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0F, 255.0F)));
}

}  // namespace

float sheetReflectance(const TargetGeometry& target, double x_m, double y_m) {
  return SheetModel(target).reflectance(x_m, y_m);
}

Eigen::Isometry3d poseFacingCamera(double range_m, double roll_rad, double tilt_rad,
                                   double offset_x_m, double offset_y_m) {
  // With roll = tilt = 0 the target axes equal the camera axes: x right, y down, z away from
  // the camera, so the camera looks at the printed face.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(offset_x_m, offset_y_m, range_m);
  return T;
}

Image<std::uint8_t> renderTarget(const TargetGeometry& target, const PinholeIntrinsics& camera,
                                 const Eigen::Isometry3d& T_cam_target,
                                 const RenderOptions& options) {
  const int width = camera.width;
  const int height = camera.height;
  if (width <= 0 || height <= 0 || !(camera.fx > 0.0) || !(camera.fy > 0.0)) return {};
  const int n = std::clamp(options.supersample, 1, 16);
  const SheetModel sheet(target);
  const std::vector<double> sub = subOffsets(n);

  // Everything in the target frame: camera centre o and ray direction d(u, v) = a + u b + v c
  // (linear in the pixel coordinates, so a row only adds multiples of b).
  const Eigen::Matrix3d R_target_cam = T_cam_target.linear().transpose();
  const Eigen::Vector3d o = -R_target_cam * T_cam_target.translation();
  const Eigen::Vector3d b = R_target_cam.col(0) / camera.fx;
  const Eigen::Vector3d c = R_target_cam.col(1) / camera.fy;
  const Eigen::Vector3d a = R_target_cam.col(2) - camera.cx * b - camera.cy * c;
  // z is into the sheet, so the printed face is visible only from z < 0.
  const bool sees_front = o.z() < 0.0;

  const float mid_dn = 0.5F * (options.paper_dn + options.ink_dn);
  const float paper_dn = mid_dn + options.contrast * (options.paper_dn - mid_dn);
  const float ink_dn = mid_dn + options.contrast * (options.ink_dn - mid_dn);
  const bool has_bg_image = !options.background_image.empty();
  const float inv_samples = 1.0F / static_cast<float>(n * n);
  const bool attenuate = options.attenuation_per_m > 0.0F;
  const float r_max_px = 0.5F * std::hypot(static_cast<float>(width), static_cast<float>(height));

  // The other sheets, each with its ray parameterisation in its own frame. The ray's
  // parameter s is the same in every frame (d has unit z in the camera frame), so the nearest
  // face is the smallest s.
  struct Other {
    SheetModel model;
    Eigen::Vector3d o, a, b, c;
    bool sees_front;
  };
  std::vector<Other> others;
  others.reserve(options.other_sheets.size());
  for (const SceneSheet& sh : options.other_sheets) {
    if (sh.geometry == nullptr) continue;
    const Eigen::Matrix3d R = sh.T_cam_sheet.linear().transpose();
    Other ot{SheetModel(*sh.geometry, sh.texture, sh.ring_period_m),
             -R * sh.T_cam_sheet.translation(),
             Eigen::Vector3d::Zero(),
             R.col(0) / camera.fx,
             R.col(1) / camera.fy,
             false};
    ot.a = R.col(2) - camera.cx * ot.b - camera.cy * ot.c;
    ot.sees_front = ot.o.z() < 0.0;
    others.push_back(ot);
  }

  std::vector<float> buf(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    float* out = buf.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x = 0; x < width; ++x) {
      const float bg_dn = has_bg_image ? backgroundAt(options.background_image, x, y, width, height)
                                       : options.background_dn;
      float sum_dn = 0.0F;
      double sum_range_m = 0.0;
      for (int sy = 0; sy < n; ++sy) {
        const Eigen::Vector3d row_dir = a + (y + sub[static_cast<std::size_t>(sy)]) * c;
        for (int sx = 0; sx < n; ++sx) {
          const double px = x + sub[static_cast<std::size_t>(sx)];
          const Eigen::Vector3d d = row_dir + px * b;
          // Ray o + s d meets z = 0 at s = -o.z / d.z; s > 0 means in front of the camera.
          const double s = d.z() != 0.0 ? -o.z() / d.z() : -1.0;
          if (!others.empty()) {
            // The nearest printed face among the target and the other sheets.
            double best_s = std::numeric_limits<double>::infinity();
            float best_refl = -1.0F;
            if (s > 0.0 && sees_front) {
              best_refl = sheet.reflectance(o.x() + s * d.x(), o.y() + s * d.y());
              if (best_refl >= 0.0F) best_s = s;
            }
            const double py = y + sub[static_cast<std::size_t>(sy)];
            for (const Other& ot : others) {
              const Eigen::Vector3d dk = ot.a + px * ot.b + py * ot.c;
              const double sk = dk.z() != 0.0 ? -ot.o.z() / dk.z() : -1.0;
              if (!(sk > 0.0) || !(sk < best_s) || !ot.sees_front) continue;
              const float r = ot.model.reflectance(ot.o.x() + sk * dk.x(), ot.o.y() + sk * dk.y());
              if (r >= 0.0F) {
                best_s = sk;
                best_refl = r;
              }
            }
            if (best_s < std::numeric_limits<double>::infinity()) {
              sum_range_m += best_s * d.norm();
              sum_dn += ink_dn + best_refl * (paper_dn - ink_dn);
              continue;
            }
          }
          if (!(s > 0.0)) {
            sum_dn += bg_dn;
            sum_range_m += kMissRange_m;
            continue;
          }
          // d has unit z in the camera frame, so |d| s is the Euclidean range.
          sum_range_m += s * d.norm();
          const float refl =
              sees_front ? sheet.reflectance(o.x() + s * d.x(), o.y() + s * d.y()) : -1.0F;
          sum_dn += refl < 0.0F ? bg_dn : ink_dn + refl * (paper_dn - ink_dn);
        }
      }
      float v = sum_dn * inv_samples;
      if (attenuate) {
        const float range_m = static_cast<float>(sum_range_m) * inv_samples;
        const float t = std::exp(-options.attenuation_per_m * range_m);
        v = v * t + options.backscatter_dn * (1.0F - t);
      }
      if (options.spot_falloff != 0.0F) {
        const float r = std::hypot(static_cast<float>(x) - options.spot_x,
                                   static_cast<float>(y) - options.spot_y) /
                        r_max_px;
        v *= 1.0F - options.spot_falloff * r * r;
      }
      out[x] = v;
    }
  }

  if (options.blur_sigma_px > 0.0F) gaussianBlur(buf, width, height, options.blur_sigma_px);
  if (options.noise_sigma_dn > 0.0F) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<float> noise(0.0F, options.noise_sigma_dn);
    for (float& v : buf) v += noise(rng);
  }

  Image<std::uint8_t> img(width, height);
  for (int y = 0; y < height; ++y) {
    const float* in = buf.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    std::uint8_t* row = img.view().row(y);
    for (int x = 0; x < width; ++x) row[x] = toDn(in[x]);
  }
  return img;
}

Image<std::uint8_t> renderSheet(const TargetGeometry& target, double px_per_mm, int supersample) {
  if (!(px_per_mm > 0.0) || !std::isfinite(px_per_mm)) return {};
  const double w_px = std::round(target.sheet.width_m * 1000.0 * px_per_mm);
  const double h_px = std::round(target.sheet.height_m * 1000.0 * px_per_mm);
  if (!(w_px >= 1.0 && h_px >= 1.0) || w_px * h_px > kMaxSheetPixels) return {};
  const int width = static_cast<int>(w_px);
  const int height = static_cast<int>(h_px);
  const int n = std::clamp(supersample, 1, 16);
  const SheetModel sheet(target);
  const std::vector<double> sub = subOffsets(n);
  const double m_per_px = 1e-3 / px_per_mm;
  // Pixel (0, 0)'s centre is half a pixel inside the sheet's top-left corner.
  const double x0_m = target.sheet.centre_m.x() - target.sheet.width_m / 2.0 + 0.5 * m_per_px;
  const double y0_m = target.sheet.centre_m.y() - target.sheet.height_m / 2.0 + 0.5 * m_per_px;

  Image<std::uint8_t> img(width, height);
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = img.view().row(y);
    for (int x = 0; x < width; ++x) {
      float sum = 0.0F;
      for (int sy = 0; sy < n; ++sy) {
        const double ym = y0_m + (y + sub[static_cast<std::size_t>(sy)]) * m_per_px;
        for (int sx = 0; sx < n; ++sx) {
          const double xm = x0_m + (x + sub[static_cast<std::size_t>(sx)]) * m_per_px;
          // Samples on the sheet's very edge can round outside it: count them as paper.
          sum += std::max(sheet.reflectance(xm, ym), 0.0F);
        }
      }
      row[x] = toDn(255.0F * sum / static_cast<float>(n * n));
    }
  }
  return img;
}

}  // namespace ssl::render
