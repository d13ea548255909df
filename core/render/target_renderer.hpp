// Renders the printed target as seen by a pinhole camera, with underwater degradations.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <span>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "target/target.hpp"

namespace ssl::render {

// Ideal pinhole intrinsics (no distortion): u = fx * X / Z + cx, v = fy * Y / Z + cy, pixel
// (0, 0) the centre of the top-left pixel. The geometry module's camera models will replace
// this for distorted lenses.
struct PinholeIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 500.0;
  double fy = 500.0;
  double cx = 319.5;
  double cy = 239.5;
};

// How a sheet's discs are printed: the self-similar wave s_p (the target's patterns), or
// plain concentric rings of constant width (a ring-like texture: periodic in the radius, not
// in its logarithm, so not self-similar; a false target for the detector).
enum class SheetTexture : std::uint8_t { kSelfSimilar, kRings };

// A sheet in the scene besides the target (scenario E's false targets): its own geometry
// (sheet and discs; any number of patterns up to 8, roles ignored), its texture and its pose
// (target frame -> camera frame, as renderTarget's T_cam_target). Where several sheets are
// on a ray, the nearest printed face is drawn.
struct SceneSheet {
  const TargetGeometry* geometry = nullptr;  // not owned; must outlive the render call
  SheetTexture texture = SheetTexture::kSelfSimilar;
  double ring_period_m = 0.02;  // kRings: one ink and one paper ring per period, ink at centre
  Eigen::Isometry3d T_cam_sheet = Eigen::Isometry3d::Identity();
};

// Everything the water and the optics do to the image. Defaults give a clean render.
struct RenderOptions {
  // Samples per pixel along each axis (n x n supersampling); 4 is enough for the bands
  // down to ~1 px, the innermost bands alias to grey anyway (as in a real camera).
  int supersample = 4;
  // Intensities (DN, 0-255) of the paper and of the ink, before everything below.
  float paper_dn = 230.0F;
  float ink_dn = 25.0F;
  // Scales the target's contrast about its mid-grey: 1 = full, 0.2 = faded/dim.
  float contrast = 1.0F;
  // Beer-Lambert attenuation coefficient c (1/m) and veiling light B_inf (DN):
  // I = I_obj * exp(-c * range) + B_inf * (1 - exp(-c * range)). c = 0 disables.
  float attenuation_per_m = 0.0F;
  float backscatter_dn = 0.0F;
  // Uneven lighting: gain = 1 - spot_falloff * (r / r_max)^2, r the image distance from
  // (spot_x, spot_y) in pixels, r_max the image half-diagonal. 0 disables.
  float spot_falloff = 0.0F;
  float spot_x = 320.0F;
  float spot_y = 240.0F;
  // Gaussian blur sigma (px), applied after shading; 0 disables.
  float blur_sigma_px = 0.0F;
  // Additive Gaussian noise sigma (DN); 0 disables. Deterministic for a given seed.
  float noise_sigma_dn = 0.0F;
  std::uint64_t seed = 1;
  // Background seen where rays miss the sheet: uniform grey, or a background image
  // (resampled to the frame size) when background_image is not empty.
  float background_dn = 90.0F;
  ImageView<const std::uint8_t> background_image{};
  // Other sheets in the scene (not owned). Empty: the target alone, as before.
  std::span<const SceneSheet> other_sheets{};
};

// Renders `target` seen from a camera whose pose is T_cam_target (target frame -> camera
// frame: x right, y down, z forward). Output is 8-bit, intrinsics.width x intrinsics.height.
// Allocates its own output (test and simulator use, not the detection path).
Image<std::uint8_t> renderTarget(const TargetGeometry& target, const PinholeIntrinsics& camera,
                                 const Eigen::Isometry3d& T_cam_target,
                                 const RenderOptions& options = {});

// Convenience pose: the target centred `range_m` ahead on the optical axis, rotated in plane
// by `roll_rad` (about the optical axis) and tilted by `tilt_rad` about the target's x axis,
// with its centroid at (offset_x_m, offset_y_m, range_m) in the camera frame. With roll =
// tilt = 0 the target axes are the camera axes (z away from the camera: the printed face is
// seen); tilt = pi shows the blank back of the sheet, which renders as background.
Eigen::Isometry3d poseFacingCamera(double range_m, double roll_rad = 0.0, double tilt_rad = 0.0,
                                   double offset_x_m = 0.0, double offset_y_m = 0.0);

// The fronto-parallel sheet rendered at `px_per_mm` (what `ssl-target --pgm` prints).
Image<std::uint8_t> renderSheet(const TargetGeometry& target, double px_per_mm,
                                int supersample = 4);

// Intensity of the printed sheet at target-frame point (x_m, y_m): 1 paper, 0 ink, and
// -1 off the sheet. The single source of truth for what the target looks like.
float sheetReflectance(const TargetGeometry& target, double x_m, double y_m);

}  // namespace ssl::render
