// Test fixtures for core/control: a 6-thruster vehicle geometry, a small 4-DOF plant that
// closes the loop, and a simulator that runs the controller on it at a fixed rate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "control/angle.hpp"
#include "control/homing_controller.hpp"
#include "control/thruster_allocator.hpp"

namespace ssl::control::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kThrustN = 25.0;  // each thruster's full thrust

// Four horizontal vectored thrusters at the corners (x +-0.3 m, y +-0.2 m, pointing 45
// degrees inwards: surge, sway, yaw) and two vertical ones at y +-0.2 m (heave, roll): the
// common "vectored six" layout. Pitch is not controllable. Max surge 70.7 N, yaw 35.4 N m,
// heave 50 N.
inline AllocationConfig vectoredSix() {
  AllocationConfig a;
  a.thruster_count = 6;
  const double c = std::sqrt(0.5);
  struct T {
    double x, y, dx, dy, dz;
  };
  const T thrusters[6] = {
      {0.3, 0.2, c, -c, 0},   {0.3, -0.2, c, c, 0}, {-0.3, 0.2, c, c, 0},
      {-0.3, -0.2, c, -c, 0}, {0.0, 0.2, 0, 0, 1},  {0.0, -0.2, 0, 0, 1},
  };
  for (int i = 0; i < 6; ++i) {
    const T& t = thrusters[i];
    const Eigen::Vector3d r(t.x, t.y, 0.0);
    const Eigen::Vector3d f = kThrustN * Eigen::Vector3d(t.dx, t.dy, t.dz);
    a.matrix.col(i).head<3>() = f;
    a.matrix.col(i).tail<3>() = r.cross(f);
  }
  return a;
}

inline ControllerConfig testConfig() {
  ControllerConfig c;
  c.allocation = vectoredSix();
  c.search.depths_m = {1.0, 2.0, 3.0};
  return c;
}

// A vehicle with first-order velocity dynamics on surge, sway, heave and yaw (level: no roll
// or pitch), linear drag, an optional water current and net buoyancy. Enough to close the
// loop and check that the controller converges and holds; not a hydrodynamic model.
struct Plant {
  double mass_kg = 40.0;  // including added mass
  double drag_n_per_m_s = 40.0;
  double inertia_kg_m2 = 2.0;  // about z, including added inertia
  double yaw_drag_n_m_per_rad_s = 5.0;
  double buoyancy_n = 0.0;  // net upward force when thrusters are off (> 0 floats up)
  Eigen::Vector2d current_m_s = Eigen::Vector2d::Zero();  // world (north, east)

  // State: world position (north, east, depth), heading, water-relative body velocities.
  double north_m = 0.0, east_m = 0.0, depth_m = 1.0, yaw_rad = 0.0;
  double u = 0.0, v = 0.0, w = 0.0, r = 0.0;

  // An optional board across the north axis (a wall facing south at north = wall_north_m):
  // a sprung bumper (bumper_n_per_m over bumper_travel_m before the wall) and a stiff hull
  // behind it push the vehicle back south; there is no friction along the wall.
  bool wall = false;
  double wall_north_m = 0.0;
  double bumper_travel_m = 0.03;
  double bumper_n_per_m = 30.0;
  double hull_n_per_m = 3000.0;
  double contact_damping_n_s_per_m = 150.0;  // on the speed into the wall, while touching

  [[nodiscard]] double wallForceNorth() const {
    if (!wall) return 0.0;
    const double into = north_m - (wall_north_m - bumper_travel_m);
    if (into <= 0.0) return 0.0;
    const double north_speed = u * std::cos(yaw_rad) - v * std::sin(yaw_rad) + current_m_s.x();
    const double push = bumper_n_per_m * std::min(into, bumper_travel_m) +
                        hull_n_per_m * std::max(into - bumper_travel_m, 0.0) +
                        contact_damping_n_s_per_m * north_speed;
    return -std::max(push, 0.0);  // contact never pulls
  }

  void step(const Wrench& tau, double dt_s) {
    const int n = 10;
    const double h = dt_s / n;
    for (int i = 0; i < n; ++i) {
      const double f_north = wallForceNorth();
      const double f_surge = f_north * std::cos(yaw_rad);
      const double f_sway = -f_north * std::sin(yaw_rad);
      u += h * (tau[kSurge] + f_surge - drag_n_per_m_s * u) / mass_kg;
      v += h * (tau[kSway] + f_sway - drag_n_per_m_s * v) / mass_kg;
      w += h * (tau[kHeave] - buoyancy_n - drag_n_per_m_s * w) / mass_kg;
      r += h * (tau[kYaw] - yaw_drag_n_m_per_rad_s * r) / inertia_kg_m2;
      const double cy = std::cos(yaw_rad);
      const double sy = std::sin(yaw_rad);
      north_m += h * (u * cy - v * sy + current_m_s.x());
      east_m += h * (u * sy + v * cy + current_m_s.y());
      depth_m = std::max(0.0, depth_m + h * w);
      yaw_rad = wrapPi(yaw_rad + h * r);
    }
  }

  [[nodiscard]] Eigen::Vector3d positionWorld() const { return {north_m, east_m, depth_m}; }

  // A world point in the vehicle frame (x forward, y right, z down).
  [[nodiscard]] Eigen::Vector3d toVehicle(const Eigen::Vector3d& p_world) const {
    const double dn = p_world.x() - north_m;
    const double de = p_world.y() - east_m;
    const double cy = std::cos(yaw_rad);
    const double sy = std::sin(yaw_rad);
    return {cy * dn + sy * de, -sy * dn + cy * de, p_world.z() - depth_m};
  }
};

// The world around the plant: a target (which can be removed), a camera field of view, a
// collision sensor.
struct World {
  Eigen::Vector3d target_m{6.0, 0.0, 1.0};  // north, east, depth of the target centre
  bool target_present = true;
  double half_fov_rad = 40.0 * kPi / 180.0;
  double min_visible_m = 0.4;  // closer, the camera cannot see the whole pattern
  double max_visible_m = 8.0;
  double contact_m = 0.15;          // the collision sensor touches at this range
  double board_half_width_m = 0.3;  // with Plant::wall: the board's extent across north
  // The printed face's outward normal (north, east; unit): it looks south, as Plant::wall
  // does. The tracker's sigma for it: infinite (the default) gives the controller no
  // orientation, as with one or two patterns seen.
  Eigen::Vector2d face_normal_world{-1.0, 0.0};
  double face_sigma_rad = std::numeric_limits<double>::infinity();
};

struct Record {
  double t_s;
  HomingState state;
  double range_m;      // true horizontal range to the target
  double bearing_rad;  // true bearing
  double depth_m;
  ControllerOutput out;
};

// Runs controller and plant at the controller's period; sensor values are exact (the
// controller's robustness to tracker noise is the tracker's and the integration tests'
// business).
class Sim {
 public:
  explicit Sim(const ControllerConfig& config) : controller_(*HomingController::create(config)) {}

  Plant plant;
  World world;
  std::vector<Record> history;
  int collision_adc_contact = 700;
  int collision_adc_free = 60;

  HomingController& controller() { return controller_; }

  ControllerInputs inputs() const {
    ControllerInputs in;
    in.now_ns = now_ns_;
    in.attitude.yaw_rad = plant.yaw_rad;
    in.attitude.yaw_rate_rad_s = plant.r;
    in.attitude.t_ns = now_ns_;
    in.depth_m = plant.depth_m;
    in.depth_t_ns = now_ns_;
    in.camera_t_ns = now_ns_;
    in.kill_switch_t_ns = now_ns_;
    in.leak_t_ns = now_ns_;
    const Eigen::Vector3d p = plant.toVehicle(world.target_m);
    const double range = std::hypot(p.x(), p.y());
    const double bearing = std::atan2(p.y(), p.x());
    if (world.target_present && std::abs(bearing) <= world.half_fov_rad &&
        range >= world.min_visible_m && range <= world.max_visible_m) {
      in.target.status = TrackStatus::kTracking;
      in.target.p_vehicle_target_m = p;
      in.target.confidence = 0.9;
      in.target.t_ns = now_ns_;
      const Eigen::Vector3d n_world(world.face_normal_world.x(), world.face_normal_world.y(), 0);
      in.target.n_vehicle_face =
          plant.toVehicle(n_world + plant.positionWorld()) - plant.toVehicle(plant.positionWorld());
      in.target.normal_sigma_rad = world.face_sigma_rad;
    }
    // With a board: contact while the bumper touches it and the nose is over it; without,
    // within contact_m of the target.
    const bool touching =
        plant.wall ? plant.north_m >= plant.wall_north_m - plant.bumper_travel_m + 0.01 &&
                         std::abs(plant.east_m - world.target_m.y()) <= world.board_half_width_m
                   : range <= world.contact_m;
    in.collision_adc =
        world.target_present && touching ? collision_adc_contact : collision_adc_free;
    return in;
  }

  // One controller period: `edit` may change the inputs (faults) before the step.
  template <typename Edit>
  const Record& step(Edit&& edit) {
    ControllerInputs in = inputs();
    edit(in);
    const ControllerOutput out = controller_.step(in);
    const double dt = controller_.config().period_s;
    plant.step(out.achieved, dt);
    const Eigen::Vector3d p = plant.toVehicle(world.target_m);
    history.push_back({static_cast<double>(now_ns_) * 1e-9, out.state, std::hypot(p.x(), p.y()),
                       std::atan2(p.y(), p.x()), plant.depth_m, out});
    now_ns_ += static_cast<std::int64_t>(std::llround(dt * 1e9));
    return history.back();
  }
  const Record& step() {
    return step([](ControllerInputs&) {});
  }
  void run(double seconds) {
    const auto n = static_cast<int>(std::llround(seconds / controller_.config().period_s));
    for (int i = 0; i < n; ++i) step();
  }
  // Runs until `state` is reached (true) or `seconds` pass (false).
  bool runUntil(HomingState state, double seconds) {
    const auto n = static_cast<int>(std::llround(seconds / controller_.config().period_s));
    for (int i = 0; i < n; ++i) {
      if (step().state == state) return true;
    }
    return false;
  }
  [[nodiscard]] double nowS() const { return static_cast<double>(now_ns_) * 1e-9; }

 private:
  HomingController controller_;
  std::int64_t now_ns_ = 1'000'000'000;
};

}  // namespace ssl::control::test
