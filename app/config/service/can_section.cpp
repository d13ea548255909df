// auv-homing.yaml's `can:`: the SocketCAN bus, our DroneCAN node, and the devices on the bus
// (thrusters, IMU, depth sensor, collision sensor) with their RX checks.
#include <algorithm>
#include <string>

#include "config/service/section_readers.hpp"
#include "yaml/node_text.hpp"

namespace ssl::config::service_sections {
namespace {

using yaml::Fail;
using yaml::Failure;
using yaml::Range;
using yaml::Section;

// {period_ms, timeout_ms, lag_factor} of an RX check.
Fail rxCheckFields(const Section& c, hal::RxCheckConfig* out) {
  if (auto f = c.millis("period_ms", &out->expected_period_ns, Range::positive())) return f;
  if (auto f = c.millis("timeout_ms", &out->timeout_ns, Range::positive())) return f;
  if (auto f = c.real("lag_factor", &out->lag_factor, Range::within(1.0, 100.0))) return f;
  if (out->timeout_ns < out->expected_period_ns) {
    return Failure{c.line(), c.path() + ": timeout_ms must be at least period_ms"};
  }
  return std::nullopt;
}

// The optional `check` sub-map of a device.
Fail rxCheck(const Section& device, hal::RxCheckConfig* out) {
  if (!device.has("check")) return std::nullopt;
  Section c;
  if (auto f = device.open("check", {"period_ms", "timeout_ms", "lag_factor"}, &c)) return f;
  return rxCheckFields(c, out);
}

Fail thrusters(const Section& s, int allocated, hal::ThrustersConfig* t) {
  Section m;
  if (auto f = s.open("thrusters",
                      {"count", "rate_hz", "send_on_new_setpoint", "priority",
                       "setpoint_timeout_ms", "limit", "reversed", "status_check"},
                      &m)) {
    return f;
  }
  if (auto f = m.integer("count", 1, 8, &t->count)) return f;
  if (static_cast<int>(t->count) != allocated) {
    return m.bad("count", std::to_string(t->count) + ", but controller.allocation has " +
                              std::to_string(allocated) + " thrusters");
  }
  if (auto f = m.real("rate_hz", &t->rate_hz, Range::within(50.0, 200.0))) return f;
  if (auto f = m.boolean("send_on_new_setpoint", &t->send_on_new_setpoint)) return f;
  if (auto f = m.integer("priority", 0, 31, &t->priority)) return f;
  if (auto f = m.millis("setpoint_timeout_ms", &t->setpoint_timeout_ns, Range::positive())) {
    return f;
  }
  if (m.has("limit")) {
    const yaml::Value v = m.value("limit");
    if (!v.isList() || v.size() != t->count) {
      return v.bad("expected a list of " + std::to_string(t->count) + " numbers in [0, 1], got " +
                   yaml::shape(v.node()));
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      const yaml::Value item = v.item(i);
      double x = 0.0;
      if (!item.decode(&x) || !(x >= 0.0 && x <= 1.0)) {
        return item.bad("must be in [0, 1], got " + yaml::describe(item.node()));
      }
      t->limit[i] = static_cast<float>(x);
    }
  }
  if (m.has("reversed")) {
    const yaml::Value v = m.value("reversed");
    if (!v.isList() || v.size() != t->count) {
      return v.bad("expected a list of " + std::to_string(t->count) + " true/false, got " +
                   yaml::shape(v.node()));
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      bool x = false;
      if (auto f = v.item(i).boolean(&x)) return f;
      t->reversed[i] = x;
    }
  }
  if (m.has("status_check")) {
    Section c;
    if (auto f = m.open("status_check", {"period_ms", "timeout_ms", "lag_factor"}, &c)) return f;
    return rxCheckFields(c, &t->status_check);
  }
  return std::nullopt;
}

Fail imu(const Section& s, hal::ImuConfig* imu) {
  Section m;
  if (auto f = s.open("imu", {"node_id", "use_solution", "use_raw_imu", "check"}, &m)) return f;
  if (auto f = m.integer("node_id", 0, 127, &imu->node_id)) return f;
  if (auto f = m.boolean("use_solution", &imu->use_solution)) return f;
  if (auto f = m.boolean("use_raw_imu", &imu->use_raw_imu)) return f;
  if (!imu->use_solution && !imu->use_raw_imu) {
    return Failure{m.line(), "can.imu: use_solution and use_raw_imu cannot both be false"};
  }
  return rxCheck(m, &imu->check);
}

Fail depth(const Section& s, hal::DepthConfig* d) {
  Section m;
  if (auto f = s.open("depth",
                      {"node_id", "water_density_kg_m3", "surface_pressure_pa", "gravity_m_s2",
                       "min_pressure_pa", "max_pressure_pa", "check"},
                      &m)) {
    return f;
  }
  if (auto f = m.integer("node_id", 0, 127, &d->node_id)) return f;
  if (auto f =
          m.real("water_density_kg_m3", &d->water_density_kg_m3, Range::within(900.0, 1100.0))) {
    return f;
  }
  if (auto f = m.real("surface_pressure_pa", &d->surface_pressure_pa, Range::positive())) {
    return f;
  }
  if (auto f = m.real("gravity_m_s2", &d->gravity_m_s2, Range::within(9.7, 9.9))) return f;
  if (auto f = m.real("min_pressure_pa", &d->min_pressure_pa, Range::nonNegative())) return f;
  if (auto f = m.real("max_pressure_pa", &d->max_pressure_pa, Range::positive())) return f;
  if (!(d->min_pressure_pa < d->max_pressure_pa)) {
    return Failure{m.line(), "can.depth: min_pressure_pa must be below max_pressure_pa"};
  }
  return rxCheck(m, &d->check);
}

Fail collision(const Section& s, CanSection* can) {
  Section m;
  hal::CollisionConfig& col = can->collision;
  if (auto f =
          s.open("collision",
                 {"node_id", "key", "contact_v", "release_v", "counts_per_volt", "check"}, &m)) {
    return f;
  }
  if (auto f = m.integer("node_id", 0, 127, &col.node_id)) return f;
  if (m.has("key")) {
    std::string key;
    if (auto f = m.text("key", &key)) return f;
    if (key.size() > col.key.size()) {
      return m.bad("key", "at most " + std::to_string(col.key.size()) +
                              " characters (a single-frame KeyValue), got '" + key + "'");
    }
    col.key.fill('\0');
    std::copy(key.begin(), key.end(), col.key.begin());
  }
  double contact = col.contact_v;
  double release = col.release_v;
  if (auto f = m.real("contact_v", &contact, Range::positive())) return f;
  if (auto f = m.real("release_v", &release, Range::nonNegative())) return f;
  if (!(release < contact)) {
    return Failure{m.line(), "can.collision: release_v must be below contact_v (hysteresis)"};
  }
  col.contact_v = static_cast<float>(contact);
  col.release_v = static_cast<float>(release);
  if (auto f = m.real("counts_per_volt", &can->collision_counts_per_volt, Range::positive())) {
    return f;
  }
  return rxCheck(m, &col.check);
}

}  // namespace

Fail readCan(const Section& root, const Context& ctx, int allocated, CanSection* out) {
  Section s = Section::absent("can", 1, kStyle);
  if (root.has("can")) {
    if (auto f = root.open(
            "can",
            {"interface", "node_id", "heartbeat_ms", "receive_buffer_bytes", "bus_off_restart_ms",
             "thrusters", "imu", "depth", "collision", "params_file"},
            &s)) {
      return f;
    }
  }
  if (!ctx.simHal()) {
    if (auto f = s.require({"interface", "node_id"})) return f;
  } else {
    out->node.node_id = 1;  // free on the simulated bus (its nodes are 10-12 and 20-27)
  }
  if (auto f = s.text("interface", &out->bus.interface)) return f;
  if (auto f = s.integer("node_id", 1, 125, &out->node.node_id)) return f;
  if (auto f = s.millis("heartbeat_ms", &out->node.heartbeat_period_ns, Range::positive())) {
    return f;
  }
  if (s.has("heartbeat_ms") && out->node.heartbeat_period_ns > 1'000'000'000) {
    return s.bad("heartbeat_ms", "must be at most 1000 (the DroneCAN specification's maximum)");
  }
  if (auto f = s.integer("receive_buffer_bytes", 0, 1 << 30, &out->bus.receive_buffer_bytes)) {
    return f;
  }
  if (auto f = s.millis("bus_off_restart_ms", &out->bus.bus_off_restart_ns, Range::nonNegative())) {
    return f;
  }
  if (auto f = readPath(s, "params_file", ctx.base_dir, &out->params_file, true)) return f;
  // Thrusters: one RawCommand entry per allocation column unless told otherwise, and then it
  // must agree.
  out->thrusters.count = static_cast<std::size_t>(allocated);
  if (s.has("thrusters")) {
    if (auto f = thrusters(s, allocated, &out->thrusters)) return f;
  }
  if (s.has("imu")) {
    if (auto f = imu(s, &out->imu)) return f;
  }
  if (s.has("depth")) {
    if (auto f = depth(s, &out->depth)) return f;
  }
  if (s.has("collision")) return collision(s, out);
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
