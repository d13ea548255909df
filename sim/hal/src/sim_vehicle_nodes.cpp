// SimVehicleNodes: samples -> DroneCAN transfers; RawCommand -> the world's thrusters.
#include "sim/hal/sim_vehicle_nodes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"

namespace ssl::sim {

namespace msg = hal::dronecan::msg;

struct SimVehicleNodes::Node {
  Node(hal::CanBus& bus, std::uint8_t id)
      : node(bus, hal::dronecan::NodeConfig{id, 500'000'000, 20, 256}) {
    node.setMode(msg::NodeMode::kOperational);
  }
  hal::dronecan::DroneCanNode node;
};

// The RawCommand every ESC hears (one decoder: the broadcast is the same for all of them;
// each ESC node still receives and reassembles it on its own endpoint).
class SimVehicleNodes::EscHandler final : public hal::dronecan::TransferHandler {
 public:
  explicit EscHandler(SimVehicleNodes& owner) : owner_(owner) {}
  void onTransfer(const hal::dronecan::RxTransfer& t) override {
    msg::RawCommand cmd;
    if (!msg::RawCommand::decode(t.payload, cmd)) {
      ++owner_.counters_.bad_raw_commands;
      return;
    }
    ++owner_.counters_.raw_commands;
    for (int i = 0; i < owner_.thruster_count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      // An ESC whose index is beyond the command's length keeps still (DroneCAN ESCs do).
      const double c =
          k < cmd.count ? static_cast<double>(cmd.cmd[k]) / msg::RawCommand::kMax : 0.0;
      commands[k] = std::clamp(c, -1.0, 1.0);
    }
    last_ns = t.t_ns;
    seen = true;
  }
  std::array<double, kMaxThrusters> commands{};
  std::int64_t last_ns = 0;
  bool seen = false;

 private:
  SimVehicleNodes& owner_;
};

SimVehicleNodes::SimVehicleNodes(SimCanNetwork& network, const VehicleConfig& vehicle,
                                 const SimNodesConfig& config)
    : network_(network),
      config_(config),
      thruster_count_(
          std::clamp(static_cast<int>(vehicle.vehicle.thrusters.size()), 0, kMaxThrusters)),
      adc_full_scale_(vehicle.collision.full_scale_adc),
      pressure_variance_pa2_(
          static_cast<float>(vehicle.depth.noise_pa * vehicle.depth.noise_pa +
                             vehicle.depth.resolution_pa * vehicle.depth.resolution_pa / 12.0)) {
  const auto make = [&](std::uint8_t id) -> std::unique_ptr<Node> {
    hal::CanBus* bus = network.addNodeBus();
    return bus ? std::make_unique<Node>(*bus, id) : nullptr;
  };
  ahrs_ = make(config.ahrs_node_id);
  pressure_ = make(config.pressure_node_id);
  collision_node_ = make(config.collision_node_id);
  esc_handler_ = std::make_unique<EscHandler>(*this);
  for (int i = 0; i < thruster_count_; ++i) {
    escs_.push_back(make(static_cast<std::uint8_t>(config.first_esc_node_id + i)));
    // Only the first ESC's reception drives the handler: all ESCs hear the same broadcast
    // (the others still run their receivers, so their counters are real).
    if (escs_.back() && i == 0) escs_.back()->node.subscribe(msg::RawCommand::kType, *esc_handler_);
  }
}

SimVehicleNodes::~SimVehicleNodes() = default;

void SimVehicleNodes::count(hal::IoResult r) {
  if (r == hal::IoResult::kOk) {
    ++counters_.published;
  } else {
    ++counters_.publish_failed;
  }
}

void SimVehicleNodes::onImu(const ImuSample& s) {
  if (!ahrs_ || faults_.imu_silent) return;
  const auto now_ns = s.t_sample_ns;
  msg::AhrsSolution a;
  a.timestamp_usec = static_cast<std::uint64_t>(s.t_sample_ns / 1000);
  a.orientation_xyzw = {
      static_cast<float>(s.q_world_body.x()), static_cast<float>(s.q_world_body.y()),
      static_cast<float>(s.q_world_body.z()), static_cast<float>(s.q_world_body.w())};
  for (int i = 0; i < 3; ++i) {
    a.angular_velocity_rad_s[static_cast<std::size_t>(i)] = static_cast<float>(s.gyro_rad_s[i]);
    a.linear_acceleration_m_s2[static_cast<std::size_t>(i)] = static_cast<float>(s.accel_m_s2[i]);
  }
  if (faults_.imu_non_finite) {
    a.orientation_xyzw.fill(std::numeric_limits<float>::quiet_NaN());
    a.angular_velocity_rad_s.fill(std::numeric_limits<float>::infinity());
  }
  count(ahrs_->node.publish(a, config_.sensor_priority, now_ns));
  if (config_.publish_raw_imu) {
    msg::RawImu r;
    r.timestamp_usec = a.timestamp_usec;
    const double dt_s = last_imu_ns_ >= 0 ? static_cast<double>(now_ns - last_imu_ns_) * 1e-9 : 0.0;
    r.integration_interval_s = static_cast<float>(dt_s);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      r.rate_gyro_latest_rad_s[k] = a.angular_velocity_rad_s[k];
      r.accelerometer_latest_m_s2[k] = a.linear_acceleration_m_s2[k];
      r.rate_gyro_integral_rad[k] = static_cast<float>(s.gyro_rad_s[i] * dt_s);
      r.accelerometer_integral_m_s[k] = static_cast<float>(s.accel_m_s2[i] * dt_s);
    }
    count(ahrs_->node.publish(r, config_.sensor_priority, now_ns));
  }
  last_imu_ns_ = now_ns;
}

void SimVehicleNodes::onDepth(const DepthSample& s) {
  if (!pressure_ || faults_.depth_silent) return;
  msg::StaticPressure p;
  if (!faults_.depth_stuck) stuck_pressure_pa_ = static_cast<float>(s.pressure_pa);
  p.static_pressure_pa = stuck_pressure_pa_;
  p.static_pressure_variance_pa2 = pressure_variance_pa2_;  // noise and quantisation
  count(pressure_->node.publish(p, config_.sensor_priority, s.t_sample_ns));
  if (s.t_sample_ns >= next_temperature_ns_) {
    next_temperature_ns_ = s.t_sample_ns + config_.temperature_period_ns;
    msg::StaticTemperature t;
    t.static_temperature_k = static_cast<float>(config_.water_temperature_k);
    t.static_temperature_variance_k2 = 0.25F;
    count(pressure_->node.publish(t, config_.sensor_priority, s.t_sample_ns));
  }
}

void SimVehicleNodes::onCollision(const CollisionSample& s) {
  if (!collision_node_ || faults_.collision_silent) return;
  msg::KeyValue kv;
  kv.setKey("col");
  kv.value =
      static_cast<float>(static_cast<double>(s.adc) / adc_full_scale_ * config_.adc_reference_v);
  count(collision_node_->node.publish(kv, config_.sensor_priority, s.t_sample_ns));
}

void SimVehicleNodes::poll(std::int64_t now_ns, SimWorld& world) {
  network_.pump();
  // A silent node is not polled: no heartbeat, and what reaches it is not received.
  const std::array<std::pair<Node*, bool>, 3> sensors{
      {{ahrs_.get(), faults_.imu_silent},
       {pressure_.get(), faults_.depth_silent},
       {collision_node_.get(), faults_.collision_silent}}};
  for (const auto& [n, silent] : sensors) {
    if (n && !silent) n->node.poll(now_ns);
  }
  for (auto& e : escs_) {
    if (e && !faults_.escs_silent) e->node.poll(now_ns);
  }

  // Each ESC applies the last command while it is fresh, else stops (unpowered: stopped).
  const bool fresh = !faults_.escs_silent && esc_handler_->seen &&
                     now_ns - esc_handler_->last_ns <= config_.esc_command_timeout_ns;
  for (int i = 0; i < thruster_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double c = fresh ? esc_handler_->commands[k] : 0.0;
    if (!fresh && esc_cmd_[k] != 0.0) ++counters_.esc_timeouts;
    esc_cmd_[k] = c;
  }
  (void)world.setThrusterCommands(escCommands());

  if (now_ns >= next_status_ns_ && !faults_.escs_silent) {
    next_status_ns_ = now_ns + config_.esc_status_period_ns;
    for (int i = 0; i < thruster_count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!escs_[k]) continue;
      msg::EscStatus st;
      st.esc_index = static_cast<std::uint8_t>(i);
      st.voltage_v = static_cast<float>(config_.esc_supply_v);
      // Rough figures for a small thruster: current grows with |command|^1.5, rpm with the
      // square root of the thrust (thrust ~ rpm^2), 3500 rpm at full forward thrust.
      const double thrust = world.vehicle().thrust_n[k];
      const double max_thrust = world.model().thrustForCommand(i, 1.0);
      const double a = std::abs(esc_cmd_[k]);
      st.current_a = static_cast<float>(0.2 + 10.0 * a * std::sqrt(a));
      st.temperature_k = static_cast<float>(config_.water_temperature_k + 5.0 * a);
      st.rpm = static_cast<std::int32_t>(
          std::lround(std::copysign(3500.0 * std::sqrt(std::abs(thrust) / max_thrust), thrust)));
      st.power_rating_pct = static_cast<std::uint8_t>(std::lround(100.0 * a));
      count(escs_[k]->node.publish(st, config_.esc_status_priority, now_ns));
    }
  }
}

}  // namespace ssl::sim
