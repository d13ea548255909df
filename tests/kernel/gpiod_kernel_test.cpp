// GpiodInput / GpiodOutput against the kernel's gpio-sim, driven and read from its sysfs side.
#include <gtest/gtest.h>
#include <time.h>

#include <cerrno>
#include <string>

#include "drivers/gpiod_line.hpp"
#include "vm_env.hpp"

namespace ssl::drivers {
namespace {

using hal::GpioEdge;
using hal::GpioEvent;
using hal::IoResult;
using kernel_test::readSysfs;
using kernel_test::vmEnv;
using kernel_test::writeSysfs;

std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr std::int64_t kSecond = 1'000'000'000;

// /init made one gpio-sim chip of 8 lines, 0-3 named ssl-line0..3 (scripts/vm/init.sh).
class GpiodKernel : public ::testing::Test {
 protected:
  void SetUp() override {
    chip_ = vmEnv("SSL_VM_GPIOCHIP");
    sim_ = vmEnv("SSL_VM_GPIO_SIM_SYSFS");
    ASSERT_FALSE(chip_.empty());
    ASSERT_FALSE(sim_.empty());
  }
  // The simulator's side: what an external circuit would do to an input.
  void pull(int offset, bool up) {
    ASSERT_TRUE(writeSysfs(sim_ + "/sim_gpio" + std::to_string(offset) + "/pull",
                           up ? "pull-up" : "pull-down"));
  }
  // The electrical level the chip sees on a line (what our output drives).
  std::string simValue(int offset) {
    return readSysfs(sim_ + "/sim_gpio" + std::to_string(offset) + "/value");
  }
  GpioLineConfig line(int offset) const {
    GpioLineConfig c;
    c.chip = chip_;
    c.offset = offset;
    return c;
  }
  // Waits (at most 1 s) for the kernel's edge, then polls the debounced event at `now_ns`.
  static IoResult nextEvent(GpiodInput& in, std::int64_t now_ns, GpioEvent& ev) {
    in.waitEdge(kSecond);
    return in.poll(now_ns, ev);
  }
  std::string chip_;
  std::string sim_;
};

TEST_F(GpiodKernel, LinesFoundByNameOrOffsetAndBadOnesNamed) {
  GpioLineConfig by_name = line(-1);
  by_name.line_name = "ssl-line2";
  auto a = GpiodInput::open(by_name);
  ASSERT_TRUE(a.ok()) << a.error().message;
  // The same line by offset is now busy: the error says by whom.
  GpioLineConfig by_offset = line(2);
  by_offset.consumer = "second";
  auto busy = GpiodInput::open(by_offset);
  ASSERT_FALSE(busy.ok());
  EXPECT_NE(busy.error().message.find("EBUSY"), std::string::npos) << busy.error().message;
  EXPECT_NE(busy.error().message.find("ssl-homing"), std::string::npos) << busy.error().message;

  GpioLineConfig no_name = line(-1);
  no_name.line_name = "no-such-line";
  auto b = GpiodInput::open(no_name);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("'no-such-line'"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("no line of that name"), std::string::npos);

  auto c = GpiodOutput::open(line(8));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("out of range (the chip has 8 lines)"), std::string::npos)
      << c.error().message;

  GpioLineConfig no_chip = line(0);
  no_chip.chip = "gpiochip99";
  auto d = GpiodInput::open(no_chip);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("gpiochip99"), std::string::npos) << d.error().message;
}

TEST_F(GpiodKernel, InputEdgesFromTheSimulatorCarryKernelTimestamps) {
  pull(0, false);
  auto in = GpiodInput::open(line(0));
  ASSERT_TRUE(in.ok()) << in.error().message;
  bool level = true;
  ASSERT_EQ(in.value()->read(level), IoResult::kOk);
  EXPECT_FALSE(level);
  GpioEvent ev;
  EXPECT_EQ(in.value()->poll(monoNs(), ev), IoResult::kWouldBlock);  // nothing happened yet

  for (int i = 0; i < 20; ++i) {
    const bool up = i % 2 == 0;
    const std::int64_t t_before = monoNs();
    pull(0, up);
    const std::int64_t t_after = monoNs();
    ASSERT_EQ(nextEvent(*in.value(), monoNs(), ev), IoResult::kOk) << "toggle " << i;
    EXPECT_EQ(ev.edge, up ? GpioEdge::kRising : GpioEdge::kFalling);
    EXPECT_GE(ev.t_ns, t_before);
    EXPECT_LE(ev.t_ns, t_after);
    ASSERT_EQ(in.value()->read(level), IoResult::kOk);
    EXPECT_EQ(level, up);
  }
  EXPECT_EQ(in.value()->poll(monoNs(), ev), IoResult::kWouldBlock);
  const auto counters = in.value()->counters();
  EXPECT_EQ(counters.events, 20u);
  EXPECT_EQ(counters.bounces, 0u);
  EXPECT_EQ(counters.event_overflow, 0u);
}

TEST_F(GpiodKernel, ActiveLowInputReportsLogicalLevels) {
  pull(1, true);  // a switch to ground with a pull-up: open = high = inactive
  GpioLineConfig c = line(1);
  c.active_low = true;
  auto in = GpiodInput::open(c);
  ASSERT_TRUE(in.ok()) << in.error().message;
  bool active = true;
  ASSERT_EQ(in.value()->read(active), IoResult::kOk);
  EXPECT_FALSE(active);
  pull(1, false);  // closed: low = active
  GpioEvent ev;
  ASSERT_EQ(nextEvent(*in.value(), monoNs(), ev), IoResult::kOk);
  EXPECT_EQ(ev.edge, GpioEdge::kRising);
  ASSERT_EQ(in.value()->read(active), IoResult::kOk);
  EXPECT_TRUE(active);
}

TEST_F(GpiodKernel, BouncesShorterThanTheDebouncePeriodAreFiltered) {
  pull(4, false);
  GpioLineConfig c = line(4);
  c.debounce_ns = kSecond;  // far longer than three sysfs writes take, even under TCG
  auto in = GpiodInput::open(c);
  ASSERT_TRUE(in.ok()) << in.error().message;
  pull(4, true);
  pull(4, false);
  pull(4, true);  // contact bounce: up, down, up
  GpioEvent ev;
  const std::int64_t t_now = monoNs();
  in.value()->waitEdge(kSecond);
  EXPECT_EQ(in.value()->poll(t_now, ev), IoResult::kWouldBlock);  // not stable long enough
  // Time is an argument: one second on, the last level has held for the period.
  ASSERT_EQ(in.value()->poll(monoNs() + 2 * kSecond, ev), IoResult::kOk);
  EXPECT_EQ(ev.edge, GpioEdge::kRising);
  EXPECT_EQ(in.value()->poll(monoNs() + 3 * kSecond, ev), IoResult::kWouldBlock);
  const auto counters = in.value()->counters();
  EXPECT_EQ(counters.events, 1u);
  EXPECT_EQ(counters.bounces, 2u);
}

TEST_F(GpiodKernel, OutputsAreReadBackOnTheSimulatorSide) {
  GpioLineConfig c = line(3);
  c.initial_active = true;
  auto out = GpiodOutput::open(c);
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(simValue(3), "1");
  EXPECT_TRUE(out.value()->get());
  ASSERT_EQ(out.value()->set(false), IoResult::kOk);
  EXPECT_EQ(simValue(3), "0");
  EXPECT_FALSE(out.value()->get());
  ASSERT_EQ(out.value()->set(true), IoResult::kOk);
  EXPECT_EQ(simValue(3), "1");

  GpioLineConfig low = line(5);
  low.active_low = true;  // e.g. an LED between the supply and the pin
  auto led = GpiodOutput::open(low);
  ASSERT_TRUE(led.ok()) << led.error().message;
  EXPECT_EQ(simValue(5), "1");  // inactive = high
  ASSERT_EQ(led.value()->set(true), IoResult::kOk);
  EXPECT_EQ(simValue(5), "0");
}

}  // namespace
}  // namespace ssl::drivers
