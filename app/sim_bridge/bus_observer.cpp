#include "bus_observer.hpp"

#include <algorithm>
#include <string_view>

#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/raw_command.hpp"

namespace ssl::sim_bridge {

namespace msg = hal::dronecan::msg;

BusObserver::BusObserver(std::uint8_t service_node_id) : service_node_id_(service_node_id) {
  (void)rx_.accept(msg::RawCommand::kType);
  (void)rx_.accept(msg::LogMessage::kType);
}

bool BusObserver::push(const hal::CanFrame& frame) {
  hal::dronecan::RxTransfer t;
  if (!rx_.push(frame, t) || t.source_node_id != service_node_id_) return false;
  if (t.data_type_id == msg::RawCommand::kType.id) {
    msg::RawCommand c;
    if (!msg::RawCommand::decode(t.payload, c)) return false;
    ++raw_commands_;
    last_command_ns_ = t.t_ns;
    last_zero_ = std::all_of(c.cmd.begin(), c.cmd.begin() + static_cast<std::ptrdiff_t>(c.count),
                             [](std::int16_t v) { return v == 0; });
    if (last_zero_ && zero_since_ns_ >= 0 && first_zero_ns_ < 0 && t.t_ns >= zero_since_ns_) {
      first_zero_ns_ = t.t_ns;
    }
    return false;
  }
  msg::LogMessage m;
  if (!msg::LogMessage::decode(t.payload, m)) return false;
  constexpr std::string_view kPrefix = "state ";
  const std::string_view text = m.textView();
  if (text.substr(0, kPrefix.size()) != kPrefix) return false;
  last_change_.t_ns = t.t_ns;
  last_change_.text = std::string(text.substr(kPrefix.size()));
  // "A -> B" or "A -> SAFE (reason)": the word after the arrow.
  const std::size_t arrow = last_change_.text.find("-> ");
  std::string to =
      arrow == std::string::npos ? last_change_.text : last_change_.text.substr(arrow + 3);
  to = to.substr(0, to.find(' '));
  last_change_.to = to;
  return true;
}

}  // namespace ssl::sim_bridge
