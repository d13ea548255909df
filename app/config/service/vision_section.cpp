// auv-homing.yaml's `vision:`: ROI scheduling, the vision thread's helpers, kernel arithmetic.
#include "auv_homing/helper_pool.hpp"
#include "config/service/section_readers.hpp"

namespace ssl::config::service_sections {

yaml::Fail readVision(const yaml::Section& root, VisionSection* out) {
  yaml::Section s;
  if (auto f = root.open(
          "vision",
          {"full_frame_every", "roi_size_px", "roi_radius_scale", "min_confidence_for_roi",
           "drop_repeated_frames", "helper_threads", "arithmetic"},
          &s)) {
    return f;
  }
  if (auto f = s.integer("full_frame_every", 1, 1000, &out->full_frame_every)) return f;
  if (auto f = s.integer("roi_size_px", 16, 4096, &out->roi_size_px)) return f;
  if (auto f =
          s.real("roi_radius_scale", &out->roi_radius_scale, yaml::Range::within(0.0, 100.0))) {
    return f;
  }
  if (auto f = s.real("min_confidence_for_roi", &out->min_confidence_for_roi,
                      yaml::Range::within(0.0, 1.0))) {
    return f;
  }
  if (auto f = s.integer("helper_threads", 0, auv_homing::HelperPool::kMaxHelpers,
                         &out->helper_threads)) {
    return f;
  }
  if (auto f = s.choice<detect::Arithmetic>("arithmetic",
                                            {{"float", detect::Arithmetic::kFloat},
                                             {"int16", detect::Arithmetic::kInt16},
                                             {"auto", detect::Arithmetic::kAuto}},
                                            &out->arithmetic)) {
    return f;
  }
  return s.boolean("drop_repeated_frames", &out->drop_repeated_frames);
}

}  // namespace ssl::config::service_sections
