// SimCamera: the vehicle's forward camera, rendering the target with core/render.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/image.hpp"
#include "base/image_view.hpp"
#include "base/result.hpp"
#include "render/target_renderer.hpp"
#include "sim/target_track.hpp"
#include "sim/vehicle_model.hpp"
#include "target/target.hpp"

namespace ssl::sim {

// The water's optics (a property of the world, not of the camera): Beer-Lambert attenuation
// and the veiling light it tends to (core/render's model).
struct WaterOptics {
  double attenuation_per_m = 0.0;  // c (1/m); scenario D uses 0.3
  double backscatter_dn = 0.0;     // B_inf (DN)
};

// The camera and what it does to the image. The camera frame is OpenCV's (x right, y down,
// z forward). Mounted with zero angles it looks along the body's x axis, image x along body
// y (right) and image y along body z (down); the mounting angles turn it from there.
struct CameraParams {
  render::PinholeIntrinsics intrinsics;
  // The lens's plumb_bob distortion (k1, k2, p1, p2, k3; geometry::CameraModel's math), all
  // zero for an ideal pinhole. A lens the service's calibration may not know of (model
  // mismatch): the frame is rendered ideal on a canvas wide enough for the distorted view,
  // then resampled through the distortion (bilinear), so it costs one remap per frame.
  std::array<double, 5> distortion{};
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // optical centre, body frame
  // Mounting angles about the body axes: heading about z (positive: looks to the right),
  // pitch about y (positive: looks up, as a vehicle's nose-up pitch), roll about x.
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double fps = 20.0;
  // Image model (see render::RenderOptions): samples per pixel per axis (n x n), printed
  // intensities, the background where rays miss the target, the lights' falloff towards
  // the image corners, optical blur and sensor noise (added after rendering, per frame).
  int supersample = 2;
  double paper_dn = 230.0;
  double ink_dn = 25.0;
  double background_dn = 90.0;
  double spot_falloff = 0.0;
  double blur_sigma_px = 0.0;
  double noise_sigma_dn = 0.0;
};

std::optional<std::string> validateCamera(const CameraParams& params);
std::optional<std::string> validateOptics(const WaterOptics& optics);

// A frame that is due: when it was taken and what the camera saw then. Rendering it is a
// separate, costly step (render()), so a caller that drops frames does not pay for them.
struct FrameEvent {
  std::uint32_t sequence = 0;  // 0, 1, 2, ... per run
  std::int64_t t_sample_ns = 0;
  bool target_present = false;
  Eigen::Isometry3d T_cam_target = Eigen::Isometry3d::Identity();  // X_cam = T X_target
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
};

class SimCamera {
 public:
  SimCamera() = default;
  SimCamera(const CameraParams& params, const WaterOptics& optics, TargetGeometry target,
            std::uint64_t seed);

  // Camera-to-body extrinsics: X_body = T_body_cam X_cam.
  [[nodiscard]] const Eigen::Isometry3d& T_body_cam() const { return T_body_cam_; }
  [[nodiscard]] const CameraParams& params() const { return params_; }
  [[nodiscard]] const TargetGeometry& target() const { return target_; }
  [[nodiscard]] std::int64_t periodNs() const;

  // The frame taken at t_ns from `vehicle`, the target as `target` says.
  [[nodiscard]] FrameEvent frame(std::uint32_t sequence, std::int64_t t_ns,
                                 const VehicleState& vehicle,
                                 const TargetTrack::State& target) const;

  // Renders `frame` (width x height 8-bit). The noise of frame n is drawn from its own
  // stream, so a frame renders the same whether or not the frames before it were rendered.
  // Allocates the image (and the renderer's work buffers): a simulator path, not the
  // vehicle's real-time one.
  [[nodiscard]] Image<std::uint8_t> render(const FrameEvent& frame) const;

  // An image shown where rays miss the target (resampled to the frame size); empty: the
  // uniform background_dn. The camera keeps its own copy.
  void setBackground(const Image<std::uint8_t>& background) { background_ = background; }

  // Objects in the scene that are not the target (scenario E), rendered with it from their
  // world poses: a single self-similar circle, or a ring-like texture (concentric rings of
  // constant width, sheetTexture kRings, 5 ink rings within radius_m), each on a white square
  // sheet of side 2.5 radius_m. The camera keeps its own copy.
  void setDistractors(const std::vector<Distractor>& distractors);
  // The sheet a distractor is printed on (what setDistractors renders), for tests.
  [[nodiscard]] static TargetGeometry distractorGeometry(const Distractor& distractor);
  [[nodiscard]] static render::SheetTexture distractorTexture(const Distractor& distractor);
  [[nodiscard]] static double distractorRingPeriod(const Distractor& distractor);

 private:
  CameraParams params_;
  WaterOptics optics_;
  TargetGeometry target_;
  std::uint64_t seed_ = 0;
  Eigen::Isometry3d T_body_cam_ = Eigen::Isometry3d::Identity();
  Image<std::uint8_t> background_;
  struct PlacedDistractor {
    TargetGeometry geometry;
    render::SheetTexture texture = render::SheetTexture::kSelfSimilar;
    double ring_period_m = 0.0;
    Eigen::Isometry3d T_world_sheet = Eigen::Isometry3d::Identity();
  };
  std::vector<PlacedDistractor> distractors_;
  // With a distorted lens: the ideal camera rendered (the image's intrinsics moved onto a
  // larger canvas), and for each image pixel the canvas point it sees (x, y pairs; NaN where
  // the distortion cannot be inverted: background).
  bool distorted_ = false;
  render::PinholeIntrinsics canvas_;
  std::vector<float> remap_;
};

}  // namespace ssl::sim
