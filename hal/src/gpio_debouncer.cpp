// GpioDebouncer: edge confirmation after a stable period, with a fixed event ring.
#include "hal/gpio_debouncer.hpp"

namespace ssl::hal {

void GpioDebouncer::rawEdge(bool level, std::int64_t t_ns) {
  confirm(t_ns);  // a pending edge that held until now is an event, even if nobody polled
  if (pending_) {
    ++bounces_;  // the pending edge did not hold for the debounce period
  } else if (level == stable_) {
    ++bounces_;  // an edge to the level we already have: its opposite was lost, or noise
    return;
  }
  raw_ = level;
  raw_t_ns_ = t_ns;
  pending_ = true;
}

void GpioDebouncer::confirm(std::int64_t now_ns) {
  if (!pending_ || now_ns - raw_t_ns_ < debounce_ns_) return;
  pending_ = false;
  if (raw_ == stable_) {
    ++bounces_;  // the line came back to where it was: no event
    return;
  }
  stable_ = raw_;
  ++events_;
  if (size_ == kQueueCapacity) {
    ++overflow_;  // keep the newest: drop the oldest undelivered event
    head_ = (head_ + 1) % kQueueCapacity;
    --size_;
  }
  queue_[(head_ + size_) % kQueueCapacity] =
      GpioEvent{stable_ ? GpioEdge::kRising : GpioEdge::kFalling, raw_t_ns_};
  ++size_;
}

bool GpioDebouncer::poll(std::int64_t now_ns, GpioEvent& event) {
  confirm(now_ns);
  if (size_ == 0) return false;
  event = queue_[head_];
  head_ = (head_ + 1) % kQueueCapacity;
  --size_;
  return true;
}

}  // namespace ssl::hal
