// SimCanNetwork: broadcast between endpoints; SPSC rings across the vehicle's thread boundary.
#include "sim/hal/sim_can_network.hpp"

namespace ssl::sim {

// The service's end. Counters written by one thread and read by another are atomics
// (relaxed: they are statistics, not synchronisation).
class SimCanNetwork::VehicleEnd final : public hal::CanBus {
 public:
  explicit VehicleEnd(const hal::Clock& clock) : clock_(clock) {}

  hal::IoResult send(const hal::CanFrame& frame) override {
    if (state_.load(std::memory_order_acquire) == hal::CanBusState::kBusOff) {
      tx_rejected_.fetch_add(1, std::memory_order_relaxed);
      return hal::IoResult::kError;
    }
    hal::CanFrame f = frame;
    f.timestamp_ns = clock_.nowNs();
    if (!to_sim_.tryPush(f)) {
      tx_rejected_.fetch_add(1, std::memory_order_relaxed);
      return hal::IoResult::kWouldBlock;
    }
    tx_ok_.fetch_add(1, std::memory_order_relaxed);
    return hal::IoResult::kOk;
  }

  hal::IoResult receive(hal::CanFrame& frame) override {
    if (!to_vehicle_.tryPop(&frame)) return hal::IoResult::kWouldBlock;
    rx_ok_.fetch_add(1, std::memory_order_relaxed);
    return hal::IoResult::kOk;
  }

  [[nodiscard]] hal::CanBusState state() const override {
    return state_.load(std::memory_order_acquire);
  }

  [[nodiscard]] hal::CanBusCounters counters() const override {
    hal::CanBusCounters c;
    c.tx_ok = tx_ok_.load(std::memory_order_relaxed);
    c.tx_rejected = tx_rejected_.load(std::memory_order_relaxed);
    c.rx_ok = rx_ok_.load(std::memory_order_relaxed);
    c.rx_overflow = rx_overflow_.load(std::memory_order_relaxed);
    c.bus_off_count = bus_off_count_.load(std::memory_order_relaxed);
    return c;
  }

  // Simulator side.
  void deliver(const hal::CanFrame& frame) {
    if (!to_vehicle_.tryPush(frame)) rx_overflow_.fetch_add(1, std::memory_order_relaxed);
  }
  bool takeSent(hal::CanFrame& frame) { return to_sim_.tryPop(&frame); }
  void setState(hal::CanBusState s) {
    if (s == hal::CanBusState::kBusOff && state_.load() != hal::CanBusState::kBusOff) {
      bus_off_count_.fetch_add(1, std::memory_order_relaxed);
    }
    state_.store(s, std::memory_order_release);
  }

 private:
  const hal::Clock& clock_;
  rt::SpscRing<hal::CanFrame, kVehicleQueue> to_sim_;      // vehicle thread -> simulator
  rt::SpscRing<hal::CanFrame, kVehicleQueue> to_vehicle_;  // simulator -> vehicle thread
  std::atomic<hal::CanBusState> state_{hal::CanBusState::kErrorActive};
  std::atomic<std::uint64_t> tx_ok_{0}, tx_rejected_{0}, rx_ok_{0}, rx_overflow_{0},
      bus_off_count_{0};
};

// A simulated node's end: simulator thread only, a plain ring.
class SimCanNetwork::NodeEnd final : public hal::CanBus {
 public:
  NodeEnd(SimCanNetwork& network, const hal::Clock& clock) : network_(network), clock_(clock) {}

  hal::IoResult send(const hal::CanFrame& frame) override {
    hal::CanFrame f = frame;
    f.timestamp_ns = clock_.nowNs();
    network_.broadcastFromNode(f, this);
    ++counters_.tx_ok;
    return hal::IoResult::kOk;
  }

  hal::IoResult receive(hal::CanFrame& frame) override {
    if (count_ == 0) return hal::IoResult::kWouldBlock;
    frame = queue_[head_];
    head_ = (head_ + 1) % kNodeQueue;
    --count_;
    ++counters_.rx_ok;
    return hal::IoResult::kOk;
  }

  [[nodiscard]] hal::CanBusState state() const override { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanBusCounters counters() const override { return counters_; }

  void deliver(const hal::CanFrame& frame) {
    if (count_ == kNodeQueue) {
      ++counters_.rx_overflow;
      return;
    }
    queue_[(head_ + count_) % kNodeQueue] = frame;
    ++count_;
  }

 private:
  SimCanNetwork& network_;
  const hal::Clock& clock_;
  std::array<hal::CanFrame, kNodeQueue> queue_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  hal::CanBusCounters counters_;
};

SimCanNetwork::SimCanNetwork(const hal::Clock& clock)
    : clock_(clock), vehicle_(std::make_unique<VehicleEnd>(clock)) {}

SimCanNetwork::~SimCanNetwork() = default;

hal::CanBus& SimCanNetwork::vehicleBus() { return *vehicle_; }

hal::CanBus* SimCanNetwork::addNodeBus() {
  if (node_count_ == kMaxNodes) return nullptr;
  nodes_[node_count_] = std::make_unique<NodeEnd>(*this, clock_);
  return nodes_[node_count_++].get();
}

std::size_t SimCanNetwork::pump() {
  std::size_t moved = 0;
  hal::CanFrame f;
  while (vehicle_->takeSent(f)) {
    for (std::size_t i = 0; i < node_count_; ++i) nodes_[i]->deliver(f);
    ++moved;
  }
  return moved;
}

void SimCanNetwork::broadcastFromNode(const hal::CanFrame& frame, const NodeEnd* sender) {
  vehicle_->deliver(frame);
  for (std::size_t i = 0; i < node_count_; ++i) {
    if (nodes_[i].get() != sender) nodes_[i]->deliver(frame);
  }
}

void SimCanNetwork::setVehicleBusState(hal::CanBusState state) { vehicle_->setState(state); }

}  // namespace ssl::sim
