// ParamSaveChannel: the CAN thread hands a save (or an erase) of the tuning file to the slow
// thread and takes the result back, without a lock and without waiting.
#pragma once

#include <atomic>

#include "config/tuning_file.hpp"

namespace ssl::auv_homing {

// One request in flight at a time. The CAN thread owns the idle and done states, the slow
// thread the requested one; `state_` publishes the values (release/acquire) each way.
class ParamSaveChannel {
 public:
  enum class Op { kSave, kErase };

  // CAN thread: false when a request is still in flight (the client is answered not ok).
  bool request(Op op, const config::TuningValues& values) {
    if (state_.load(std::memory_order_acquire) != kIdle) return false;
    op_ = op;
    values_ = values;
    state_.store(kRequested, std::memory_order_release);
    return true;
  }
  // CAN thread: the result of the request, once; false while none is finished.
  bool takeResult(bool* ok) {
    if (state_.load(std::memory_order_acquire) != kDone) return false;
    *ok = ok_;
    state_.store(kIdle, std::memory_order_release);
    return true;
  }

  // Slow thread: the request waiting, if any (values valid until complete()).
  [[nodiscard]] bool pending() const {
    return state_.load(std::memory_order_acquire) == kRequested;
  }
  [[nodiscard]] Op op() const { return op_; }
  [[nodiscard]] const config::TuningValues& values() const { return values_; }
  void complete(bool ok) {
    ok_ = ok;
    state_.store(kDone, std::memory_order_release);
  }

 private:
  static constexpr int kIdle = 0;
  static constexpr int kRequested = 1;
  static constexpr int kDone = 2;
  std::atomic<int> state_{kIdle};
  Op op_ = Op::kSave;
  config::TuningValues values_;
  bool ok_ = false;
};

}  // namespace ssl::auv_homing
