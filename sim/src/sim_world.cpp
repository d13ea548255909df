// SimWorld: fixed-step integration of the vehicle in its world and the sensor schedule.
#include "sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/random.hpp"

namespace ssl::sim {
namespace {

// Independent random streams of a run (deriveSeed(seed, stream)).
enum Stream : std::uint64_t {
  kStreamCurrent = 1,
  kStreamSway = 2,
  kStreamImu = 3,
  kStreamDepth = 4,
  kStreamCollision = 5,
  kStreamCamera = 6,
};

std::optional<std::string> prefixed(const std::string& prefix,
                                    const std::optional<std::string>& message) {
  if (!message) return std::nullopt;
  return prefix + *message;
}

std::int64_t periodNs(double rate_hz) { return std::llround(1e9 / rate_hz); }

BoardExtent boardOf(const TargetGeometry& target, double margin_m) {
  const Sheet& s = target.sheet;
  return BoardExtent{
      s.centre_m.x() - s.width_m / 2.0 - margin_m, s.centre_m.x() + s.width_m / 2.0 + margin_m,
      s.centre_m.y() - s.height_m / 2.0 - margin_m, s.centre_m.y() + s.height_m / 2.0 + margin_m};
}

// The water and the target board as the integrator sees them: pure functions of time and
// state, built on the stack for each step (so SimWorld can be moved freely).
class WorldSurroundings final : public Surroundings {
 public:
  WorldSurroundings(const WaterCurrent& current, const TargetTrack& track,
                    const Eigen::Vector3d& nose_m, const BoardExtent& board,
                    const CollisionParams& collision)
      : current_(current), track_(track), nose_m_(nose_m), board_(board), collision_(collision) {}

  void current(double t_s, Eigen::Vector3d* v, Eigen::Vector3d* a) const override {
    *v = current_.velocityWorld(t_s);
    *a = current_.accelerationWorld(t_s);
  }

  [[nodiscard]] Vector6d externalWrench(double t_s, const VehicleState& state) const override {
    const TargetTrack::State target = track_.at(t_s);
    if (!target.present) return Vector6d::Zero();
    return noseContact(state, nose_m_, target.T_world_target, board_, collision_).wrench_body;
  }

 private:
  const WaterCurrent& current_;
  const TargetTrack& track_;
  const Eigen::Vector3d& nose_m_;
  const BoardExtent& board_;
  const CollisionParams& collision_;
};

}  // namespace

std::optional<std::string> validateSimConfig(const SimConfig& c) {
  const VehicleConfig& v = c.vehicle;
  const WorldConfig& w = c.world;
  if (auto e = prefixed("vehicle.", validateVehicle(v.vehicle))) return e;
  if (auto e = prefixed("vehicle.imu.", validateImu(v.imu))) return e;
  if (auto e = prefixed("vehicle.depth.", validateDepth(v.depth))) return e;
  if (auto e = prefixed("vehicle.collision.", validateCollision(v.collision))) return e;
  if (auto e = prefixed("vehicle.camera.", validateCamera(v.camera))) return e;
  if (auto e = prefixed("world.environment.", validateEnvironment(w.environment))) return e;
  if (auto e = prefixed("world.optics.", validateOptics(w.optics))) return e;
  if (auto e = prefixed("world.current.", validateCurrent(w.current))) return e;
  if (auto e = prefixed("world.target.", validateTarget(w.target))) return e;
  if (auto e = prefixed("world.placement.", validatePlacement(w.placement))) return e;
  if (auto e = prefixed("world.vehicle_errors.",
                        validateVehicleErrors(w.vehicle_errors, v.vehicle.thrusters.size()))) {
    return e;
  }
  if (!w.start.position_world_m.allFinite() || !std::isfinite(w.start.heading_rad)) {
    return "world.start: must be finite";
  }
  if (w.step_ns < 100'000 || w.step_ns > 20'000'000) {
    return "world.step_ns: must be in [0.1 ms, 20 ms], got " + std::to_string(w.step_ns) + " ns";
  }
  const auto slower = [&](const char* field, double rate_hz) -> std::optional<std::string> {
    if (periodNs(rate_hz) < w.step_ns) {
      return std::string(field) + ": the period must be >= the integration step (" +
             std::to_string(w.step_ns) + " ns)";
    }
    return std::nullopt;
  };
  if (auto e = slower("vehicle.imu.rate_hz", v.imu.rate_hz)) return e;
  if (auto e = slower("vehicle.depth.rate_hz", v.depth.rate_hz)) return e;
  if (auto e = slower("vehicle.collision.rate_hz", v.collision.rate_hz)) return e;
  if (auto e = slower("vehicle.camera.fps", v.camera.fps)) return e;
  return std::nullopt;
}

SimConfig asRun(const SimConfig& given) {
  SimConfig c = given;
  c.vehicle = withVehicleErrors(given.vehicle, given.world.vehicle_errors);
  c.world.vehicle_errors = VehicleErrors{};
  return c;
}

Result<SimWorld> SimWorld::create(const SimConfig& given, std::uint64_t seed) {
  if (auto e = validateSimConfig(given)) return Error{*e};
  const SimConfig config = asRun(given);
  // The errors can make a valid camera invalid (a lens that folds back inside the image).
  if (auto e = prefixed("vehicle.camera (with world.vehicle_errors): ",
                        validateCamera(config.vehicle.camera))) {
    return Error{*e};
  }
  Result<VehicleModel> model =
      VehicleModel::create(config.vehicle.vehicle, config.world.environment);
  if (!model) return model.error().withContext("vehicle");
  SimWorld w;
  w.config_ = config;
  w.model_ = std::move(model).value();
  w.current_ = WaterCurrent(config.world.current, deriveSeed(seed, kStreamCurrent));
  w.track_ = TargetTrack(config.world.placement, deriveSeed(seed, kStreamSway));
  w.imu_ = ImuSensor(config.vehicle.imu, deriveSeed(seed, kStreamImu));
  w.depth_ =
      DepthSensor(config.vehicle.depth, config.world.environment, deriveSeed(seed, kStreamDepth));
  w.collision_ = CollisionSensor(config.vehicle.collision, deriveSeed(seed, kStreamCollision));
  w.camera_ = SimCamera(config.vehicle.camera, config.world.optics, config.world.target,
                        deriveSeed(seed, kStreamCamera));
  if (config.world.background_image.width() > 0) {
    w.camera_.setBackground(config.world.background_image);
  }
  w.camera_.setDistractors(config.world.distractors);
  w.board_ = boardOf(config.world.target, config.vehicle.collision.board_margin_m);

  w.state_.p_world_m = config.world.start.position_world_m;
  w.state_.q_world_body = Eigen::Quaterniond(
      Eigen::AngleAxisd(config.world.start.heading_rad, Eigen::Vector3d::UnitZ()));
  w.imu_period_ns_ = periodNs(config.vehicle.imu.rate_hz);
  w.depth_period_ns_ = periodNs(config.vehicle.depth.rate_hz);
  w.collision_period_ns_ = periodNs(config.vehicle.collision.rate_hz);
  w.frame_period_ns_ = w.camera_.periodNs();
  w.imu_due_ns_ = w.imu_period_ns_;
  w.depth_due_ns_ = w.depth_period_ns_;
  w.collision_due_ns_ = w.collision_period_ns_;
  w.frame_due_ns_ = w.frame_period_ns_;
  return w;
}

Status SimWorld::setThrusterCommands(std::span<const double> commands) {
  if (commands.size() != static_cast<std::size_t>(model_.thrusterCount())) {
    return Error{"setThrusterCommands: expected " + std::to_string(model_.thrusterCount()) +
                 " commands, got " + std::to_string(commands.size())};
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    double c = commands[i];
    if (std::isnan(c)) {
      ++counters_.nan_commands;
      c = 0.0;
    }
    commands_[i] = std::clamp(c, -1.0, 1.0);
  }
  return Status::okStatus();
}

void SimWorld::step(std::int64_t dt_ns, SampleSink* sink) {
  if (dt_ns <= 0) return;
  pending_ns_ += dt_ns;
  const std::int64_t h_ns = config_.world.step_ns;
  const double h_s = static_cast<double>(h_ns) * 1e-9;
  const WorldSurroundings surroundings(current_, track_, config_.vehicle.vehicle.nose_m, board_,
                                       config_.vehicle.collision);
  const std::span<const double> commands(commands_.data(), commands_.size());
  while (pending_ns_ >= h_ns) {
    model_.step(&state_, static_cast<double>(t_ns_) * 1e-9, h_s, commands, surroundings);
    t_ns_ += h_ns;
    pending_ns_ -= h_ns;
    ++counters_.steps;
    emitSamples(sink);
  }
}

void SimWorld::emitSamples(SampleSink* sink) {
  const double t_s = static_cast<double>(t_ns_) * 1e-9;
  // Each due time advances by whole periods from the start (no drift); sample time is the
  // step's time, at most one step after the due time.
  if (t_ns_ >= imu_due_ns_) {
    imu_due_ns_ += imu_period_ns_;
    const WorldSurroundings surroundings(current_, track_, config_.vehicle.vehicle.nose_m, board_,
                                         config_.vehicle.collision);
    const Vector6d nu_dot = model_.forces(state_, t_s, surroundings).nu_dot;
    const ImuSample s = imu_.sample(t_ns_, state_, nu_dot, config_.world.environment.gravity_m_s2);
    ++counters_.imu_samples;
    if (sink) sink->onImu(s);
  }
  if (t_ns_ >= depth_due_ns_) {
    depth_due_ns_ += depth_period_ns_;
    const DepthSample s = depth_.sample(t_ns_, state_);
    ++counters_.depth_samples;
    if (sink) sink->onDepth(s);
  }
  if (t_ns_ >= collision_due_ns_) {
    collision_due_ns_ += collision_period_ns_;
    const TargetTrack::State target = track_.at(t_s);
    double compression_m = 0.0;
    if (target.present) {
      compression_m = noseContact(state_, config_.vehicle.vehicle.nose_m, target.T_world_target,
                                  board_, config_.vehicle.collision)
                          .compression_m;
    }
    const CollisionSample s = collision_.sample(t_ns_, compression_m);
    ++counters_.collision_samples;
    if (sink) sink->onCollision(s);
  }
  if (t_ns_ >= frame_due_ns_) {
    frame_due_ns_ += frame_period_ns_;
    const FrameEvent f = camera_.frame(frame_sequence_++, t_ns_, state_, track_.at(t_s));
    ++counters_.frames;
    if (sink) sink->onFrame(f);
  }
}

Truth SimWorld::truth() const {
  Truth t;
  t.t_ns = t_ns_;
  t.vehicle = state_;
  const double t_s = static_cast<double>(t_ns_) * 1e-9;
  t.target = track_.at(t_s);
  const Eigen::Vector3d target_world = t.target.T_world_target.translation();
  t.target_in_body_m = state_.q_world_body.conjugate() * (target_world - state_.p_world_m);
  t.nose_to_target_m = (t.target_in_body_m - config_.vehicle.vehicle.nose_m).norm();
  if (t.target.present) {
    t.contact = noseContact(state_, config_.vehicle.vehicle.nose_m, t.target.T_world_target, board_,
                            config_.vehicle.collision);
  }
  t.current_world_m_s = current_.velocityWorld(t_s);
  return t;
}

}  // namespace ssl::sim
