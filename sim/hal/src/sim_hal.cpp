// SimHal: one simulator-side step: world, samples on the bus, frames to the camera, ESCs.
#include "sim/hal/sim_hal.hpp"

#include <utility>

namespace ssl::sim {

SimHal::SimHal(SimWorld& world, const hal::Clock& clock, const SimNodesConfig& nodes,
               SimCameraDevice::SleepFn sleep_for)
    : world_(world),
      clock_(clock),
      network_(clock),
      nodes_(network_, world.config().vehicle, nodes),
      camera_(world.config().vehicle.camera, clock, std::move(sleep_for)) {}

void SimHal::advance(std::int64_t dt_ns) {
  world_.step(dt_ns, this);
  nodes_.poll(clock_.nowNs(), world_);
}

void SimHal::onFrame(const FrameEvent& f) {
  if (render_frames_) (void)camera_.deliver(f, world_);
}

}  // namespace ssl::sim
