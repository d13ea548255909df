// ssl-detect's command line parser and usage text.
#include "ssl_detect/detect_options.hpp"

#include <array>
#include <string>

#include "cli/option_scanner.hpp"
#include "detect/match_params.hpp"

namespace ssl::app {

namespace {

constexpr const char* kUsage =
    "Usage: ssl-detect [options] IMAGE...\n"
    "       ssl-detect [options] --sample OUT.pgm [IMAGE...]\n"
    "\n"
    "Detects the self-similar landmarks of the target in each 8-bit image (PGM P5 or PNG;\n"
    "colour PNGs are converted to grey) and prints one JSON object per image per line:\n"
    "  {\"image\": \"a.pgm\", \"width\": 640, \"height\": 480, \"landmarks\": [{\"x\": 320.012,\n"
    "   \"y\": 205.397, \"score\": 0.8123, \"radius_px\": 41.6, \"profile_fit\": 0.9512,\n"
    "   \"window\": 28, \"role\": \"large\"}, ...]}\n"
    "Landmarks are sorted by score, strongest first; (x, y) in pixels, (0, 0) the centre of\n"
    "the top-left pixel; role is large, small or unknown. An image that cannot be read gets an\n"
    "error line on stderr and the others are still processed.\n"
    "\n"
    "Options:\n"
    "  --camera CAM.yaml   ROS camera_info calibration (see data/cameras/); images whose size\n"
    "                      differs from it are refused. Default: none (any size). With it,\n"
    "                      each line gains the target's pose in the camera frame:\n"
    "                      \"pose\": {\"case\": 0-3 (landmarks used), \"bearing\": [x,y,z],\n"
    "                      \"range_m\", \"range_sigma_m\", \"candidates\" (case 3, and case 2\n"
    "                      with both outlines; best first): [{\"q\": [w,x,y,z], \"t\": [x,y,z]\n"
    "                      (X_cam = R(q) X_target + t), \"reprojection_px\", \"outline_error\"},\n"
    "                      ...], \"circle\" (case 1): {\"pattern\", \"solutions\": [{\"centre\",\n"
    "                      \"normal\"}, ...]} (the pattern's centre and plane, two-fold)}.\n"
    "  --target T.yaml     target geometry (see data/targets/). Default: the built-in A3\n"
    "                      target (data/targets/a3-default.yaml).\n"
    "  --single-scale      use the paper's detector: one window, 4 directions, raw M score,\n"
    "                      no profile check. Default: multi-scale normalised score (windows\n"
    "                      7 10 14 20 28 40, 8 directions, profile check).\n"
    "  --window W          window length in pixels, 2..47. With --single-scale: the paper's\n"
    "                      w (default 40); without: the multi-scale response uses only W.\n"
    "  --threshold T       peak threshold (>= 0): normalised score in (0, 1] (default 0.25),\n"
    "                      or with --single-scale the paper's M in grey levels (default 20).\n"
    "  --roi x,y,w,h       detect only inside this rectangle (pixels; clipped to the image).\n"
    "                      Repeatable. Default: the whole image.\n"
    "  --debug-out DIR     for each image write DIR/NAME.response.pgm (response map, 0..255:\n"
    "                      score 0..1, or M scaled by its maximum) and DIR/NAME.overlay.png\n"
    "                      (landmarks: circle of the radius and a cross, red large, green\n"
    "                      small, yellow unknown); NAME is the image file name without its\n"
    "                      extension. DIR is created if missing. Default: none.\n"
    "  --sample OUT.pgm    render a sample frame (the target at 1.5 m, rolled and tilted, with\n"
    "                      noise and backscatter; 640x480 default camera, or the --camera\n"
    "                      intrinsics) to OUT.pgm and process it first, like an IMAGE.\n"
    "  --help              this text\n"
    "  --version           print the version\n"
    "  --                  end of options (for file names starting with '-')\n"
    "\n"
    "Exit status: 0 all images processed, 1 an image or input file failed, 2 bad command line.\n";

}  // namespace

const char* detectUsage() { return kUsage; }

std::optional<Rect> parseRoi(std::string_view text) {
  std::array<int, 4> v{};
  std::size_t pos = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t comma = i + 1 < v.size() ? text.find(',', pos) : text.size();
    if (comma == std::string_view::npos) return std::nullopt;
    const std::optional<int> n = cli::parseInt(text.substr(pos, comma - pos));
    if (!n) return std::nullopt;
    v[i] = *n;
    pos = comma + 1;
  }
  const Rect r{v[0], v[1], v[2], v[3]};
  if (r.x < 0 || r.y < 0 || r.width <= 0 || r.height <= 0) return std::nullopt;
  return r;
}

Result<DetectOptions> parseDetectOptions(std::span<const std::string_view> args) {
  static constexpr std::array<cli::OptionSpec, 11> kOptions{{{"--help"},
                                                             {"-h"},
                                                             {"--version"},
                                                             {"--single-scale"},
                                                             {"--camera", true},
                                                             {"--target", true},
                                                             {"--debug-out", true},
                                                             {"--sample", true},
                                                             {"--window", true},
                                                             {"--threshold", true},
                                                             {"--roi", true}}};
  DetectOptions opt;
  auto on_option = [&](std::string_view a, const std::string& value) -> std::optional<std::string> {
    if (a == "--help" || a == "-h") opt.help = true;
    if (a == "--version") opt.version = true;
    if (a == "--single-scale") opt.single_scale = true;
    if (a == "--camera") return cli::setOnce(&opt.camera_file, a, value);
    if (a == "--target") return cli::setOnce(&opt.target_file, a, value);
    if (a == "--debug-out") return cli::setOnce(&opt.debug_dir, a, value);
    if (a == "--sample") return cli::setOnce(&opt.sample_path, a, value);
    if (a == "--window") {
      const std::optional<int> w = cli::parseInt(value);
      if (!w || *w < 2 || *w > detect::kMaxWindow) {
        return "--window '" + value + "': expected an integer in [2, " +
               std::to_string(detect::kMaxWindow) + "]";
      }
      opt.window = *w;
    }
    if (a == "--threshold") {
      const std::optional<double> t = cli::parseNumber(value);
      if (!t || *t < 0.0) return "--threshold '" + value + "': expected a number >= 0";
      opt.threshold = static_cast<float>(*t);
    }
    if (a == "--roi") {
      const std::optional<Rect> r = parseRoi(value);
      if (!r) return "--roi '" + value + "': expected x,y,w,h (integers, x, y >= 0, w, h > 0)";
      opt.rois.push_back(*r);
    }
    return std::nullopt;
  };
  Result<std::vector<std::string>> images = cli::scanOptions(args, kOptions, on_option);
  if (!images) return images.error();
  opt.images = std::move(images).value();
  if (opt.help || opt.version) return opt;
  if (opt.images.empty() && !opt.sample_path) {
    return Error{"nothing to do: give at least one IMAGE or --sample OUT.pgm"};
  }
  return opt;
}

detect::DetectorConfig detectorConfig(const DetectOptions& options) {
  detect::DetectorConfig config{};
  if (options.single_scale) {
    config.paper_mode = true;
    config.paper.window = options.window.value_or(40);
    if (options.threshold) config.paper_threshold = *options.threshold;
  } else {
    if (options.window) {
      config.response.windows = {*options.window};
      config.response.num_windows = 1;
    }
    if (options.threshold) config.threshold = *options.threshold;
  }
  return config;
}

}  // namespace ssl::app
