// The four ways a run goes: lock-step, or the service's threads with the replay's, the world's or
// no feeder.
#include "run_mode.hpp"

#include <chrono>
#include <thread>

#include "sim_io/real_time_pacer.hpp"

namespace ssl::auv_homing {

auv_homing::RunSummary runMode(auv_homing::HomingService& homing, HalBundle& bundle, bool lockstep,
                               const auv_homing::RunOptions& options, const std::atomic<bool>& stop,
                               recording::Recorder* recorder) {
  const hal::Clock& clock = *bundle.clock;
  if (recorder != nullptr && !lockstep) recorder->start();
  if (lockstep) {
    // Lock-step: the recorder writes between ticks, in this thread (nothing is dropped).
    return auv_homing::runLockstep(
        homing, clock,
        [&](std::int64_t dt) {
          if (bundle.replay != nullptr) {
            bundle.replay->advance(dt);
          } else {
            bundle.sim->advance(dt);
          }
          if (recorder != nullptr) recorder->drain();
        },
        options, stop, bundle.lockstep_tick_ns);
  }
  auv_homing::RunSummary summary;
  if (bundle.replay != nullptr) {
    // The feeder hands frames and CAN lines over as the paced clock reaches them.
    bundle.paced_clock->start();
    std::atomic<bool> feed_stop{false};
    std::thread feeder([&] {
      while (!feed_stop.load(std::memory_order_relaxed)) {
        bundle.replay->deliverUntil(clock.nowNs());
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    summary = auv_homing::runThreads(homing, clock, options, stop);
    feed_stop.store(true);
    feeder.join();
  } else if (bundle.sim != nullptr) {
    // The world runs in its own thread, paced to the wall clock, in 2 ms slices.
    std::atomic<bool> sim_stop{false};
    std::thread sim_thread([&] {
      sim_io::RealTimePacer pacer;
      pacer.start(bundle.sim->world().timeNs());
      while (!sim_stop.load(std::memory_order_relaxed)) {
        bundle.sim->advance(2'000'000);
        (void)pacer.waitUntil(bundle.sim->world().timeNs());
      }
    });
    summary = auv_homing::runThreads(homing, clock, options, stop);
    sim_stop.store(true);
    sim_thread.join();
  } else {
    summary = auv_homing::runThreads(homing, clock, options, stop);
  }
  return summary;
}

}  // namespace ssl::auv_homing
