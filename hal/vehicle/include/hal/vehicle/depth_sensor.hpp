// DepthSensor: depth from DroneCAN air_data.StaticPressure (and the sensor's temperature).
#pragma once

#include <cstdint>

#include "base/result.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/rx_check.hpp"

namespace ssl::hal {

struct DepthConfig {
  std::uint8_t node_id = 0;               // the pressure sensor node; 0 accepts any node
  double water_density_kg_m3 = 1025.0;    // sea water; fresh water is ~997
  double surface_pressure_pa = 101325.0;  // atmospheric pressure at the surface
  double gravity_m_s2 = 9.80665;
  double min_pressure_pa = 50'000.0;                   // readings outside [min, max] are rejected:
  double max_pressure_pa = 3'000'000.0;                // a 300 m sensor reads at most ~3 MPa
  RxCheckConfig check{100'000'000, 500'000'000, 1.5};  // 10 Hz, 500 ms
};

struct DepthSample {
  std::int64_t t_ns = 0;  // reception (CLOCK_MONOTONIC)
  double pressure_pa = 0.0;
  double depth_m = 0.0;            // positive down, from the configured surface pressure
  double depth_variance_m2 = 0.0;  // from the sensor's pressure variance
  double temperature_k = 0.0;      // NaN until a StaticTemperature arrives
};

struct DepthCounters {
  std::uint64_t samples = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t invalid = 0;  // non-finite or out of the configured pressure range
  std::uint64_t other_node = 0;
};

// depth = (p - p_surface) / (rho g): hydrostatics with constant density, which is within
// 0.1% over the first 100 m of sea water.
class DepthSensor final : public dronecan::TransferHandler {
 public:
  static Status validate(const DepthConfig& config);

  DepthSensor(dronecan::DroneCanNode& node, const DepthConfig& config);

  // Zeroes the depth at the current pressure (at the surface, before a dive).
  bool zeroAtLatest();

  [[nodiscard]] bool hasSample() const { return counters_.samples > 0; }
  [[nodiscard]] const DepthSample& latest() const { return latest_; }
  [[nodiscard]] const RxCheck& rxCheck() const { return check_; }
  [[nodiscard]] const DepthCounters& counters() const { return counters_; }
  [[nodiscard]] double surfacePressurePa() const { return config_.surface_pressure_pa; }

  void onTransfer(const dronecan::RxTransfer& transfer) override;

 private:
  DepthConfig config_;
  DepthSample latest_;
  double temperature_k_;
  RxCheck check_;
  DepthCounters counters_;
};

}  // namespace ssl::hal
