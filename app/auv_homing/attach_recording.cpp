// --record: the recorder's header and options, and its taps put between the service and the HAL.
#include "attach_recording.hpp"

#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>

namespace ssl::auv_homing {

Result<std::unique_ptr<RecordingTaps>> attachRecording(const Options& o, const Startup& s,
                                                       HalBundle& bundle) {
  const config::ServiceConfig& cfg = s.config;
  recording::RecorderOptions ropt;
  ropt.dir = o.record_dir;
  ropt.record_every = o.record_every;
  recording::RecordingHeader& h = ropt.header;
  const hal::CameraFormat fmt = bundle.io.camera->format();
  h.width = fmt.width;
  h.height = fmt.height;
  h.frame_rate_hz = fmt.frame_rate_hz;
  h.format = o.record_format;
  h.start_ns = bundle.clock->nowNs();
  h.tick_ns = s.lockstep ? bundle.lockstep_tick_ns : 0;
  std::error_code ec;
  h.config_path = std::filesystem::absolute(cfg.path, ec).string();
  if (const Result<std::uint64_t> hash = recording::hashFile(cfg.path); hash) {
    h.config_hash = *hash;
  }
  if (s.sim) {
    h.sim_vehicle_path = std::filesystem::absolute(cfg.sim.vehicle_path, ec).string();
    h.sim_world_path = std::filesystem::absolute(cfg.sim.world_path, ec).string();
  }
  ropt.can_interface = bundle.can_interface;
  ropt.config_file = cfg.path;
  auto r = recording::Recorder::open(
      ropt, [](const std::string& m) { std::cerr << "auv-homing: " << m << "\n"; });
  if (!r) return r.error().withContext("record");
  auto taps = std::make_unique<RecordingTaps>();
  taps->recorder = std::move(r).value();
  taps->camera.emplace(*bundle.io.camera, *taps->recorder);
  taps->can.emplace(*bundle.io.can, *taps->recorder, *bundle.clock);
  bundle.io.camera = &*taps->camera;
  bundle.io.can = &*taps->can;
  return taps;
}

}  // namespace ssl::auv_homing
