// Detector: the per-frame detection pipeline.
#include "detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "detect/match_kernel.hpp"

namespace ssl::detect {

Detector::Detector(const DetectorConfig& config, const TargetGeometry& target, int max_width,
                   int max_height)
    : config_(config),
      target_(target),
      frame_(max_width, max_height),
      score_(max_width, max_height, 0.0F),
      scale_(max_width, max_height, kNoScale),
      radius_(target.p) {}

Result<Detector> Detector::create(const DetectorConfig& config, const TargetGeometry& target,
                                  int max_width, int max_height) {
  if (auto err = validateTarget(target)) return Error{"target: " + *err};
  if (max_width <= 0 || max_height <= 0 || max_width > 16384 || max_height > 16384) {
    return Error{"detector: bad maximum frame size " + std::to_string(max_width) + "x" +
                 std::to_string(max_height)};
  }
  DetectorConfig c = config;
  c.response.p = target.p;
  c.paper.p = target.p;
  if (Status s = validate(c.response); !s) return s.error().withContext("detector");
  if (Status s = validate(c.paper); !s) return s.error().withContext("detector");
  if (c.max_candidates < 1 || c.max_candidates > 64) {
    return Error{"detector: max_candidates must be in [1, 64]"};
  }
  if (c.peak_radius < 1 || c.peak_radius > 20)
    return Error{"detector: peak_radius must be in [1, 20]"};
  return Detector(c, target, max_width, max_height);
}

// Sensor noise sigma from the median absolute difference of horizontal neighbours (on a
// sparse grid of the regions): texture and edges only raise a minority of differences, so the
// median tracks the noise. For Gaussian noise, |I1 - I2| has median 0.954 sigma.
float Detector::estimateNoise(ImageView<const std::uint8_t> frame, std::span<const Rect> regions) {
  std::array<int, 256> hist{};
  int n = 0;
  const Rect full{0, 0, frame.width, frame.height};
  for (const Rect& roi : regions) {
    const Rect r = roi.clippedTo(full);
    for (int y = r.y; y < r.bottom(); y += kNoiseSampleStep) {
      const std::uint8_t* row = frame.row(y);
      for (int x = r.x; x + 1 < r.right(); x += kNoiseSampleStep) {
        ++hist[static_cast<std::size_t>(std::abs(row[x + 1] - row[x]))];
        ++n;
      }
    }
  }
  if (n == 0) return 0.0F;
  int acc = 0;
  int median = 0;
  while (median < 255 && (acc += hist[static_cast<std::size_t>(median)]) * 2 < n) ++median;
  // The histogram is of integers: interpolate inside the median's bin so small sigmas are
  // not all rounded to 0 or 1.
  const int below = acc - hist[static_cast<std::size_t>(median)];
  const float frac = hist[static_cast<std::size_t>(median)] > 0
                         ? (0.5F * static_cast<float>(n) - static_cast<float>(below)) /
                               static_cast<float>(hist[static_cast<std::size_t>(median)])
                         : 0.5F;
  return (static_cast<float>(median) - 0.5F + frac) / 0.954F;
}

namespace {

// One band of a full frame's coarse response, for a ParallelFor.
struct CoarseBands {
  const PaddedFrame* frame;
  const ResponseParams* params;
  ImageView<float> score;
  ImageView<std::uint8_t> scale;
  std::array<Rect, Detector::kCoarseBands> bands;
  std::array<bool, Detector::kCoarseBands> failed{};

  static void run(void* ctx, int i) {
    auto* job = static_cast<CoarseBands*>(ctx);
    const auto u = static_cast<std::size_t>(i);
    job->failed[u] = !computeResponse(*job->frame, std::span<const Rect>(&job->bands[u], 1),
                                      *job->params, job->score, job->scale);
  }
};

}  // namespace

Status Detector::coarseResponse(const ResponseParams& params, const Rect& full,
                                ImageView<float> score, ImageView<std::uint8_t> scale) {
  if (parallel_ == nullptr)
    return computeResponse(frame_, std::span<const Rect>(&full, 1), params, score, scale);
  // Each band starts on a row the serial pass computes (a multiple of the row step from the
  // top), so the bands compute exactly its rows, and no row is written by two threads.
  CoarseBands job{&frame_, &params, score, scale, {}, {}};
  const int step = params.row_step;
  const int rows = (full.height + step - 1) / step;  // computed rows
  for (int b = 0; b < kCoarseBands; ++b) {
    const int y0 = (rows * b / kCoarseBands) * step;
    const int y1 = std::min(full.height, (rows * (b + 1) / kCoarseBands) * step);
    job.bands[static_cast<std::size_t>(b)] = Rect{full.x, y0, full.width, std::max(0, y1 - y0)};
  }
  parallel_->run(kCoarseBands, &CoarseBands::run, &job);
  for (bool f : job.failed) {
    // Only a bad parameter or map fails, and it fails every band: the serial call says why.
    if (f) return computeResponse(frame_, std::span<const Rect>(&full, 1), params, score, scale);
  }
  return {};
}

Status Detector::detect(ImageView<const std::uint8_t> frame, std::span<const Rect> rois,
                        LandmarkList& out) {
  out.clear();
  rejected_ = 0;
  if (frame.empty()) return Error{"detector: empty frame"};
  if (frame.width > frame_.maxWidth() || frame.height > frame_.maxHeight()) {
    return Error{"detector: frame " + std::to_string(frame.width) + "x" +
                 std::to_string(frame.height) + " larger than configured " +
                 std::to_string(frame_.maxWidth()) + "x" + std::to_string(frame_.maxHeight())};
  }
  const Rect full{0, 0, frame.width, frame.height};
  std::span<const Rect> regions = rois.empty() ? std::span<const Rect>(&full, 1) : rois;

  // The kernel reads up to the largest window around each ROI pixel, the profile check up to
  // 1.25 radii: load each ROI with a margin, and let the profile see only what was loaded.
  const bool coarse_to_fine = rois.empty() && !config_.paper_mode && config_.coarse_row_step > 1;
  if (coarse_to_fine && parallel_ != nullptr) parallel_->prepare();
  const int margin = PaddedFrame::kMargin;
  for (const Rect& r : regions) {
    if (Status s = frame_.load(frame, r.grownBy(margin)); !s) return s;
  }
  ImageView<float> score = score_.view().sub(0, 0, frame.width, frame.height);
  ImageView<std::uint8_t> scale = scale_.view().sub(0, 0, frame.width, frame.height);
  if (config_.paper_mode) {
    if (Status s = computeMatch(frame_, regions, config_.paper, score); !s) return s;
  } else {
    // In noisy frames, noise alone makes many weak local maxima; a noise floor that follows
    // the measured noise keeps their scores down (and the candidates few).
    noise_sigma_ = estimateNoise(frame, regions);
    ResponseParams rp = config_.response;
    rp.noise_floor_dn = std::max(rp.noise_floor_dn, config_.noise_floor_per_sigma * noise_sigma_);
    if (coarse_to_fine) {
      // Coarse-to-fine: a pattern's response peak spans several rows, so every other row
      // finds it (at a slightly lower score: hence the lower threshold); the full response
      // is then computed only around the coarse peaks.
      rp.row_step = config_.coarse_row_step;
      if (Status s = coarseResponse(rp, full, score, scale); !s) return s;
      const int step = config_.coarse_row_step;
      const ImageView<const float> coarse{score.data, frame.width, (frame.height + step - 1) / step,
                                          score.stride * step};
      const int found = findPeaks(coarse, Rect{0, 0, coarse.width, coarse.height},
                                  config_.coarse_threshold_factor * config_.threshold, 2,
                                  std::span<Peak>(peaks_.data(), peaks_.size()));
      const int n = std::min<int>(found, static_cast<int>(refine_rois_.size()));
      for (int i = 0; i < n; ++i) {
        const Peak& pk = peaks_[static_cast<std::size_t>(i)];
        refine_rois_[static_cast<std::size_t>(i)] =
            Rect{pk.ix - kRefineHalf, pk.iy * step - kRefineHalf, 2 * kRefineHalf + 1,
                 2 * kRefineHalf + 1};
      }
      regions = std::span<const Rect>(refine_rois_.data(), static_cast<std::size_t>(n));
      rp.row_step = 1;
    }
    if (Status s = computeResponse(frame_, regions, rp, score, scale); !s) return s;
  }
  // Where the frame was loaded: the profile check may look there.
  const bool whole = rois.empty();

  const float threshold = config_.paper_mode ? config_.paper_threshold : config_.threshold;
  const auto cap = static_cast<std::size_t>(config_.max_candidates);
  for (const Rect& roi : regions) {
    const Rect r = roi.clippedTo(full);
    if (r.empty()) continue;
    const int found =
        findPeaks(score, r, threshold, config_.peak_radius, std::span<Peak>(peaks_.data(), cap));
    const int n = std::min(found, config_.max_candidates);
    const Rect valid = whole ? full : r.grownBy(margin).clippedTo(full);
    for (int i = 0; i < n; ++i) {
      const Peak& pk = peaks_[static_cast<std::size_t>(i)];
      // The same pattern seen from two overlapping ROIs, or a second peak on one pattern.
      bool duplicate = false;
      for (const Landmark& l : out) {
        const float reach =
            std::max(2.0F * static_cast<float>(config_.peak_radius), 0.5F * l.radius_px);
        if (std::hypot(l.x - pk.x, l.y - pk.y) < reach) duplicate = true;
      }
      if (duplicate) continue;
      const RadiusEstimate re =
          radius_.estimate(frame_.view(), valid, pk.x, pk.y, config_.max_radius_px);
      if (!config_.paper_mode &&
          (re.fit < config_.min_profile_fit ||
           std::abs(re.inner_level - 0.5F) > config_.max_inner_level_offset)) {
        ++rejected_;
        continue;
      }
      Landmark l;
      l.x = pk.x;
      l.y = pk.y;
      l.score = pk.value;
      l.radius_px = re.radius_px;
      l.minor_px = re.minor_px;
      l.axis_angle_rad = re.axis_angle_rad;
      l.profile_fit = re.fit;
      const std::uint8_t s = scale.at(pk.ix, pk.iy);
      l.window = static_cast<std::uint8_t>(config_.paper_mode
                                               ? config_.paper.window
                                               : (s == kNoScale ? 0 : config_.response.windows[s]));
      out.push(l);
    }
    out.overflow += std::max(0, found - n);
  }
  std::sort(out.items.begin(), out.items.begin() + out.count,
            [](const Landmark& a, const Landmark& b) { return a.score > b.score; });
  assignRoles(target_, out);
  return {};
}

}  // namespace ssl::detect
