// Validation of the vehicle and environment parameters, with messages naming the field.
#include "sim/vehicle_params.hpp"

#include <cmath>
#include <sstream>

namespace ssl::sim {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

std::optional<std::string> positive(const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) return field + ": must be > 0, got " + num(v);
  return std::nullopt;
}

std::optional<std::string> nonNegative(const std::string& field, const Eigen::MatrixXd& m) {
  if (!finite(m)) return field + ": must be finite";
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (m(i) < 0.0) {
      return field + "[" + std::to_string(i) + "]: must be >= 0, got " + num(m(i));
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validateEnvironment(const EnvironmentParams& p) {
  if (auto e = positive("water_density_kg_m3", p.water_density_kg_m3)) return e;
  if (auto e = positive("gravity_m_s2", p.gravity_m_s2)) return e;
  if (!(p.surface_pressure_pa >= 0.0) || !std::isfinite(p.surface_pressure_pa)) {
    return "surface_pressure_pa: must be >= 0, got " + num(p.surface_pressure_pa);
  }
  return std::nullopt;
}

std::optional<std::string> validateVehicle(const VehicleParams& p) {
  const RigidBodyParams& b = p.body;
  if (auto e = positive("body.mass_kg", b.mass_kg)) return e;
  for (int i = 0; i < 3; ++i) {
    if (auto e = positive("body.inertia_kg_m2[" + std::to_string(i) + "]", b.inertia_kg_m2[i])) {
      return e;
    }
  }
  if (auto e = nonNegative("body.added_mass", b.added_mass)) return e;
  if (auto e = nonNegative("body.linear_damping", b.linear_damping)) return e;
  if (auto e = nonNegative("body.quadratic_damping", b.quadratic_damping)) return e;
  if (auto e = positive("body.displaced_volume_m3", b.displaced_volume_m3)) return e;
  if (!b.centre_of_buoyancy_m.allFinite()) return "body.centre_of_buoyancy_m: must be finite";
  if (auto e = positive("body.hull_height_m", b.hull_height_m)) return e;
  if (!p.nose_m.allFinite()) return "nose_m: must be finite";
  if (p.thrusters.size() > static_cast<std::size_t>(kMaxThrusters)) {
    return "thrusters: at most " + std::to_string(kMaxThrusters) + " thrusters, got " +
           std::to_string(p.thrusters.size());
  }
  for (std::size_t i = 0; i < p.thrusters.size(); ++i) {
    const ThrusterParams& t = p.thrusters[i];
    const std::string f = "thrusters[" + std::to_string(i) + "]";
    if (!t.position_m.allFinite()) return f + ".position_m: must be finite";
    if (!t.direction.allFinite() || t.direction.norm() < 1e-9) {
      return f + ".direction: must be a finite, non-zero vector";
    }
    if (auto e = positive(f + ".max_forward_n", t.max_forward_n)) return e;
    if (auto e = positive(f + ".max_reverse_n", t.max_reverse_n)) return e;
    if (!(t.time_constant_s >= 0.0) || !std::isfinite(t.time_constant_s)) {
      return f + ".time_constant_s: must be >= 0, got " + num(t.time_constant_s);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!t.name.empty() && p.thrusters[j].name == t.name) {
        return f + ".name: duplicate name '" + t.name + "'";
      }
    }
  }
  return std::nullopt;
}

}  // namespace ssl::sim
