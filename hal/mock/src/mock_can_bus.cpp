// MockCanBus: a time-ordered rx queue with seeded fault injection, and a tx capture.
#include "hal/mock/mock_can_bus.hpp"

namespace ssl::hal::mock {

MockCanBus::MockCanBus(const Clock& clock, std::size_t rx_capacity, std::size_t tx_capacity)
    : clock_(clock), rx_capacity_(rx_capacity), tx_capacity_(tx_capacity) {
  rx_.reserve(rx_capacity);
  tx_.reserve(tx_capacity);
}

void MockCanBus::setFaults(const CanFaults& faults) {
  faults_ = faults;
  rng_state_ = faults.seed == 0 ? 1 : faults.seed;
}

double MockCanBus::uniform() {
  // xorshift64*: deterministic, no allocation, good enough for fault draws.
  rng_state_ ^= rng_state_ >> 12;
  rng_state_ ^= rng_state_ << 25;
  rng_state_ ^= rng_state_ >> 27;
  const std::uint64_t r = rng_state_ * 0x2545F4914F6CDD1Dull;
  return static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0);  // 53 bits -> [0, 1)
}

bool MockCanBus::push(const CanFrame& frame) {
  if (rx_.size() >= rx_capacity_) {
    ++counters_.rx_overflow;
    return false;
  }
  rx_.push_back(Pending{frame, order_++});
  return true;
}

bool MockCanBus::queueRx(const CanFrame& frame) {
  CanFrame f = frame;
  // Draw every fault for every frame, so the sequence of draws (and so the test) does not
  // depend on which faults happened to fire.
  const bool drop = uniform() < faults_.drop;
  const bool corrupt = uniform() < faults_.corrupt;
  const bool late = uniform() < faults_.late;
  const bool duplicate = uniform() < faults_.duplicate;
  const double where = uniform();
  if (drop) {
    ++faults_done_.dropped;
    return true;
  }
  if (corrupt && f.dlc > 0) {
    const auto bit = static_cast<std::size_t>(where * 8.0 * f.dlc);
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    ++faults_done_.corrupted;
  }
  if (late) {
    f.timestamp_ns += faults_.late_by_ns;
    ++faults_done_.delayed;
  }
  if (!push(f)) return false;
  if (duplicate) {
    ++faults_done_.duplicated;
    return push(f);
  }
  return true;
}

void MockCanBus::setState(CanBusState state) {
  if (state == CanBusState::kBusOff && state_ != CanBusState::kBusOff) ++counters_.bus_off_count;
  state_ = state;
}

IoResult MockCanBus::send(const CanFrame& frame) {
  if (state_ == CanBusState::kBusOff) {
    ++counters_.tx_rejected;
    return IoResult::kError;
  }
  if (tx_room_ == 0) {
    ++counters_.tx_rejected;
    return IoResult::kWouldBlock;
  }
  if (tx_room_ > 0) --tx_room_;
  ++counters_.tx_ok;
  if (tx_.size() < tx_capacity_) {
    tx_.push_back(frame);
  } else {
    ++tx_capture_overflow_;
  }
  return IoResult::kOk;
}

IoResult MockCanBus::receive(CanFrame& frame) {
  if (receive_failing_) return IoResult::kError;
  const std::int64_t now = clock_.nowNs();
  std::size_t best = rx_.size();
  for (std::size_t i = 0; i < rx_.size(); ++i) {
    const Pending& p = rx_[i];
    if (p.frame.timestamp_ns > now) continue;
    if (best == rx_.size() || p.frame.timestamp_ns < rx_[best].frame.timestamp_ns ||
        (p.frame.timestamp_ns == rx_[best].frame.timestamp_ns && p.order < rx_[best].order)) {
      best = i;
    }
  }
  if (best == rx_.size()) return IoResult::kWouldBlock;
  frame = rx_[best].frame;
  rx_.erase(rx_.begin() + static_cast<std::ptrdiff_t>(best));  // no allocation: shrinks
  ++counters_.rx_ok;
  return IoResult::kOk;
}

}  // namespace ssl::hal::mock
