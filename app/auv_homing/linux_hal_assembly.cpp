// The vehicle's HAL: the V4L2 camera, the SocketCAN bus and the libgpiod lines.
#include <utility>

#include "drivers/gpiod_line.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/v4l2_camera.hpp"
#include "hal_bundle.hpp"

namespace ssl::auv_homing {
namespace {

struct LinuxStorage final : HalStorage {
  hal::SteadyClock steady;
  std::unique_ptr<drivers::V4l2Camera> camera;
  std::unique_ptr<drivers::SocketCanBus> can;
  std::unique_ptr<drivers::GpiodInput> kill;
  std::unique_ptr<drivers::GpiodInput> leak;
  std::unique_ptr<drivers::GpiodOutput> lights;
  std::unique_ptr<drivers::GpiodOutput> status_led;
};

}  // namespace

Result<HalBundle> assembleLinuxHal(const config::ServiceConfig& config) {
  auto s = std::make_unique<LinuxStorage>();
  auto cam = drivers::V4l2Camera::create(config.camera.device);
  if (!cam) return cam.error().withContext("camera");
  s->camera = std::move(cam).value();
  auto bus = drivers::SocketCanBus::open(config.can.bus);
  if (!bus) return bus.error().withContext("can");
  s->can = std::move(bus).value();
  if (config.gpio.kill_switch) {
    auto l = drivers::GpiodInput::open(config.gpio.kill_switch->line);
    if (!l) return l.error().withContext("gpio.kill_switch");
    s->kill = std::move(l).value();
  }
  if (config.gpio.leak) {
    auto l = drivers::GpiodInput::open(*config.gpio.leak);
    if (!l) return l.error().withContext("gpio.leak");
    s->leak = std::move(l).value();
  }
  if (config.gpio.lights) {
    auto l = drivers::GpiodOutput::open(config.gpio.lights->line);
    if (!l) return l.error().withContext("gpio.lights");
    s->lights = std::move(l).value();
  }
  if (config.gpio.status_led) {
    auto l = drivers::GpiodOutput::open(config.gpio.status_led->line);
    if (!l) return l.error().withContext("gpio.status_led");
    s->status_led = std::move(l).value();
  }
  HalBundle b;
  b.io = auv_homing::ServiceIo{s->camera.get(), s->can.get(),    s->kill.get(),
                               s->leak.get(),   s->lights.get(), s->status_led.get()};
  b.clock = &s->steady;
  b.can_interface = config.can.bus.interface;
  b.storage = std::move(s);
  return b;
}

}  // namespace ssl::auv_homing
