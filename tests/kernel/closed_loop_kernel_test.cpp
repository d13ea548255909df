// The production binary in the loop (issue 18): auv-homing with hal: linux, unmodified, against
// sim-bridge on the VM's v4l2loopback, vcan0 and gpio-sim. Each test is one run of both
// programs; the bridge's ground truth and event log are what is judged.
//
// The VM's camera is half the vehicle's (320x240, focal length 250 px) at 5 fps with no
// supersampling, and the detector runs int16: under qemu's TCG (no KVM here) one emulated
// 640x480 frame cost 220 ms of int16 detection and 800 ms of float, so the full-size camera
// could not keep the world at real time (the real-time factor stays 1: see sim-bridge's
// main.cpp for what a slower world would distort).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "notify_socket.hpp"
#include "vm_env.hpp"

extern char** environ;

namespace ssl::kernel_test {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kFocalPx = 250.0;
constexpr double kFps = 5.0;

struct TruthRow {
  double t_s = 0.0;
  std::string state;
  double z_m = 0.0;
  double range_m = 0.0;
  double bearing_deg = 0.0;
  double nose_m = 0.0;
  double compression_m = 0.0;
  double into_board_m_s = 0.0;
  double thrust = 0.0;
};

struct LogLine {
  double t_s = 0.0;
  std::string what;
  std::string rest;
};

struct LoopRun {
  std::vector<TruthRow> truth;
  std::vector<std::pair<double, std::string>> notifications;  // (s since the service's start)
  std::vector<LogLine> log;
  std::string service_output;
  int service_status = -1;

  [[nodiscard]] std::vector<const LogLine*> lines(const std::string& what) const {
    std::vector<const LogLine*> out;
    for (const LogLine& l : log) {
      if (l.what == what) out.push_back(&l);
    }
    return out;
  }
  // The number after `key` in a log line's details ("after_fault_ms 12.3"), NaN if absent.
  static double field(const LogLine& l, const std::string& key) {
    std::istringstream in(l.rest);
    std::string w;
    while (in >> w) {
      if (w == key && in >> w) return std::strtod(w.c_str(), nullptr);
    }
    return std::nan("");
  }
  [[nodiscard]] std::string describe() const {
    std::string s = "bridge log:\n";
    for (const LogLine& l : log) {
      s += "  " + std::to_string(l.t_s) + " " + l.what + " " + l.rest + "\n";
    }
    return s + "service:\n" + service_output;
  }
};

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

// The VM camera's calibration, ROS camera_info.
std::string cameraInfo() {
  const double cx = kWidth / 2.0 - 0.5;
  const double cy = kHeight / 2.0 - 0.5;
  char b[1024];
  (void)std::snprintf(
      b, sizeof b,
      "image_width: %d\nimage_height: %d\ncamera_name: vm-half\n"
      "camera_matrix: {rows: 3, cols: 3, data: [%.1f, 0.0, %.1f, 0.0, %.1f, %.1f, 0.0, 0.0, 1.0]}\n"
      "distortion_model: plumb_bob\n"
      "distortion_coefficients: {rows: 1, cols: 5, data: [0.0, 0.0, 0.0, 0.0, 0.0]}\n"
      "rectification_matrix: {rows: 3, cols: 3, data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, "
      "1.0]}\n"
      "projection_matrix: {rows: 3, cols: 4, data: [%.1f, 0.0, %.1f, 0.0, 0.0, %.1f, %.1f, 0.0, "
      "0.0, 0.0, 1.0, 0.0]}\n",
      kWidth, kHeight, kFocalPx, cx, kFocalPx, cy, kFocalPx, cx, kFocalPx, cy);
  return b;
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& output,
            const std::vector<std::string>& extra_env = {}) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) env.push_back(*e);
  for (const std::string& e : extra_env) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Waits for `pid` at most timeout_s; SIGKILL after that. Returns the wait status.
int waitFor(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return status;
}

// systemd's side of sd_notify, for the guest has no systemd: a datagram socket the service
// is pointed at (NOTIFY_SOCKET), read in a thread that stamps each message on arrival.
class NotifyListener {
 public:
  // Binds the socket and sets NOTIFY_SOCKET for the programs spawned while it lives.
  NotifyListener() : t0_(std::chrono::steady_clock::now()) {
    EXPECT_TRUE(socket_.bound());
    reader_ = std::thread([this] {
      while (!stop_.load()) {
        const std::optional<std::string> m = socket_.receive(std::chrono::milliseconds(100));
        if (!m) continue;
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        messages_.emplace_back(t, *m);
      }
    });
  }
  ~NotifyListener() { (void)stop(); }
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;
  // (seconds since the listener opened, the message), after stop().
  std::vector<std::pair<double, std::string>> stop() {
    stop_.store(true);
    if (reader_.joinable()) reader_.join();
    return messages_;
  }

 private:
  test::NotifySocket socket_;
  std::chrono::steady_clock::time_point t0_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  std::vector<std::pair<double, std::string>> messages_;
};

struct RunSpec {
  std::string world;  // relative to the source tree
  double standoff_m = 2.0;
  double duration_s = 30.0;
  std::vector<std::string> events;     // "T:ACTION"
  double sigkill_service_at_s = -1.0;  // wall seconds after the start
  std::string record_dir;              // the service's --record (raw frames); "": none
  bool notify = false;                 // point the service's sd_notify at a listener
};

class ClosedLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/ssl-closed-loop.XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    umask(022);
  }
  void TearDown() override {
    if (HasFailure()) {
      // The guest's /tmp goes with the VM: keep what failed in the build tree (shared).
      const std::string keep = std::string(SSL_CLOSED_LOOP_RECORD_DIR) + "-failed/" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name();
      (void)shell("mkdir -p '" + keep + "' && cp -r '" + dir_ + "/.' '" + keep + "/'");
      std::printf("kept in %s\n", keep.c_str());
    }
    (void)shell("rm -rf '" + dir_ + "'");
  }

  LoopRun run(const RunSpec& spec) {
    LoopRun r;
    const std::string src = SSL_SOURCE_DIR;
    EXPECT_TRUE(writeFile(dir_ + "/camera.yaml", cameraInfo()));
    std::string cfg = readAll(src + "/tests/kernel/closed_loop/auv-homing-vm.yaml.in");
    EXPECT_FALSE(cfg.empty());
    const std::string loopback = vmEnv("SSL_VM_LOOPBACK");
    const std::string video = loopback.substr(loopback.find(',') + 1);  // the second node
    cfg = replaceAll(cfg, "@VIDEO@", video);
    cfg = replaceAll(cfg, "@WIDTH@", std::to_string(kWidth));
    cfg = replaceAll(cfg, "@HEIGHT@", std::to_string(kHeight));
    cfg = replaceAll(cfg, "@FPS@", std::to_string(static_cast<int>(kFps)));
    cfg = replaceAll(cfg, "@CAN@", vmEnv("SSL_VM_CAN"));
    cfg = replaceAll(cfg, "@GPIOCHIP@", vmEnv("SSL_VM_GPIOCHIP"));
    cfg = replaceAll(cfg, "@STANDOFF@", std::to_string(spec.standoff_m));
    EXPECT_TRUE(writeFile(dir_ + "/auv-homing.yaml", cfg));

    std::vector<std::string> bridge = {SSL_SIM_BRIDGE,
                                       "--world",
                                       src + "/" + spec.world,
                                       "--vehicle",
                                       src + "/sim/config/starbug.yaml",
                                       "--video",
                                       video,
                                       "--can",
                                       vmEnv("SSL_VM_CAN"),
                                       "--camera-scale",
                                       "0.5",
                                       "--fps",
                                       std::to_string(kFps),
                                       "--supersample",
                                       "1",
                                       "--gpio-sim",
                                       vmEnv("SSL_VM_GPIO_SIM_SYSFS"),
                                       "--duration",
                                       std::to_string(spec.duration_s),
                                       "--truth",
                                       dir_ + "/truth.csv",
                                       "--log",
                                       dir_ + "/bridge.log"};
    for (const std::string& e : spec.events) {
      bridge.push_back("--event");
      bridge.push_back(e);
    }
    const pid_t b = spawn(bridge, dir_ + "/bridge.out");
    EXPECT_GT(b, 0);
    // The bridge writes a frame first: v4l2loopback offers a reader no format until a writer
    // has written one (and forgets it when the writer closes). The service started before
    // that refuses to start ("refuses GREY at 320x240 (it offers )"), as it would on a vehicle
    // whose camera is not streaming yet, where systemd starts it again.
    const auto open_by = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (readAll(dir_ + "/bridge.log").find(" first_frame ") == std::string::npos &&
           std::chrono::steady_clock::now() < open_by) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::vector<std::string> service = {SSL_AUV_HOMING, "--config", dir_ + "/auv-homing.yaml"};
    if (!spec.record_dir.empty()) {
      // Raw frames: PNG's compression would take the emulated CPU the loop needs.
      (void)shell("rm -rf '" + spec.record_dir + "'");
      service.insert(service.end(), {"--record", spec.record_dir, "--record-format", "raw"});
    }
    std::optional<NotifyListener> notify;
    std::vector<std::string> env;
    if (spec.notify) {
      notify.emplace();
      // WatchdogSec=2: keep-alives every 0.5 s (a quarter), as the unit's would come.
      env = {"WATCHDOG_USEC=2000000"};  // NOTIFY_SOCKET: the listener set it
    }
    const pid_t s = spawn(service, dir_ + "/service.out", env);
    EXPECT_GT(s, 0);
    if (spec.sigkill_service_at_s > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(spec.sigkill_service_at_s));
      kill(s, SIGKILL);
    }
    (void)waitFor(b, spec.duration_s * 3.0 + 30.0);  // judged on its files, not its status
    kill(s, SIGTERM);
    r.service_status = waitFor(s, 10.0);
    if (notify) r.notifications = notify->stop();
    r.service_output = readAll(dir_ + "/service.out") + readAll(dir_ + "/bridge.out");
    parseLog(readAll(dir_ + "/bridge.log"), r);
    parseTruth(dir_ + "/truth.csv", r);
    return r;
  }

  static void parseLog(const std::string& text, LoopRun& r) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      LogLine l;
      double wall_s = 0.0;  // the bridge's wall clock: not judged
      ls >> l.t_s >> wall_s >> l.what;
      std::getline(ls, l.rest);
      if (!l.what.empty()) r.log.push_back(l);
    }
  }

  static void parseTruth(const std::string& path, LoopRun& r) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) f.push_back(cell);
      if (f.size() < 14) continue;
      TruthRow t;
      t.t_s = std::stod(f[0]);
      t.state = f[2];
      t.z_m = std::stod(f[5]);
      t.range_m = std::stod(f[7]);
      t.bearing_deg = std::stod(f[8]);
      t.nose_m = std::stod(f[9]);
      t.compression_m = std::stod(f[10]);
      t.into_board_m_s = std::stod(f[11]);
      t.thrust = std::stod(f[12]);
      r.truth.push_back(t);
    }
  }

  // The run's summary line from the bridge, for the test log.
  static void report(const LoopRun& r) {
    for (const LogLine* l : r.lines("summary")) std::printf("bridge: %s\n", l->rest.c_str());
  }

  std::string dir_;
};

std::optional<double> firstTimeIn(const LoopRun& r, const std::string& state, double from_s = 0.0) {
  for (const TruthRow& t : r.truth) {
    if (t.t_s >= from_s && t.state == state) return t.t_s;
  }
  return std::nullopt;
}

// The stand-off of a short experiment A: search, align, home, hold 2 m.
TEST_F(ClosedLoop, StandOffHeldThroughTheRealInterfaces) {
  // Recorded for the host's replay (kernel.closed_loop_replay): into the build tree, which
  // the VM shares writable at the same path.
  const std::string rec = SSL_CLOSED_LOOP_RECORD_DIR;
  const LoopRun r =
      run({"tests/kernel/closed_loop/a_standoff_vm.yaml", 2.0, 50.0, {}, -1.0, rec, true});
  report(r);
  // What the replay needs besides the recording (its copy of the configuration names the
  // calibration beside it) and what it is compared with: the service's state-change lines.
  EXPECT_EQ(shell("cp '" + dir_ + "/camera.yaml' '" + rec + "/camera.yaml'"), 0);
  EXPECT_TRUE(writeFile(rec + "/vm-service.out", readAll(dir_ + "/service.out")));
  ASSERT_FALSE(r.truth.empty()) << r.describe();
  const std::optional<double> home = firstTimeIn(r, "HOME");
  ASSERT_TRUE(home.has_value()) << r.describe();
  std::printf("first HOME at %.1f s\n", *home);
  // The last 15 s (first HOME came at 23-27 s): in HOME, 2 m +- 0.25 m, facing the target
  // within 10 degrees.
  int held = 0;
  int in_home = 0;
  double worst = 0.0;
  for (const TruthRow& t : r.truth) {
    if (t.t_s < 35.0) continue;
    ++held;
    in_home += t.state == "HOME" ? 1 : 0;
    worst = std::max(worst, std::abs(t.range_m - 2.0));
    EXPECT_LT(std::abs(t.bearing_deg), 10.0) << "at " << t.t_s << " s";
  }
  std::printf("last 15 s: %d of %d samples in HOME, worst stand-off error %.3f m\n", in_home, held,
              worst);
  EXPECT_GT(held, 250);
  EXPECT_EQ(in_home, held) << r.describe();
  EXPECT_LT(worst, 0.25) << r.describe();
  EXPECT_TRUE(r.lines("fault").empty());

  // sd_notify with the real drivers: READY=1 once (every thread has run), then WATCHDOG=1
  // every 0.5 s while they all advance. The guest has no systemd, so this is the protocol
  // against the test's own socket; the restart on a stall is systemd's and is not tested
  // here (tests/integration/watchdog_threads_test.cpp stalls each thread on the host).
  int ready = 0;
  double ready_s = -1.0;
  std::vector<double> keepalives;
  for (const auto& [t, m] : r.notifications) {
    if (m.find("READY=1") != std::string::npos) {
      ++ready;
      ready_s = t;
    }
    if (m.find("WATCHDOG=1") != std::string::npos) keepalives.push_back(t);
  }
  EXPECT_EQ(ready, 1);
  ASSERT_GE(keepalives.size(), 2U);
  double worst_gap = 0.0;
  for (std::size_t i = 1; i < keepalives.size(); ++i) {
    worst_gap = std::max(worst_gap, keepalives[i] - keepalives[i - 1]);
  }
  std::printf(
      "READY=1 %.2f s after the listener opened; %zu keep-alives, first %.2f s, worst gap %.2f s\n",
      ready_s, keepalives.size(), keepalives.front(), worst_gap);
  EXPECT_GE(keepalives.front(), ready_s) << "a keep-alive before READY";
  EXPECT_LT(worst_gap, 1.0) << "systemd (WatchdogSec=2) would have been two keep-alives short";
  EXPECT_GT(keepalives.size(), 75U);  // ~50 s at one per 0.5 s
}

// Scenario C: the dock, judged on the bridge's ground truth: DOCKED, the bumper's first touch
// within 0.1 m of the target's centre. The scenario tests on the host also require the touch
// at no more than 0.3 m/s and the contact held for 10 s with the nose within 0.1 m; in this
// VM, over 7 runs, the touch came at 0.25-0.33 m/s (over 0.3 in 2) and the hold was met in 2
// (the vehicle rebounded or the nose slid off), with frame-to-command latencies of 64-164 ms
// p50 and 214-483 ms p99 under TCG against 7/17 ms natively. So those two are measured and
// printed here, not asserted (docs/measurements.md, "The production binary in the loop").
TEST_F(ClosedLoop, ScenarioCReachesTheDockThroughTheRealInterfaces) {
  const LoopRun r = run({"sim/scenarios/c_dock.yaml", 0.0, 30.0, {}, -1.0, "", false});
  report(r);
  ASSERT_FALSE(r.truth.empty()) << r.describe();
  const std::optional<double> docked = firstTimeIn(r, "DOCKED");
  ASSERT_TRUE(docked.has_value()) << r.describe();
  std::optional<std::size_t> touch;
  for (std::size_t i = 0; i < r.truth.size(); ++i) {
    if (r.truth[i].compression_m > 0.0) {
      touch = i;
      break;
    }
  }
  ASSERT_TRUE(touch.has_value()) << "DOCKED without the bumper touching: " << r.describe();
  const double touch_s = r.truth[*touch].t_s;
  double contact_speed = 0.0;
  int samples = 0;
  int docked_in_contact = 0;
  double worst_nose = 0.0;
  for (const TruthRow& t : r.truth) {
    if (t.t_s >= touch_s - 0.5 && t.t_s <= touch_s) {
      contact_speed = std::max(contact_speed, t.into_board_m_s);
    }
    if (t.t_s < *docked || t.t_s > *docked + 10.0) continue;
    ++samples;
    docked_in_contact += t.state == "DOCKED" && t.compression_m > 0.0 ? 1 : 0;
    worst_nose = std::max(worst_nose, t.nose_m);
  }
  std::printf(
      "touch at %.1f s, nose %.3f m off centre, %.3f m/s (not asserted); DOCKED at %.1f s; over "
      "the next 10 s (not asserted): %d of %d samples docked in contact, worst nose offset %.3f "
      "m\n",
      touch_s, r.truth[*touch].nose_m, contact_speed, *docked, docked_in_contact, samples,
      worst_nose);
  EXPECT_LE(r.truth[*touch].nose_m, 0.1) << r.describe();
  EXPECT_NEAR(*docked, touch_s, 1.0) << "DOCKED long after the touch";
}

// The faults start while the vehicle holds its stand-off (HOME from about 10 s).
constexpr double kFaultAt = 14.0;

bool homeBefore(const LoopRun& r, double t_s) {
  const std::optional<double> home = firstTimeIn(r, "HOME");
  return home && *home < t_s;
}

// The first state change the bridge heard at or after the fault whose text holds `what`
// ("-> SAFE (leak)"), and the time from the fault to it (its after_fault_ms, kernel stamps).
struct Heard {
  std::string text;
  double after_fault_ms = 0.0;
};
std::optional<Heard> heardAfterFault(const LoopRun& r, const std::string& what) {
  for (const LogLine* l : r.lines("state")) {
    if (l->t_s >= kFaultAt && l->rest.find(what) != std::string::npos) {
      return Heard{l->rest, LoopRun::field(*l, "after_fault_ms")};
    }
  }
  return std::nullopt;
}

// A fault run: the stand-off in scenario C's world, HOME from about 10 s, the fault at 14 s.
RunSpec faultRun(double duration_s, std::vector<std::string> events) {
  return {"sim/scenarios/c_dock.yaml", 2.0, duration_s, std::move(events), -1.0, "", false};
}

// Kill switch edge on gpio-sim -> a zero RawCommand on vcan0 within 50 ms, and SAFE.
TEST_F(ClosedLoop, KillSwitchZeroesTheThrustersWithin50ms) {
  const LoopRun r = run(faultRun(20.0, {std::to_string(kFaultAt) + ":kill"}));
  report(r);
  ASSERT_TRUE(homeBefore(r, kFaultAt)) << r.describe();
  const auto zero = r.lines("zero_command");
  ASSERT_EQ(zero.size(), 1U) << r.describe();
  const double ms = LoopRun::field(*zero[0], "after_fault_ms");
  std::printf("kill switch -> zero RawCommand: %.1f ms\n", ms);
  EXPECT_LT(ms, 50.0);
  // It was thrusting before, and is not after.
  double before = 0.0;
  double after = 0.0;
  for (const TruthRow& t : r.truth) {
    if (t.t_s > kFaultAt - 2.0 && t.t_s < kFaultAt) before = std::max(before, t.thrust);
    if (t.t_s > kFaultAt + 0.2) after = std::max(after, t.thrust);
  }
  EXPECT_GT(before, 0.0);
  EXPECT_EQ(after, 0.0);
  const std::optional<Heard> safe = heardAfterFault(r, "-> SAFE (kill_switch)");
  ASSERT_TRUE(safe.has_value()) << r.describe();
  std::printf("SAFE heard %.1f ms after the edge\n", safe->after_fault_ms);
}

// Leak line -> SAFE and surfacing.
TEST_F(ClosedLoop, LeakSurfaces) {
  const LoopRun r = run(faultRun(22.0, {std::to_string(kFaultAt) + ":leak"}));
  report(r);
  ASSERT_TRUE(homeBefore(r, kFaultAt)) << r.describe();
  const std::optional<Heard> safe = heardAfterFault(r, "-> SAFE (leak)");
  ASSERT_TRUE(safe.has_value()) << r.describe();
  std::printf("SAFE (leak) heard %.1f ms after the edge\n", safe->after_fault_ms);
  double z_at_fault = 0.0;
  double z_end = 0.0;
  for (const TruthRow& t : r.truth) {
    if (t.t_s <= kFaultAt) z_at_fault = t.z_m;
    z_end = t.z_m;
  }
  std::printf("depth %.2f m at the leak, %.2f m 8 s later\n", z_at_fault, z_end);
  EXPECT_LT(z_end, z_at_fault - 0.3) << "not surfacing";
}

// The camera's frames stop -> SAFE within the camera timeout; they return -> it recovers.
TEST_F(ClosedLoop, CameraLossIsSafeAndRecovers) {
  const LoopRun r = run(faultRun(30.0, {std::to_string(kFaultAt) + ":camera_stop",
                                        std::to_string(kFaultAt + 6.0) + ":camera_start"}));
  report(r);
  ASSERT_TRUE(homeBefore(r, kFaultAt)) << r.describe();
  // From the frames' stop to the service's LogMessage, both on the guest's monotonic clock.
  const std::optional<Heard> safe = heardAfterFault(r, "-> SAFE (camera");
  ASSERT_TRUE(safe.has_value()) << r.describe();
  std::printf("camera stopped -> SAFE after %.2f s\n", 1e-3 * safe->after_fault_ms);
  EXPECT_LT(safe->after_fault_ms, 1000.0 + 500.0);  // camera_timeout_s, plus a frame or two
  const std::optional<double> home_again = firstTimeIn(r, "HOME", kFaultAt + 6.0);
  ASSERT_TRUE(home_again.has_value()) << r.describe();
  std::printf("frames back -> HOME again after %.1f s\n", *home_again - (kFaultAt + 6.0));
}

// Every simulated node goes silent (sensors, heartbeats, ESCs) -> SAFE, zero commands.
TEST_F(ClosedLoop, SilentBusIsSafe) {
  const LoopRun r = run(faultRun(20.0, {std::to_string(kFaultAt) + ":nodes_silent"}));
  report(r);
  ASSERT_TRUE(homeBefore(r, kFaultAt)) << r.describe();
  const std::optional<Heard> safe = heardAfterFault(r, "-> SAFE");
  ASSERT_TRUE(safe.has_value()) << r.describe();
  std::printf("nodes silent -> %s after %.1f ms\n", safe->text.c_str(), safe->after_fault_ms);
  EXPECT_LT(safe->after_fault_ms, 1000.0);  // failsafe.imu_timeout_s 0.5 s, plus margin
  const auto zero = r.lines("zero_command");
  ASSERT_FALSE(zero.empty()) << r.describe();
  std::printf("nodes silent -> zero RawCommand after %.1f ms\n",
              LoopRun::field(*zero[0], "after_fault_ms"));
}

// The service killed with SIGKILL -> the ESCs' own command timeout zeroes the thrust.
TEST_F(ClosedLoop, SigkilledServiceLeavesTheEscsToTimeOut) {
  const LoopRun r = run({"sim/scenarios/c_dock.yaml", 2.0, 20.0, {}, kFaultAt, "", false});
  report(r);
  ASSERT_TRUE(homeBefore(r, kFaultAt - 1.0)) << r.describe();
  EXPECT_TRUE(WIFSIGNALED(r.service_status) && WTERMSIG(r.service_status) == SIGKILL);
  const auto timeouts = r.lines("esc_timeout");
  ASSERT_FALSE(timeouts.empty()) << r.describe();
  const double ms = LoopRun::field(*timeouts[0], "after_last_command_ms");
  std::printf("service killed -> ESCs stopped %.1f ms after its last RawCommand\n", ms);
  // sim/hal SimNodesConfig::esc_command_timeout_ns, 500 ms, as the bridge sees it: at its
  // next step, and a step that renders a frame took up to 502 ms under TCG (its step_max_ms;
  // CI's run read 707 ms here with that step). So the bound is the timeout plus the bridge's
  // own longest step in this run, plus 50 ms.
  const auto summary = r.lines("summary");
  ASSERT_EQ(summary.size(), 1U) << r.describe();
  const double step_max_ms = LoopRun::field(*summary[0], "step_max_ms");
  ASSERT_TRUE(std::isfinite(step_max_ms)) << summary[0]->rest;
  EXPECT_GE(ms, 450.0);
  EXPECT_LT(ms, 500.0 + step_max_ms + 50.0);
  double after = 1.0;
  for (const TruthRow& t : r.truth) {
    if (t.t_s > timeouts[0]->t_s + 0.1) after = std::max(after == 1.0 ? 0.0 : after, t.thrust);
  }
  EXPECT_EQ(after, 0.0);
}

}  // namespace
}  // namespace ssl::kernel_test
