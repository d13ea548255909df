// The simulator's HAL: the world, its DroneCAN nodes and camera, the never-asserted GPIO lines.
#include <chrono>
#include <thread>
#include <utility>

#include "hal/mock/mock_gpio.hpp"
#include "hal_bundle.hpp"
#include "sim/hal/sim_vehicle_nodes.hpp"

namespace ssl::auv_homing {
namespace {

struct SimStorage final : HalStorage {
  SimStorage(sim::SimWorld w, bool lockstep)
      : world(std::move(w)),
        world_clock(world),
        // The simulated nodes' ids: the defaults, which applySimVehicle gave the service.
        sim_hal(world, lockstep ? static_cast<const hal::Clock&>(world_clock) : steady,
                sim::SimNodesConfig{},
                lockstep ? sim::SimCameraDevice::SleepFn{}
                         : sim::SimCameraDevice::SleepFn([](std::int64_t ns) {
                             std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
                           })) {}

  hal::SteadyClock steady;
  sim::SimWorld world;
  sim::SimTimeClock world_clock;
  sim::SimHal sim_hal;
  // The simulated vehicle's kill switch and leak sensor: never asserted in these runs.
  hal::mock::MockGpioInput kill{0, false};
  hal::mock::MockGpioInput leak{0, false};
};

}  // namespace

Result<HalBundle> assembleSimHal(const config::ServiceConfig& config, bool lockstep) {
  Result<sim::SimWorld> w = sim::SimWorld::create(*config.sim.config, config.sim.seed);
  if (!w) return w.error();
  auto s = std::make_unique<SimStorage>(std::move(w).value(), lockstep);
  HalBundle b;
  b.io = auv_homing::ServiceIo{&s->sim_hal.camera(), &s->sim_hal.canBus(), &s->kill, &s->leak,
                               nullptr};
  b.clock = lockstep ? static_cast<const hal::Clock*>(&s->world_clock) : &s->steady;
  b.can_interface = "sim0";
  b.sim = &s->sim_hal;
  b.storage = std::move(s);
  return b;
}

}  // namespace ssl::auv_homing
