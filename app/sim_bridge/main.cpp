// sim-bridge: the simulated world on the vehicle's real interfaces (issue 18).
//
// auv-homing with hal: linux and its unmodified linux wiring reads its camera from a V4L2
// device, its sensors and ESCs from SocketCAN and its switches from libgpiod. This program
// is the world on the far side of those devices: it runs sim::SimHal (the same world, nodes
// and renderer as the in-process simulator) paced to the wall clock, writes each rendered
// frame into a v4l2loopback node, relays the simulated nodes' CAN frames to and from a
// SocketCAN interface (vcan0 in the test VM) and drives gpio-sim lines. It judges nothing:
// it writes the ground truth and an event log, and the test (tests/kernel) judges.
//
// Real-time factor: the service runs on its own clock (CLOCK_MONOTONIC), so the world must
// keep pace with it. --rtf below 1 slows the world for a machine that cannot render in time;
// the service then sees a slower vehicle (rates and accelerations per wall second, its PID
// terms and its current observer's model out by that factor): a test of the plumbing, not of
// the closed loop's tuning. The summary line says how often the world fell behind anyway.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bridge_options.hpp"
#include "bus_observer.hpp"
#include "control/angle.hpp"
#include "control/euler_attitude.hpp"
#include "drivers/socketcan_bus.hpp"
#include "drivers/sys_error.hpp"
#include "drivers/v4l2_output.hpp"
#include "hal/clock.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim/sim_world.hpp"
#include "sim_io/real_time_pacer.hpp"
#include "sim_io/sim_yaml.hpp"

namespace ssl::sim_bridge {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*sig*/) { g_stop.store(true); }

constexpr std::int64_t kSliceNs = 2'000'000;  // the world's step, and the relay's period
constexpr std::uint8_t kServiceNodeId = 1;    // the service's can.node_id (the configs' 1)

// Writes `text` to a sysfs attribute (gpio-sim's pull, read back by value).
bool writeSysfs(const std::string& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::close(fd);
  return n == static_cast<ssize_t>(text.size());
}

int readSysfsBit(const std::string& path) {
  char c = '?';
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  const ssize_t n = ::read(fd, &c, 1);
  ::close(fd);
  return n == 1 && (c == '0' || c == '1') ? c - '0' : -1;
}

class Bridge {
 public:
  explicit Bridge(const BridgeOptions& o) : o_(o), observer_(kServiceNodeId) {}

  int run() {
    if (const int rc = setUp(); rc != 0) return rc;
    sim_io::RealTimePacer pacer(o_.rtf);
    pacer.start(world_->timeNs());
    t0_wall_ns_ = clock_.nowNs();
    const auto end_ns = static_cast<std::int64_t>(o_.duration_s * 1e9);
    std::size_t next_event = 0;
    std::int64_t next_truth_ns = 0;
    std::uint64_t esc_timeouts = 0;
    logLine("start", "world " + o_.world + ", rtf " + std::to_string(o_.rtf));
    while (!g_stop.load(std::memory_order_relaxed) && world_->timeNs() < end_ns) {
      while (next_event < o_.events.size() &&
             o_.events[next_event].t_s * 1e9 <= static_cast<double>(world_->timeNs())) {
        apply(o_.events[next_event++]);
      }
      // Frames are rendered here, in the world's thread, while the world waits. A render
      // thread (tried) let the world run on during a render (150-500 ms under TCG), so each
      // frame showed the world that long ago beside current IMU data: the VM's stand-off run
      // failed 4 times in 4 that way, and passed 3 in 3 rendered here. A render here stalls
      // the world, its sensors and its frame alike; the pacer then catches up.
      const std::int64_t t_step = clock_.nowNs();
      sim_->advance(kSliceNs);
      writeFrames();
      step_max_ns_ = std::max(step_max_ns_, clock_.nowNs() - t_step);
      relay();
      if (!first_frame_logged_ && video_->counters().frames > 0) {
        // v4l2loopback offers its readers a format only once a frame was written: the
        // service can open the camera from here on (the VM test waits for this line).
        first_frame_logged_ = true;
        logLine("camera", "first_frame " + o_.video);
      }
      if (sim_->nodes().counters().esc_timeouts != esc_timeouts) {
        esc_timeouts = sim_->nodes().counters().esc_timeouts;
        const std::int64_t last = observer_.lastCommandNs();
        logLine("esc_timeout", "escs_timed_out " + std::to_string(esc_timeouts) +
                                   " after_last_command_ms " +
                                   (last < 0 ? std::string("-1") : ms(clock_.nowNs() - last)));
      }
      if (world_->timeNs() >= next_truth_ns) {
        writeTruth();
        next_truth_ns += static_cast<std::int64_t>(o_.truth_period_s * 1e9);
      }
      (void)pacer.waitUntil(world_->timeNs());
    }
    const sim_io::RealTimePacer::Stats& ps = pacer.stats();
    const drivers::V4l2OutputCounters& vc = video_->counters();
    logLine("summary",
            "sim_s " + std::to_string(1e-9 * static_cast<double>(world_->timeNs())) + " wall_s " +
                std::to_string(1e-9 * static_cast<double>(clock_.nowNs() - t0_wall_ns_)) +
                " frames " + std::to_string(vc.frames) + " frame_errors " +
                std::to_string(vc.write_errors) + " step_max_ms " + ms(step_max_ns_) + " can_out " +
                std::to_string(can_out_) + " can_out_refused " + std::to_string(can_out_refused_) +
                " can_in " + std::to_string(can_in_) + " raw_commands " +
                std::to_string(observer_.rawCommands()) + " late_waits " + std::to_string(ps.late) +
                " of " + std::to_string(ps.waits) + " re_anchored " +
                std::to_string(ps.re_anchored) + " max_lag_ms " + ms(ps.max_lag_ns) +
                " last_state " + observer_.state());
    // Both written as they went (the log flushed per line): nothing left to report at close.
    if (truth_ != nullptr) (void)std::fclose(truth_);
    if (log_ != nullptr && log_ != stdout) (void)std::fclose(log_);
    return 0;
  }

 private:
  static std::string ms(std::int64_t ns) {
    char b[32];
    (void)std::snprintf(b, sizeof b, "%.1f", 1e-6 * static_cast<double>(ns));
    return b;
  }

  int fail(const std::string& what) {
    std::cerr << "sim-bridge: " << what << "\n";
    return 1;
  }

  int setUp() {
    Result<sim::SimConfig> cfg = sim_io::loadSimConfig(o_.vehicle, o_.world);
    if (!cfg) return fail(cfg.error().message);
    sim::CameraParams& cam = cfg->vehicle.camera;
    if (o_.camera_scale != 1.0) {
      const double s = o_.camera_scale;
      cam.intrinsics.width = static_cast<int>(std::lround(cam.intrinsics.width * s));
      cam.intrinsics.height = static_cast<int>(std::lround(cam.intrinsics.height * s));
      cam.intrinsics.fx *= s;
      cam.intrinsics.fy *= s;
      // Pixel centres at integers: the image's centre (cx + 0.5) scales, not cx itself.
      cam.intrinsics.cx = (cam.intrinsics.cx + 0.5) * s - 0.5;
      cam.intrinsics.cy = (cam.intrinsics.cy + 0.5) * s - 0.5;
    }
    if (o_.fps) cam.fps = *o_.fps;
    if (o_.supersample) cam.supersample = *o_.supersample;
    if (const std::optional<std::string> bad = sim::validateSimConfig(*cfg)) {
      return fail(o_.world + ": " + *bad);
    }
    Result<sim::SimWorld> w = sim::SimWorld::create(*cfg, o_.seed);
    if (!w) return fail(w.error().message);
    nose_body_m_ = cfg->vehicle.vehicle.nose_m;
    world_ = std::make_unique<sim::SimWorld>(std::move(w).value());
    sim_ = std::make_unique<sim::SimHal>(*world_, clock_);

    auto video =
        drivers::V4l2Output::open({o_.video, cam.intrinsics.width, cam.intrinsics.height, cam.fps});
    if (!video) return fail(video.error().message);
    video_ = std::move(video).value();
    drivers::SocketCanConfig cc;
    cc.interface = o_.can;
    cc.bus_off_restart_ns = 0;
    cc.receive_buffer_bytes = 1 << 20;  // the relay must not lose the service's frames
    auto can = drivers::SocketCanBus::open(cc);
    if (!can) return fail(can.error().withContext("can " + o_.can).message);
    can_ = std::move(can).value();
    if (!o_.gpio_sim.empty()) {
      // Both inputs inactive (pulled low: the configs read them active high) before the
      // service starts reading them.
      for (const int line : {o_.kill_line, o_.leak_line}) {
        if (!setLine(line, false)) {
          return fail(o_.gpio_sim + ": cannot set line " + std::to_string(line) + ": " +
                      drivers::errnoText(errno));
        }
      }
    }
    if (!o_.truth.empty()) {
      truth_ = std::fopen(o_.truth.c_str(), "w");
      if (truth_ == nullptr) return fail(o_.truth + ": " + drivers::errnoText(errno));
      (void)std::fputs(
          "t_s,wall_s,state,x_m,y_m,z_m,heading_deg,range_m,bearing_deg,nose_to_target_m,"
          "compression_m,nose_speed_into_board_m_s,thrust_abs_sum,lights\n",
          truth_);
    }
    log_ = stdout;
    if (!o_.log.empty()) {
      log_ = std::fopen(o_.log.c_str(), "w");
      if (log_ == nullptr) return fail(o_.log + ": " + drivers::errnoText(errno));
    }
    (void)std::signal(SIGINT, onSignal);
    (void)std::signal(SIGTERM, onSignal);
    return 0;
  }

  bool setLine(int line, bool active) {
    return writeSysfs(o_.gpio_sim + "/sim_gpio" + std::to_string(line) + "/pull",
                      active ? "pull-up" : "pull-down");
  }

  // One line: simulated time, wall time since the start, what, details.
  void logLine(std::string_view what, const std::string& details) {
    (void)std::fprintf(log_, "%.3f %.3f %.*s %s\n", 1e-9 * static_cast<double>(world_->timeNs()),
                       1e-9 * static_cast<double>(clock_.nowNs() - t0_wall_ns_),
                       static_cast<int>(what.size()), what.data(), details.c_str());
    (void)std::fflush(log_);
  }

  void apply(const Event& e) {
    bool ok = true;
    sim::SimNodeFaults f = sim_->nodes().faults();
    switch (e.action) {
      case Action::kKill:
        ok = setLine(o_.kill_line, true);
        break;
      case Action::kUnkill:
        ok = setLine(o_.kill_line, false);
        break;
      case Action::kLeak:
        ok = setLine(o_.leak_line, true);
        break;
      case Action::kDry:
        ok = setLine(o_.leak_line, false);
        break;
      case Action::kCameraStop:
        camera_on_ = false;
        break;
      case Action::kCameraStart:
        camera_on_ = true;
        break;
      case Action::kNodesSilent:
      case Action::kNodesResume: {
        const bool silent = e.action == Action::kNodesSilent;
        f.imu_silent = f.depth_silent = f.collision_silent = f.escs_silent = silent;
        sim_->nodes().setFaults(f);
        break;
      }
    }
    // The reaction is timed from here: the first all-zero RawCommand the service sends after.
    const std::int64_t now = clock_.nowNs();
    observer_.watchZeroFrom(now);
    fault_ns_ = now;
    zero_reported_ = false;
    logLine("fault", std::string(actionName(e.action)) +
                         (ok ? "" : " FAILED: " + drivers::errnoText(errno)));
  }

  // The simulated nodes' frames out to the bus, the service's frames in to the nodes (the
  // next advance() pumps them) and to the observer.
  void relay() {
    hal::CanFrame f;
    while (sim_->canBus().receive(f) == hal::IoResult::kOk) {
      if (can_->send(f) == hal::IoResult::kOk) {
        ++can_out_;
      } else {
        ++can_out_refused_;
      }
    }
    while (can_->receive(f) == hal::IoResult::kOk) {
      ++can_in_;
      if (observer_.push(f)) {
        logLine("state", observer_.lastChange().text + " after_fault_ms " +
                             (fault_ns_ < 0 ? std::string("-1")
                                            : ms(observer_.lastChange().t_ns - fault_ns_)));
      }
      (void)sim_->canBus().send(f);
    }
    if (!zero_reported_ && observer_.firstZeroNs() >= 0) {
      zero_reported_ = true;
      logLine("zero_command", "after_fault_ms " + ms(observer_.firstZeroNs() - fault_ns_));
    }
  }

  void writeFrames() {
    hal::CameraFrame frame;
    while (sim_->camera().acquire(0, frame) == hal::IoResult::kOk) {
      if (camera_on_) {
        if (Status s = video_->write(frame.image); !s && video_->counters().write_errors == 1) {
          logLine("video_error", s.error().message);
        }
      }
      sim_->camera().release(frame);
    }
  }

  void writeTruth() {
    if (truth_ == nullptr) return;
    const sim::Truth t = world_->truth();
    const Eigen::Quaterniond& q = t.vehicle.q_world_body;
    const Eigen::Vector3d& p = t.vehicle.p_world_m;
    const Eigen::Vector3d d = t.target.T_world_target.translation() - p;
    // The controller's own ZYX yaw and wrap: the truth reads in the service's convention.
    const double heading = control::attitudeOf(q, Eigen::Vector3d::Zero(), 0).yaw_rad;
    const double bearing = control::wrapPi(std::atan2(d.y(), d.x()) - heading);
    // The nose's speed along the board's normal (into it), as the scenario tests measure it.
    const Eigen::Vector3d& nose_body = nose_body_m_;
    const Eigen::Vector3d nose_v_world =
        q * (t.vehicle.v_body_m_s + t.vehicle.w_body_rad_s.cross(nose_body));
    const double into_board = nose_v_world.dot(t.target.T_world_target.linear().col(2));
    double thrust = 0.0;
    for (const double c : sim_->nodes().escCommands()) thrust += std::abs(c);
    const int lights =
        o_.gpio_sim.empty()
            ? -1
            : readSysfsBit(o_.gpio_sim + "/sim_gpio" + std::to_string(o_.lights_line) + "/value");
    (void)std::fprintf(
        truth_, "%.3f,%.3f,%s,%.4f,%.4f,%.4f,%.2f,%.4f,%.2f,%.4f,%.4f,%.4f,%.4f,%d\n",
        1e-9 * static_cast<double>(t.t_ns),
        1e-9 * static_cast<double>(clock_.nowNs() - t0_wall_ns_), observer_.state().c_str(), p.x(),
        p.y(), p.z(), heading * 180.0 / M_PI, t.target.present ? std::hypot(d.x(), d.y()) : -1.0,
        bearing * 180.0 / M_PI, t.target.present ? t.nose_to_target_m : -1.0,
        t.contact.compression_m, into_board, thrust, lights);
  }

  const BridgeOptions& o_;
  hal::SteadyClock clock_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<sim::SimHal> sim_;
  std::unique_ptr<drivers::V4l2Output> video_;
  std::unique_ptr<drivers::SocketCanBus> can_;
  BusObserver observer_;
  std::FILE* truth_ = nullptr;
  std::FILE* log_ = nullptr;
  bool camera_on_ = true;
  bool first_frame_logged_ = false;
  std::int64_t step_max_ns_ = 0;  // the longest advance() with its frame written
  Eigen::Vector3d nose_body_m_ = Eigen::Vector3d::Zero();
  std::int64_t t0_wall_ns_ = 0;
  std::int64_t fault_ns_ = -1;
  bool zero_reported_ = true;
  std::uint64_t can_out_ = 0;
  std::uint64_t can_out_refused_ = 0;
  std::uint64_t can_in_ = 0;
};

}  // namespace
}  // namespace ssl::sim_bridge

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  const ssl::sim_bridge::ParseOutcome p = ssl::sim_bridge::parseBridgeOptions(args);
  if (p.help) {
    std::cout << p.message;
    return 0;
  }
  if (!p.options) {
    std::cerr << "sim-bridge: " << p.message << "\n" << ssl::sim_bridge::bridgeUsage();
    return 2;
  }
  ssl::sim_bridge::Bridge bridge(*p.options);
  return bridge.run();
}
