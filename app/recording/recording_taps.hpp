// Recording taps: a Camera and a CanBus that pass everything through and offer it to a Recorder.
#pragma once

#include "hal/camera.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "recording/recorder.hpp"

namespace ssl::recording {

// Wraps the service's camera: each frame acquire() hands out is offered to the recorder
// first (a copy into a pool buffer when due, in the vision thread; see Recorder). The
// wrapped camera and the recorder must outlive this.
class RecordingCamera final : public hal::Camera {
 public:
  RecordingCamera(hal::Camera& inner, Recorder& recorder) : inner_(inner), recorder_(recorder) {}

  hal::IoResult acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) override {
    const hal::IoResult r = inner_.acquire(timeout_ns, frame);
    if (r == hal::IoResult::kOk) recorder_.offerFrame(frame);
    return r;
  }
  void release(const hal::CameraFrame& frame) override { inner_.release(frame); }
  [[nodiscard]] hal::CameraFormat format() const override { return inner_.format(); }
  [[nodiscard]] hal::CameraState state() const override { return inner_.state(); }
  [[nodiscard]] hal::CameraCounters counters() const override { return inner_.counters(); }

 private:
  hal::Camera& inner_;
  Recorder& recorder_;
};

// Wraps the service's CAN bus: every frame receive() returns is recorded as 'R' with the
// driver's timestamp, every frame send() accepts as 'T' stamped with `clock` (the service's
// clock: what the replay compares its own sends against). Same thread rules as the bus.
class RecordingCanBus final : public hal::CanBus {
 public:
  RecordingCanBus(hal::CanBus& inner, Recorder& recorder, const hal::Clock& clock)
      : inner_(inner), recorder_(recorder), clock_(clock) {}

  hal::IoResult send(const hal::CanFrame& frame) override {
    const hal::IoResult r = inner_.send(frame);
    if (r == hal::IoResult::kOk) {
      hal::CanFrame f = frame;
      f.timestamp_ns = clock_.nowNs();
      recorder_.offerCan(f, 'T');
    }
    return r;
  }
  hal::IoResult receive(hal::CanFrame& frame) override {
    const hal::IoResult r = inner_.receive(frame);
    if (r == hal::IoResult::kOk) recorder_.offerCan(frame, 'R');
    return r;
  }
  [[nodiscard]] hal::CanBusState state() const override { return inner_.state(); }
  [[nodiscard]] hal::CanBusCounters counters() const override { return inner_.counters(); }

 private:
  hal::CanBus& inner_;
  Recorder& recorder_;
  const hal::Clock& clock_;
};

}  // namespace ssl::recording
