// Imu: attitude, angular rate and acceleration from DroneCAN ahrs.Solution and/or ahrs.RawIMU.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/dronecan/node.hpp"
#include "hal/rx_check.hpp"

namespace ssl::hal {

// One IMU sample. Frames (DroneCAN convention): body X forward, Y right, Z down; world NED.
struct ImuSample {
  enum class Source : std::uint8_t { kSolution, kRawImu };
  std::int64_t t_ns = 0;            // reception of the transfer (CLOCK_MONOTONIC)
  std::uint64_t t_sensor_usec = 0;  // the node's own timestamp (0 = unknown)
  Source source = Source::kSolution;
  bool has_attitude = false;                         // RawIMU carries no attitude
  std::array<float, 4> q_ned_body_xyzw{0, 0, 0, 1};  // unit quaternion, body -> NED
  std::array<float, 3> angular_rate_body_rad_s{};
  std::array<float, 3> accel_body_m_s2{};  // specific force (gravity included)
};

struct ImuConfig {
  std::uint8_t node_id = 0;                           // the AHRS node; 0 accepts any node
  bool use_solution = true;                           // subscribe to ahrs.Solution (1000)
  bool use_raw_imu = false;                           // subscribe to ahrs.RawIMU (1003)
  RxCheckConfig check{10'000'000, 100'000'000, 1.5};  // 100 Hz, 100 ms
};

struct ImuCounters {
  std::uint64_t samples = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t invalid = 0;     // non-finite values, or a quaternion far from unit norm
  std::uint64_t other_node = 0;  // from a node other than the configured one
  std::uint64_t overflow = 0;    // samples overwritten before pop()
};

// Samples wait in a fixed ring of kQueueCapacity for pop(); latest() is always the newest.
class Imu final : public dronecan::TransferHandler {
 public:
  static constexpr std::size_t kQueueCapacity = 64;

  Imu(dronecan::DroneCanNode& node, const ImuConfig& config);

  bool pop(ImuSample& sample);  // oldest unread sample
  [[nodiscard]] bool hasSample() const { return counters_.samples > 0; }
  [[nodiscard]] const ImuSample& latest() const { return latest_; }
  [[nodiscard]] const RxCheck& solutionCheck() const { return solution_check_; }
  [[nodiscard]] const RxCheck& rawImuCheck() const { return raw_check_; }
  [[nodiscard]] const ImuCounters& counters() const { return counters_; }

  void onTransfer(const dronecan::RxTransfer& transfer) override;

 private:
  void push(const ImuSample& sample);

  ImuConfig config_;
  ImuSample latest_;
  std::array<ImuSample, kQueueCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  RxCheck solution_check_;
  RxCheck raw_check_;
  ImuCounters counters_;
};

}  // namespace ssl::hal
