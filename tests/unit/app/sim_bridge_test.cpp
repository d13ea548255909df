// sim-bridge's command line and what it hears of the service on the bus (app/sim_bridge).
// The bridge itself runs in the kernel-test VM (tests/kernel/closed_loop_kernel_test.cpp).
#include <gtest/gtest.h>

#include <array>
#include <string_view>
#include <vector>

#include "bridge_options.hpp"
#include "bus_observer.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace ssl::sim_bridge {
namespace {

namespace dc = hal::dronecan;

ParseOutcome parse(std::vector<std::string_view> extra) {
  std::vector<std::string_view> a = {"--world", "w.yaml",       "--vehicle", "v.yaml",
                                     "--video", "/dev/video11", "--can",     "vcan0"};
  a.insert(a.end(), extra.begin(), extra.end());
  return parseBridgeOptions(a);
}

TEST(SimBridgeOptions, TheRequiredOnesAndTheDefaults) {
  const ParseOutcome p = parse({});
  ASSERT_TRUE(p.options.has_value()) << p.message;
  EXPECT_EQ(p.options->world, "w.yaml");
  EXPECT_EQ(p.options->can, "vcan0");
  EXPECT_EQ(p.options->rtf, 1.0);
  EXPECT_EQ(p.options->camera_scale, 1.0);
  EXPECT_FALSE(p.options->fps.has_value());
  EXPECT_TRUE(p.options->events.empty());

  const std::vector<std::string_view> missing = {"--world", "w.yaml",  "--vehicle",
                                                 "v.yaml",  "--video", "/dev/video11"};
  const ParseOutcome m = parseBridgeOptions(missing);
  EXPECT_FALSE(m.options.has_value());
  EXPECT_EQ(m.message, "--can is required");
}

TEST(SimBridgeOptions, EventsAreSortedAndCheckedByName) {
  const ParseOutcome p = parse({"--gpio-sim", "/sys/x", "--event", "20:camera_start", "--event",
                                "14.5:kill", "--event", "14:camera_stop"});
  ASSERT_TRUE(p.options.has_value()) << p.message;
  ASSERT_EQ(p.options->events.size(), 3U);
  EXPECT_EQ(p.options->events[0].t_s, 14.0);
  EXPECT_EQ(p.options->events[0].action, Action::kCameraStop);
  EXPECT_EQ(p.options->events[1].action, Action::kKill);
  EXPECT_EQ(p.options->events[2].action, Action::kCameraStart);
  for (const char* name : {"kill", "unkill", "leak", "dry", "camera_stop", "camera_start",
                           "nodes_silent", "nodes_resume"}) {
    const std::optional<Action> a = actionFromName(name);
    ASSERT_TRUE(a.has_value()) << name;
    EXPECT_STREQ(actionName(*a), name);
  }

  EXPECT_EQ(parse({"--event", "3:explode"}).message,
            "--event '3:explode': unknown action (see --help)");
  EXPECT_EQ(parse({"--event", "kill"}).message, "--event 'kill': not T:ACTION");
  EXPECT_EQ(parse({"--event", "-1:kill"}).message,
            "--event '-1:kill': the time is not a number >= 0");
  // A switch event without the gpio-sim chip would be a test that cannot do what it says.
  EXPECT_EQ(parse({"--event", "3:leak"}).message, "a kill or leak --event needs --gpio-sim");
  EXPECT_TRUE(parse({"--event", "3:nodes_silent"}).options.has_value());
}

TEST(SimBridgeOptions, ValuesOutOfRangeAreRefusedByName) {
  EXPECT_EQ(parse({"--rtf", "2"}).message,
            "--rtf '2': above 1: the world would run ahead of the service");
  EXPECT_EQ(parse({"--rtf", "0"}).message, "--rtf '0': not a positive number");
  EXPECT_EQ(parse({"--camera-scale", "1.5"}).message, "--camera-scale '1.5': above 1");
  EXPECT_EQ(parse({"--supersample", "0"}).message, "--supersample '0': not 1..8");
  EXPECT_EQ(parse({"--kill-line", "x"}).message, "--kill-line 'x': not a line offset (0..63)");
  EXPECT_EQ(parse({"--bogus"}).message, "unknown option '--bogus'");
  EXPECT_EQ(parse({"stray"}).message, "unexpected argument 'stray'");
  const ParseOutcome h = parse({"--help"});
  EXPECT_TRUE(h.help);
  EXPECT_NE(h.message.find("usage: sim-bridge"), std::string::npos);
}

// Pushes one transfer of `payload` from `node`, at t_ns, into the observer.
template <typename Msg>
bool pushMessage(BusObserver& o, const Msg& m, std::uint8_t node, std::uint8_t tid,
                 std::int64_t t_ns) {
  std::array<std::uint8_t, 256> buf{};
  const std::size_t n = m.encode(buf);
  std::array<hal::CanFrame, 40> frames{};
  const std::size_t k =
      dc::encodeTransfer({16, Msg::kType.id, Msg::kType.signature, node, tid},
                         std::span<const std::uint8_t>(buf.data(), n), frames, t_ns);
  EXPECT_GT(k, 0U);
  bool completed = false;
  for (std::size_t i = 0; i < k; ++i) completed = o.push(frames[i]) || completed;
  return completed;
}

TEST(SimBridgeBusObserver, TimesTheFirstZeroCommandAfterAFault) {
  BusObserver o(1);
  dc::msg::RawCommand c;
  c.count = 5;
  c.cmd = {100, -200, 0, 0, 50};
  EXPECT_FALSE(pushMessage(o, c, 1, 0, 1'000'000));
  EXPECT_EQ(o.rawCommands(), 1U);
  EXPECT_FALSE(o.lastCommandZero());
  o.watchZeroFrom(2'000'000);
  c.cmd = {};
  // A zero command before the fault does not count, one from another node neither.
  EXPECT_FALSE(pushMessage(o, c, 1, 1, 1'500'000));
  EXPECT_EQ(o.firstZeroNs(), -1);
  EXPECT_FALSE(pushMessage(o, c, 7, 0, 3'000'000));
  EXPECT_EQ(o.firstZeroNs(), -1);
  EXPECT_EQ(o.rawCommands(), 2U);
  c.cmd = {1, 0, 0, 0, 0};
  EXPECT_FALSE(pushMessage(o, c, 1, 2, 3'500'000));
  EXPECT_EQ(o.firstZeroNs(), -1);
  c.cmd = {};
  EXPECT_FALSE(pushMessage(o, c, 1, 3, 4'000'000));
  EXPECT_EQ(o.firstZeroNs(), 4'000'000);
  EXPECT_FALSE(pushMessage(o, c, 1, 4, 5'000'000));
  EXPECT_EQ(o.firstZeroNs(), 4'000'000);  // the first, not the latest
  EXPECT_TRUE(o.lastCommandZero());
  EXPECT_EQ(o.lastCommandNs(), 5'000'000);
}

TEST(SimBridgeBusObserver, ReadsTheStateFromTheServicesLogMessages) {
  BusObserver o(1);
  EXPECT_EQ(o.state(), "SEARCH");
  dc::msg::LogMessage m;
  (void)m.setSource("auv-homing");
  (void)m.setText("state HOME -> SAFE (kill_switch)");
  EXPECT_TRUE(pushMessage(o, m, 1, 0, 9'000'000));
  EXPECT_EQ(o.state(), "SAFE");
  EXPECT_EQ(o.lastChange().text, "HOME -> SAFE (kill_switch)");
  EXPECT_EQ(o.lastChange().t_ns, 9'000'000);
  (void)m.setText("state SAFE -> SEARCH");
  EXPECT_TRUE(pushMessage(o, m, 1, 1, 10'000'000));
  EXPECT_EQ(o.state(), "SEARCH");
  // Other log lines, and another node's states, are not the service's state.
  (void)m.setText("param home.standoff_m = 3");
  EXPECT_FALSE(pushMessage(o, m, 1, 2, 11'000'000));
  (void)m.setText("state X -> DOCKED");
  EXPECT_FALSE(pushMessage(o, m, 9, 0, 12'000'000));
  EXPECT_EQ(o.state(), "SEARCH");
}

}  // namespace
}  // namespace ssl::sim_bridge
