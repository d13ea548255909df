// ReplayHal: the feeder that hands a recording's frames and CAN lines over as they fall due.
#include "recording/replay_hal.hpp"

#include <utility>

#include "io/image_io.hpp"

namespace ssl::recording {

ReplayHal::ReplayHal(std::string dir, Manifest manifest, Options options)
    : dir_(std::move(dir)), manifest_(std::move(manifest)), options_(std::move(options)) {}

Result<std::unique_ptr<ReplayHal>> ReplayHal::open(const std::string& dir, Manifest manifest,
                                                   Options options) {
  std::unique_ptr<ReplayHal> r(new ReplayHal(dir, std::move(manifest), std::move(options)));
  const RecordingHeader& h = r->manifest_.header;
  if (r->options_.clock == nullptr) {
    r->own_clock_.emplace(h.start_ns);
    r->clock_ = &*r->own_clock_;
  } else {
    r->clock_ = r->options_.clock;
  }
  hal::CameraFormat fmt;
  fmt.width = h.width;
  fmt.height = h.height;
  fmt.frame_rate_hz = h.frame_rate_hz;
  r->camera_ = std::make_unique<ReplayCamera>(fmt, *r->clock_, r->options_.sleep_for);
  r->can_ = std::make_unique<ReplayCanBus>(*r->clock_);
  r->can_path_ = dir + "/" + kCanLogFile;
  r->can_in_.open(r->can_path_);
  if (!r->can_in_) return Error{r->can_path_ + ": cannot open"};
  r->counters_.manifest_errors = r->manifest_.errors.size();
  for (const std::string& e : r->manifest_.errors) r->report(e);
  r->readNextCan();
  r->prepareFrame();
  return r;
}

std::int64_t ReplayHal::endNs() const {
  if (manifest_.end) return manifest_.end->end_ns;
  return manifest_.frames.empty() ? manifest_.header.start_ns
                                  : manifest_.frames.back().t_capture_ns;
}

void ReplayHal::report(const std::string& message) {
  if (options_.on_error) options_.on_error(message);
}

void ReplayHal::readNextCan() {
  can_next_.reset();
  std::string line;
  while (std::getline(can_in_, line)) {
    ++can_line_;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Result<hal::CandumpRecord> rec = hal::parseCandumpLine(line, can_line_);
    if (!rec) {
      // "line N: msg" -> "FILE:N: msg", as readCandumpLog says it.
      const std::string& m = rec.error().message;
      report(can_path_ + ":" + std::to_string(can_line_) + ":" + m.substr(m.find(':') + 1) +
             " (line skipped)");
      ++counters_.can_bad_lines;
      continue;
    }
    can_next_ = *rec;
    return;
  }
  if (can_in_.bad()) report(can_path_ + ": read error");
}

void ReplayHal::prepareFrame() {
  prepared_.reset();
  prepared_index_ = next_frame_;
  if (next_frame_ >= manifest_.frames.size()) return;
  const ManifestFrame& f = manifest_.frames[next_frame_];
  const std::string path = dir_ + "/" + f.file;
  const std::string where = " (" + std::string(kManifestFile) + ":" + std::to_string(f.line) +
                            ", frame " + std::to_string(f.index) + ": dropped)";
  Result<Image<std::uint8_t>> img = io::readImage(path);
  if (!img) {
    report(img.error().message + where);
    return;
  }
  if (img->width() != manifest_.header.width || img->height() != manifest_.header.height) {
    report(path + ": " + std::to_string(img->width()) + "x" + std::to_string(img->height()) +
           ", the recording's camera is " + std::to_string(manifest_.header.width) + "x" +
           std::to_string(manifest_.header.height) + where);
    return;
  }
  prepared_.emplace(std::move(img).value());
}

void ReplayHal::advance(std::int64_t dt_ns) {
  if (!own_clock_) return;
  own_clock_->advance(dt_ns);
  deliverUntil(own_clock_->nowNs());
}

void ReplayHal::deliverUntil(std::int64_t t_ns) {
  // Frames and CAN lines interleave by time; within each stream, file order.
  for (;;) {
    const bool frame_due =
        next_frame_ < manifest_.frames.size() && manifest_.frames[next_frame_].t_capture_ns <= t_ns;
    const bool can_due = can_next_ && can_next_->t_ns <= t_ns;
    if (!frame_due && !can_due) return;
    // The earlier first (CAN on a tie: the IMU sample stamped with a frame precedes it).
    if (can_due && (!frame_due || can_next_->t_ns <= manifest_.frames[next_frame_].t_capture_ns)) {
      if (can_next_->direction == 'T') {
        can_->expectSend(can_next_->frame);
        ++counters_.can_sends_recorded;
      } else {
        can_->deliver(can_next_->frame);
        ++counters_.can_delivered;
      }
      readNextCan();
      continue;
    }
    const ManifestFrame& f = manifest_.frames[next_frame_];
    if (prepared_index_ != next_frame_) prepareFrame();
    if (!prepared_) {
      ++counters_.frames_unreadable;
    } else if (camera_->deliver(prepared_->view(), f.sequence, f.t_capture_ns)) {
      ++counters_.frames_delivered;
    } else {
      ++counters_.frames_dropped;
    }
    ++next_frame_;
    prepareFrame();
  }
}

}  // namespace ssl::recording
