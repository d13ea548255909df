// NodeServices: decode, check, answer; the writes go to the controller through TuningRing.
#include "node_services.hpp"

#include <cmath>
#include <cstdio>

#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/restart_node.hpp"

namespace ssl::auv_homing {
namespace {

namespace msg = hal::dronecan::msg;
using control::TunableParam;
using Level = msg::LogMessage::Level;

constexpr std::uint8_t kLogPriority = 28;  // below every control message (RawCommand: 8..)
constexpr std::string_view kPrefix = "controller.";

TunableParam paramOf(std::size_t i) { return static_cast<TunableParam>(i); }

msg::ParamValue valueOf(TunableParam p, double x) {
  return control::tunableSpec(p).integer ? msg::ParamValue::ofInteger(std::llround(x))
                                         : msg::ParamValue::ofReal(static_cast<float>(x));
}

msg::ParamNumericValue numericOf(TunableParam p, double x) {
  return control::tunableSpec(p).integer ? msg::ParamNumericValue::ofInteger(std::llround(x))
                                         : msg::ParamNumericValue::ofReal(static_cast<float>(x));
}

// "controller.<name>" into a fixed buffer (names are at most 92 bytes: TunableParam's test).
std::string_view fullName(TunableParam p, std::array<char, 96>& buf) {
  const std::string_view n = control::tunableSpec(p).name;
  std::size_t k = 0;
  for (const char c : kPrefix) buf[k++] = c;
  for (const char c : n) {
    if (k < buf.size()) buf[k++] = c;
  }
  return {buf.data(), k};
}

}  // namespace

NodeServices::NodeServices(hal::dronecan::DroneCanNode& node,
                           const control::ControllerConfig& configured,
                           const config::TuningValues& tuning, const NodeIdentity& identity,
                           bool can_save, TuningRing& changes, ParamSaveChannel& save)
    : node_(node), identity_(identity), can_save_(can_save), changes_(changes), save_(save) {
  for (std::size_t i = 0; i < control::kTunableCount; ++i) {
    const TunableParam p = paramOf(i);
    if (!control::tunableApplies(configured, p)) continue;
    const double c = control::tunableValue(configured, p);
    defaults_.value[i] = c;
    defaults_.present[i] = true;
    values_.value[i] = tuning.present[i] ? tuning.value[i] : c;
    values_.present[i] = true;
    ranges_[i] = control::tunableRange(p, c);
    present_[n_present_++] = static_cast<int>(i);
  }
}

bool NodeServices::serveAll() {
  return node_.serve(msg::GetNodeInfo::kType, *this) &&
         node_.serve(msg::RestartNode::kType, *this) &&
         node_.serve(msg::ParamGetSet::kType, *this) &&
         node_.serve(msg::ParamExecuteOpcode::kType, *this);
}

void NodeServices::log(Level level, std::string_view text, std::int64_t now_ns) {
  msg::LogMessage m;
  m.level = level;
  (void)m.setSource("auv_homing");
  (void)m.setText(text);  // cut at 90 bytes: what fits is still worth sending
  (void)node_.publish(m, kLogPriority, now_ns);
}

std::size_t NodeServices::onRequest(const hal::dronecan::RxTransfer& request,
                                    const hal::dronecan::ServiceCall& call,
                                    std::span<std::uint8_t> response) {
  switch (request.data_type_id) {
    case msg::GetNodeInfo::kType.id:
      return nodeInfo(response, call.now_ns);
    case msg::RestartNode::kType.id: {
      const std::size_t n = restart(request, response);
      if (restart_.load(std::memory_order_relaxed)) {
        log(Level::kWarning, "RestartNode: restarting", call.now_ns);
      } else if (n != hal::dronecan::kNoResponse) {
        log(Level::kWarning, armed_ ? "RestartNode refused: armed" : "RestartNode refused",
            call.now_ns);
      }
      return n;
    }
    case msg::ParamGetSet::kType.id:
      return getSet(request, call.now_ns, response);
    case msg::ParamExecuteOpcode::kType.id:
      return executeOpcode(request, call, response);
    default:
      return hal::dronecan::kNoResponse;
  }
}

std::size_t NodeServices::nodeInfo(std::span<std::uint8_t> response, std::int64_t now_ns) {
  msg::GetNodeInfoResponse r;
  r.status = node_.status(now_ns);
  r.software_version.major = identity_.software_major;
  r.software_version.minor = identity_.software_minor;
  if (identity_.has_vcs_commit) {
    r.software_version.optional_field_flags = msg::SoftwareVersion::kOptionalFieldFlagVcsCommit;
    r.software_version.vcs_commit = identity_.vcs_commit;
  }
  r.hardware_version.unique_id = identity_.unique_id;
  (void)r.setName(identity_.name);
  ++counters_.node_info;
  const std::size_t n = r.encode(response);
  return n == hal::dronecan::kEncodeError ? hal::dronecan::kNoResponse : n;
}

std::size_t NodeServices::restart(const hal::dronecan::RxTransfer& request,
                                  std::span<std::uint8_t> response) {
  msg::RestartNodeRequest q;
  if (!msg::RestartNodeRequest::decode(request.payload, q)) return hal::dronecan::kNoResponse;
  msg::RestartNodeResponse r;
  // The specification's magic number guards against a stray request; armed, a restart would
  // leave the thrusters to the ESCs' timeout mid-mission.
  r.ok = q.magic_number == msg::RestartNode::kMagicNumber && !armed_;
  if (r.ok) {
    restart_.store(true, std::memory_order_release);
  } else {
    ++counters_.restarts_refused;
  }
  return r.encode(response);
}

int NodeServices::paramAt(std::size_t index) const {
  return index < n_present_ ? present_[index] : -1;
}

const char* NodeServices::write(TunableParam p, double x) {
  const auto i = static_cast<std::size_t>(p);
  if (armed_ && !control::tunableSpec(p).safe_live) {
    ++counters_.refused_armed;
    return "armed, not safe live";
  }
  if (!std::isfinite(x) || x < ranges_[i].min || x > ranges_[i].max) {
    ++counters_.refused_range;
    return "out of range";
  }
  if (!changes_.tryPush(TuningChange{p, x})) {
    ++counters_.refused_busy;
    return "controller busy";
  }
  values_.value[i] = x;
  ++counters_.sets;
  return nullptr;
}

std::size_t NodeServices::getSet(const hal::dronecan::RxTransfer& request, std::int64_t now_ns,
                                 std::span<std::uint8_t> response) {
  msg::ParamGetSetRequest q;
  if (!msg::ParamGetSetRequest::decode(request.payload, q)) return hal::dronecan::kNoResponse;
  // By name when one is given (the specification: the index is then ignored), else by index.
  int found = -1;
  if (q.name_length > 0) {
    const std::string_view name = q.nameView();
    if (name.substr(0, kPrefix.size()) == kPrefix) {
      if (auto p = control::findTunable(name.substr(kPrefix.size()))) {
        if (values_.present[static_cast<std::size_t>(*p)]) found = static_cast<int>(*p);
      }
    }
  } else {
    found = paramAt(q.index);
  }
  msg::ParamGetSetResponse r;
  if (found < 0) {
    ++counters_.unknown;  // an empty name and value: "no such parameter"
    return r.encode(response);
  }
  const TunableParam p = paramOf(static_cast<std::size_t>(found));
  const auto i = static_cast<std::size_t>(found);
  std::array<char, 96> name_buf{};
  const std::string_view name = fullName(p, name_buf);
  if (q.value.tag == msg::ParamValue::Tag::kEmpty) {
    ++counters_.reads;
  } else {
    const char* refused = nullptr;
    double x = 0.0;
    const bool integer = control::tunableSpec(p).integer;
    if (q.value.tag == msg::ParamValue::Tag::kInteger) {
      x = static_cast<double>(q.value.integer_value);
    } else if (q.value.tag == msg::ParamValue::Tag::kReal) {
      x = q.value.real_value;
      if (integer && x != std::floor(x)) refused = "not an integer";
    } else {
      refused = "not a number";
    }
    if (refused != nullptr) ++counters_.refused_type;
    if (refused == nullptr) refused = write(p, x);
    char text[msg::LogMessage::kMaxText + 1];
    if (refused != nullptr) {
      (void)std::snprintf(text, sizeof text, "param %.*s refused: %s",
                          static_cast<int>(name.size()), name.data(), refused);
      log(Level::kWarning, text, now_ns);
    } else {
      (void)std::snprintf(text, sizeof text, "param %.*s = %.6g", static_cast<int>(name.size()),
                          name.data(), x);
      log(Level::kInfo, text, now_ns);
    }
  }
  r.value = valueOf(p, values_.value[i]);
  r.default_value = valueOf(p, defaults_.value[i]);
  r.max_value = numericOf(p, ranges_[i].max);
  r.min_value = numericOf(p, ranges_[i].min);
  (void)r.setName(name);
  const std::size_t n = r.encode(response);
  return n == hal::dronecan::kEncodeError ? hal::dronecan::kNoResponse : n;
}

std::size_t NodeServices::executeOpcode(const hal::dronecan::RxTransfer& request,
                                        const hal::dronecan::ServiceCall& call,
                                        std::span<std::uint8_t> response) {
  msg::ParamExecuteOpcodeRequest q;
  if (!msg::ParamExecuteOpcodeRequest::decode(request.payload, q)) {
    return hal::dronecan::kNoResponse;
  }
  msg::ParamExecuteOpcodeResponse r;
  const bool known = q.opcode == msg::ParamExecuteOpcode::kOpcodeSave ||
                     q.opcode == msg::ParamExecuteOpcode::kOpcodeErase;
  const ParamSaveChannel::Op op = q.opcode == msg::ParamExecuteOpcode::kOpcodeSave
                                      ? ParamSaveChannel::Op::kSave
                                      : ParamSaveChannel::Op::kErase;
  if (known && can_save_ && !save_pending_ && save_.request(op, values_)) {
    save_pending_ = true;
    save_call_ = call;
    return hal::dronecan::kDeferResponse;
  }
  ++counters_.save_failures;
  log(Level::kWarning,
      !known       ? "ExecuteOpcode: unknown opcode"
      : !can_save_ ? "ExecuteOpcode refused: no can.params_file"
                   : "ExecuteOpcode refused: a save in progress",
      call.now_ns);
  return r.encode(response);
}

void NodeServices::step(std::int64_t now_ns) {
  bool ok = false;
  if (!save_pending_ || !save_.takeResult(&ok)) return;
  save_pending_ = false;
  if (ok) {
    ++counters_.saves;
  } else {
    ++counters_.save_failures;
  }
  log(ok ? Level::kInfo : Level::kError, ok ? "params saved" : "params save failed", now_ns);
  msg::ParamExecuteOpcodeResponse r;
  r.ok = ok;
  std::array<std::uint8_t, 8> buf{};
  const std::size_t n = r.encode(buf);
  if (n != hal::dronecan::kEncodeError) {
    (void)node_.respond(msg::ParamExecuteOpcode::kType, save_call_,
                        std::span<const std::uint8_t>(buf.data(), n), now_ns);
  }
}

}  // namespace ssl::auv_homing
