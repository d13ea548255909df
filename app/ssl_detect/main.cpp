// ssl-detect: detects the target's self-similar landmarks in images, one JSON line per image.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "config/camera_info_yaml.hpp"
#include "config/camera_model_from_info.hpp"
#include "config/target_yaml.hpp"
#include "detect/detector.hpp"
#include "geometry/landmark_pose.hpp"
#include "io/image_io.hpp"
#include "render/target_renderer.hpp"
#include "ssl_detect/debug_overlay.hpp"
#include "ssl_detect/detect_options.hpp"
#include "ssl_detect/landmark_json.hpp"
#include "target/target.hpp"

#ifndef SSL_VERSION
#define SSL_VERSION "unknown"
#endif

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitFailure = 1;

// The --sample frame: far enough that both sizes of pattern matter, tilted and rolled so the
// demo is not the trivial fronto-parallel case, with mild water effects.
constexpr double kSampleRangeM = 1.5;
constexpr double kSampleRollRad = 0.35;
constexpr double kSampleTiltRad = 0.45;

ssl::Status writeSample(const std::string& path, const ssl::TargetGeometry& target,
                        const std::optional<ssl::config::CameraInfo>& camera) {
  ssl::render::PinholeIntrinsics k;
  if (camera) {
    k = {camera->image_width, camera->image_height, camera->fx(),
         camera->fy(),        camera->cx(),         camera->cy()};
  }
  ssl::render::RenderOptions o;
  o.attenuation_per_m = 0.15F;
  o.backscatter_dn = 70.0F;
  o.blur_sigma_px = 0.6F;
  o.noise_sigma_dn = 2.5F;
  o.spot_falloff = 0.3F;
  o.spot_x = 0.5F * static_cast<float>(k.width);
  o.spot_y = 0.5F * static_cast<float>(k.height);
  const ssl::Image<std::uint8_t> frame = ssl::render::renderTarget(
      target, k, ssl::render::poseFacingCamera(kSampleRangeM, kSampleRollRad, kSampleTiltRad), o);
  return ssl::io::writePgm(path, frame.view());
}

// Runs detection over the images; the detector is re-created whenever the frame size changes
// (cheap next to a detection, and it never sees stale pixels from a larger frame).
class DetectRun {
 public:
  DetectRun(const ssl::app::DetectOptions& opt, ssl::TargetGeometry target,
            std::optional<ssl::config::CameraInfo> camera)
      : opt_(opt),
        config_(ssl::app::detectorConfig(opt)),
        target_(std::move(target)),
        camera_(std::move(camera)) {}

  // The camera model of the calibration (--camera), built once; refuses what it cannot model.
  ssl::Status prepareCamera() {
    if (!camera_) return ssl::Status::okStatus();
    ssl::Result<ssl::geometry::CameraModel> m =
        ssl::config::cameraModelFromInfo(*camera_, *opt_.camera_file);
    if (!m) return m.error();
    model_.emplace(std::move(m).value());
    return ssl::Status::okStatus();
  }

  // Prints the image's JSON line, or its error on stderr; returns whether it succeeded.
  bool processImage(const std::string& path) {
    ssl::Result<ssl::Image<std::uint8_t>> image = ssl::io::readImage(path);
    if (!image) return fail(image.error().message);
    const int w = image->width();
    const int h = image->height();
    if (camera_ && (w != camera_->image_width || h != camera_->image_height)) {
      return fail(path + ": " + std::to_string(w) + "x" + std::to_string(h) +
                  " does not match the camera calibration " + *opt_.camera_file + " (" +
                  std::to_string(camera_->image_width) + "x" +
                  std::to_string(camera_->image_height) + ")");
    }
    if (!detector_ || w != width_ || h != height_) {
      ssl::Result<ssl::detect::Detector> d = ssl::detect::Detector::create(config_, target_, w, h);
      if (!d) return fail(path + ": " + d.error().message);
      detector_.emplace(std::move(d).value());
      width_ = w;
      height_ = h;
    }
    if (ssl::Status s = detector_->detect(image->view(), opt_.rois, landmarks_); !s) {
      return fail(path + ": " + s.error().message);
    }
    const ssl::geometry::PoseEstimate* pose = nullptr;
    if (model_) {
      if (ssl::Status s = ssl::geometry::estimatePose(*model_, target_, landmarks_, pose_); !s) {
        return fail(path + ": " + s.error().message);
      }
      pose = &pose_;
    }
    std::cout << ssl::app::landmarksJson(path, w, h, landmarks_, pose) << '\n' << std::flush;
    if (opt_.debug_dir) return writeDebug(path, image->view());
    return true;
  }

 private:
  static bool fail(const std::string& message) {
    std::cerr << "ssl-detect: " << message << '\n';
    return false;
  }

  bool writeDebug(const std::string& path, ssl::ImageView<const std::uint8_t> image) {
    const std::filesystem::path base =
        std::filesystem::path(*opt_.debug_dir) / std::filesystem::path(path).stem();
    const ssl::Image<std::uint8_t> response = ssl::app::responseToGrey(
        detector_->response().sub(0, 0, image.width, image.height), config_.paper_mode, opt_.rois);
    if (ssl::Status s = ssl::io::writePgm(base.string() + ".response.pgm", response.view()); !s) {
      return fail(s.error().message);
    }
    const std::vector<std::uint8_t> rgb = ssl::app::drawOverlay(image, landmarks_);
    if (ssl::Status s = ssl::io::writePngRgb(base.string() + ".overlay.png", rgb.data(),
                                             image.width, image.height);
        !s) {
      return fail(s.error().message);
    }
    return true;
  }

  const ssl::app::DetectOptions& opt_;
  ssl::detect::DetectorConfig config_;
  ssl::TargetGeometry target_;
  std::optional<ssl::config::CameraInfo> camera_;
  std::optional<ssl::geometry::CameraModel> model_;
  ssl::geometry::PoseEstimate pose_;
  std::optional<ssl::detect::Detector> detector_;
  int width_ = 0;
  int height_ = 0;
  ssl::LandmarkList landmarks_;
};

int run(const ssl::app::DetectOptions& opt) {
  ssl::TargetGeometry target = ssl::TargetGeometry::defaultA3();
  if (opt.target_file) {
    ssl::Result<ssl::TargetGeometry> loaded = ssl::config::loadTargetYaml(*opt.target_file);
    if (!loaded) {
      std::cerr << "ssl-detect: " << loaded.error().message << '\n';
      return kExitFailure;
    }
    target = std::move(loaded).value();
  }
  std::optional<ssl::config::CameraInfo> camera;
  if (opt.camera_file) {
    ssl::Result<ssl::config::CameraInfo> loaded = ssl::config::loadCameraInfoYaml(*opt.camera_file);
    if (!loaded) {
      std::cerr << "ssl-detect: " << loaded.error().message << '\n';
      return kExitFailure;
    }
    camera = std::move(loaded).value();
  }
  if (opt.debug_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*opt.debug_dir, ec);
    if (ec || !std::filesystem::is_directory(*opt.debug_dir)) {
      std::cerr << "ssl-detect: --debug-out " << *opt.debug_dir << ": cannot create directory ("
                << (ec ? ec.message() : std::string("not a directory")) << ")\n";
      return kExitFailure;
    }
  }

  bool all_ok = true;
  std::vector<std::string> images;
  if (opt.sample_path) {
    if (ssl::Status s = writeSample(*opt.sample_path, target, camera); !s) {
      std::cerr << "ssl-detect: --sample: " << s.error().message << '\n';
      all_ok = false;
    } else {
      images.push_back(*opt.sample_path);
    }
  }
  images.insert(images.end(), opt.images.begin(), opt.images.end());

  DetectRun detect(opt, std::move(target), std::move(camera));
  if (ssl::Status s = detect.prepareCamera(); !s) {
    std::cerr << "ssl-detect: " << s.error().message << '\n';
    return kExitFailure;
  }
  for (const std::string& path : images) all_ok = detect.processImage(path) && all_ok;
  return all_ok ? 0 : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  const ssl::Result<ssl::app::DetectOptions> opt = ssl::app::parseDetectOptions(args);
  if (!opt) {
    std::cerr << "ssl-detect: " << opt.error().message << "\n"
              << "Try 'ssl-detect --help' for the options.\n";
    return kExitUsage;
  }
  if (opt->help) {
    std::cout << ssl::app::detectUsage();
    return 0;
  }
  if (opt->version) {
    std::cout << "ssl-detect " << SSL_VERSION << '\n';
    return 0;
  }
  return run(*opt);
}
