// The drivers' per-frame paths allocate nothing: global operator new counts calls.
//
// This file replaces every global operator new / delete (as tests/unit/detect/
// detector_alloc_test.cpp does), so it is its own test executable. Counting covers only the
// steady-state loop: acquire/release, send/receive, poll; opening a device may allocate.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/videodev2.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "drivers/gpiod_line.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/unique_fd.hpp"
#include "drivers/v4l2_camera.hpp"
#include "vm_env.hpp"

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

namespace ssl::drivers {
namespace {

using hal::IoResult;

std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(DriverAlloc, CountingHookSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  {
    auto a = std::make_unique<int>(3);
    std::vector<double> v(100);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 2);
}

void captureWithoutAllocating(std::uint32_t fourcc) {
  V4l2CameraConfig config;
  config.device_path = kernel_test::vmEnv("SSL_VM_VIDEO");
  config.pixel_formats = {fourcc};
  auto cam = V4l2Camera::create(config);
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  hal::CameraFrame f;
  ASSERT_EQ(cam.value()->acquire(2'000'000'000, f), IoResult::kOk);  // warm-up
  cam.value()->release(f);
  int ok = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 10; ++i) {
    if (cam.value()->acquire(2'000'000'000, f) == IoResult::kOk) {
      ++ok;
      cam.value()->release(f);
    }
  }
  g_counting = false;
  EXPECT_EQ(ok, 10);
  EXPECT_EQ(g_allocations.load(), 0) << fourccText(fourcc);
}

TEST(DriverAlloc, V4l2AcquireAndReleaseAllocateNothing) {
  captureWithoutAllocating(V4L2_PIX_FMT_GREY);  // zero copy
  captureWithoutAllocating(V4L2_PIX_FMT_YUYV);  // luma copied into preallocated planes
}

TEST(DriverAlloc, SocketCanSendAndReceiveAllocateNothing) {
  SocketCanConfig config;
  config.interface = kernel_test::vmEnv("SSL_VM_CAN");
  auto a = SocketCanBus::open(config);
  auto b = SocketCanBus::open(config);
  ASSERT_TRUE(a.ok() && b.ok());
  int sent = 0;
  int received = 0;
  hal::CanFrame f;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 100; ++i) {
    if (a.value()->send(hal::CanFrame::extended(0x100 + i, {1, 2, 3})) == IoResult::kOk) ++sent;
    b.value()->waitReadable(100'000'000);
    if (b.value()->receive(f) == IoResult::kOk) ++received;
  }
  g_counting = false;
  EXPECT_EQ(sent, 100);
  EXPECT_EQ(received, 100);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(DriverAlloc, GpioPollAllocatesNothing) {
  GpioLineConfig c;
  c.chip = kernel_test::vmEnv("SSL_VM_GPIOCHIP");
  c.offset = 6;
  const std::string pull = kernel_test::vmEnv("SSL_VM_GPIO_SIM_SYSFS") + "/sim_gpio6/pull";
  ASSERT_TRUE(kernel_test::writeSysfs(pull, "pull-down"));
  auto in = GpiodInput::open(c);
  ASSERT_TRUE(in.ok()) << in.error().message;
  ASSERT_TRUE(kernel_test::writeSysfs(pull, "pull-up"));  // an edge is pending
  hal::GpioEvent ev;
  bool level = false;
  g_allocations = 0;
  g_counting = true;
  in.value()->waitEdge(1'000'000'000);
  const IoResult r = in.value()->poll(monoNs(), ev);
  in.value()->read(level);
  g_counting = false;
  EXPECT_EQ(r, IoResult::kOk);
  EXPECT_TRUE(level);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace ssl::drivers
