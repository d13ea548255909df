// Record and replay: a simulated lock-step run recorded, replayed lock-step to the same outputs;
// damaged recordings (missing or truncated frame, bad manifest line, bad candump line).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "recording/recorder.hpp"
#include "recording/recording_manifest.hpp"
#include "recording/recording_taps.hpp"
#include "recording/replay_hal.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::recording {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kTickNs = 2'000'000;
constexpr double kSeconds = 4.0;  // 80 frames at the simulated camera's 20 fps

// What the service's camera handed out, frame by frame: to show the replayed frames are the
// recorded ones, bit for bit, in the same order and with the same stamps.
struct FrameSeen {
  std::uint32_t sequence = 0;
  std::int64_t t_capture_ns = 0;
  std::uint64_t pixels_hash = 0;
  bool operator==(const FrameSeen&) const = default;
};

class FrameLogCamera final : public hal::Camera {
 public:
  explicit FrameLogCamera(hal::Camera& inner) : inner_(inner) {}
  hal::IoResult acquire(std::int64_t timeout_ns, hal::CameraFrame& frame) override {
    const hal::IoResult r = inner_.acquire(timeout_ns, frame);
    if (r == hal::IoResult::kOk) {
      std::string bytes;
      for (int y = 0; y < frame.image.height; ++y) {
        bytes.append(reinterpret_cast<const char*>(frame.image.row(y)),
                     static_cast<std::size_t>(frame.image.width));
      }
      seen.push_back({frame.sequence, frame.t_capture_ns, fnv1a64(bytes)});
    }
    return r;
  }
  void release(const hal::CameraFrame& frame) override { inner_.release(frame); }
  [[nodiscard]] hal::CameraFormat format() const override { return inner_.format(); }
  [[nodiscard]] hal::CameraState state() const override { return inner_.state(); }
  [[nodiscard]] hal::CameraCounters counters() const override { return inner_.counters(); }
  std::vector<FrameSeen> seen;

 private:
  hal::Camera& inner_;
};

// One run's outputs.
struct Trace {
  std::vector<auv_homing::ControlRecord> records;
  std::vector<FrameSeen> frames;
  std::uint64_t frames_processed = 0, full_frames = 0, roi_frames = 0, frames_with_three = 0,
                detect_errors = 0, pose_errors = 0, commands_sent = 0;
};

std::string freshDir(const std::string& name) {
  const fs::path p = fs::path(SSL_BINARY_DIR) / "tests" / "record_replay" /
                     (name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

class RecordReplay : public ::testing::Test {
 protected:
  static constexpr const char* kVehicle = SSL_SOURCE_DIR "/sim/config/starbug.yaml";
  static constexpr const char* kWorld = SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml";

  void SetUp() override {
    auto cfg = sim_io::loadSimConfig(kVehicle, kWorld);
    ASSERT_TRUE(cfg) << cfg.error().message;
    sim_config_ = *cfg;
    ASSERT_TRUE(auv_homing::applySimVehicle(sim_config_, nodes_, params_));
    params_.can.node.node_id = 1;
    params_.controller.home.standoff_m = 2.0;
  }

  // The service's own copy of its outputs, the same way in both runs.
  static void collect(auv_homing::HomingService& s, const hal::Clock& clock,
                      const std::function<void(std::int64_t)>& advance, std::int64_t duration_ns,
                      Trace& out) {
    auv_homing::RunOptions ro;
    ro.control_rate_hz = 20.0;
    ro.duration_ns = duration_ns;
    ro.on_record = [&](const auv_homing::ControlRecord& r) { out.records.push_back(r); };
    std::atomic<bool> stop{false};
    (void)auv_homing::runLockstep(s, clock, advance, ro, stop, kTickNs);
    const auv_homing::ServiceStats& st = s.stats();
    out.frames_processed = st.frames;
    out.full_frames = st.full_frames;
    out.roi_frames = st.roi_frames;
    out.frames_with_three = st.frames_with_three;
    out.detect_errors = st.detect_errors;
    out.pose_errors = st.pose_errors;
    out.commands_sent = s.thrusters().counters().commands_sent;
  }

  // Runs the simulator lock-step for kSeconds with the recording taps in place.
  void record(const std::string& dir, FrameFormat format, Trace& out) {
    auto w = sim::SimWorld::create(sim_config_, 1);
    ASSERT_TRUE(w) << w.error().message;
    sim::SimWorld world = std::move(w).value();
    sim::SimTimeClock clock(world);
    sim::SimHal hal(world, clock, nodes_);
    RecorderOptions ro;
    ro.dir = dir;
    const hal::CameraFormat fmt = hal.camera().format();
    ro.header.width = fmt.width;
    ro.header.height = fmt.height;
    ro.header.frame_rate_hz = fmt.frame_rate_hz;
    ro.header.format = format;
    ro.header.start_ns = clock.nowNs();
    ro.header.tick_ns = kTickNs;
    ro.header.sim_vehicle_path = kVehicle;
    ro.header.sim_world_path = kWorld;
    ro.can_interface = "sim0";
    auto rec = Recorder::open(ro);
    ASSERT_TRUE(rec) << rec.error().message;
    Recorder& recorder = **rec;
    RecordingCamera rec_camera(hal.camera(), recorder);
    FrameLogCamera log_camera(rec_camera);
    RecordingCanBus rec_can(hal.canBus(), recorder, clock);
    auv_homing::ServiceIo io{&log_camera, &rec_can, &kill_, &leak_, nullptr};
    auto s = auv_homing::HomingService::create(params_, io, clock.nowNs());
    ASSERT_TRUE(s) << s.error().message;
    collect(
        **s, clock,
        [&](std::int64_t dt) {
          hal.advance(dt);
          recorder.drain();
        },
        static_cast<std::int64_t>(kSeconds * 1e9), out);
    ASSERT_TRUE(recorder.finish(clock.nowNs()));
    out.frames = log_camera.seen;
    const RecorderCounters c = recorder.counters();
    EXPECT_EQ(c.frames_written, out.frames.size()) << "every frame recorded";
    EXPECT_EQ(c.frames_dropped, 0U);
    EXPECT_EQ(c.can_dropped, 0U);
    EXPECT_EQ(c.write_errors, 0U);
  }

  // Replays DIR lock-step with the same parameters; problems go to `errors`.
  void replay(const std::string& dir, Trace& out, ReplayCounters& counters,
              ReplaySendCounters& sends, std::vector<std::string>& errors) {
    auto m = loadManifest(dir);
    ASSERT_TRUE(m) << m.error().message;
    ReplayHal::Options opt;
    opt.on_error = [&](const std::string& e) { errors.push_back(e); };
    auto r = ReplayHal::open(dir, std::move(m).value(), opt);
    ASSERT_TRUE(r) << r.error().message;
    ReplayHal& rh = **r;
    EXPECT_EQ(rh.manifest().header.tick_ns, kTickNs);
    FrameLogCamera log_camera(rh.camera());
    auv_homing::ServiceIo io{&log_camera, &rh.canBus(), &kill_, &leak_, nullptr};
    auto s = auv_homing::HomingService::create(params_, io, rh.clock().nowNs());
    ASSERT_TRUE(s) << s.error().message;
    collect(
        **s, rh.clock(), [&](std::int64_t dt) { rh.advance(dt); }, rh.endNs() - rh.startNs(), out);
    out.frames = log_camera.seen;
    counters = rh.counters();
    sends = rh.sendCounters();  // before the service's destructor sends its last zero
  }

  sim::SimConfig sim_config_;
  sim::SimNodesConfig nodes_;
  auv_homing::ServiceParams params_;
  hal::mock::MockGpioInput kill_{0, false};
  hal::mock::MockGpioInput leak_{0, false};
};

// The first field where two control records differ, or "" (exact comparison: see below).
std::string firstDifference(const auv_homing::ControlRecord& a,
                            const auv_homing::ControlRecord& b) {
  if (a.t_ns != b.t_ns) return "t_ns";
  if (a.out.state != b.out.state) return "state";
  if (a.out.thruster_count != b.out.thruster_count) return "thruster_count";
  for (int i = 0; i < a.out.thruster_count; ++i) {
    if (a.out.thrusters[i] != b.out.thrusters[i]) return "thruster " + std::to_string(i);
  }
  if (a.out.yaw_demand_rad != b.out.yaw_demand_rad) return "yaw_demand_rad";
  if (a.out.depth_demand_m != b.out.depth_demand_m) return "depth_demand_m";
  if (a.track_status != b.track_status) return "track_status";
  if (a.target_vehicle_m != b.target_vehicle_m) return "target_vehicle_m";
  if (a.range_m != b.range_m) return "range_m";
  if (a.confidence != b.confidence) return "confidence";
  if (a.landmarks != b.landmarks) return "landmarks";
  if (a.latency_ms != b.latency_ms) return "latency_ms";
  if (a.sensors.attitude.yaw_rad != b.sensors.attitude.yaw_rad) return "sensors.yaw_rad";
  if (a.sensors.depth_m != b.sensors.depth_m) return "sensors.depth_m";
  if (a.sensors.collision_adc != b.sensors.collision_adc) return "sensors.collision_adc";
  return "";
}

class RecordReplayFormats : public RecordReplay,
                            public ::testing::WithParamInterface<FrameFormat> {};

// The replay feeds the service the same bytes at the same (simulated) times in the same
// single-threaded order, so every output must be bit-identical: the comparison is exact.
// A tolerance would hide the faults this test is for (a frame or an IMU sample delivered a
// tick late changes the estimates only a little).
TEST_P(RecordReplayFormats, ReplaysToTheSameOutputs) {
  const std::string dir = freshDir(std::string("same-") + frameFormatName(GetParam()));
  Trace recorded;
  record(dir, GetParam(), recorded);
  ASSERT_FALSE(HasFatalFailure());
  Trace replayed;
  ReplayCounters counters;
  ReplaySendCounters sends;
  std::vector<std::string> errors;
  replay(dir, replayed, counters, sends, errors);
  ASSERT_FALSE(HasFatalFailure());
  for (const std::string& e : errors) ADD_FAILURE() << e;

  // The run saw the target: the comparison is not between two empty runs.
  EXPECT_GE(recorded.frames.size(), 75U);
  EXPECT_GT(recorded.frames_with_three, 10U);
  int tracking = 0;
  for (const auto& r : recorded.records) {
    tracking += r.track_status == tracking::TrackStatus::kTracking ? 1 : 0;
  }
  EXPECT_GT(tracking, 10);

  EXPECT_EQ(counters.frames_delivered, recorded.frames.size());
  EXPECT_EQ(counters.frames_unreadable, 0U);
  EXPECT_EQ(counters.manifest_errors, 0U);
  EXPECT_EQ(counters.can_bad_lines, 0U);
  EXPECT_GT(counters.can_delivered, 300U);  // 100 Hz AHRS alone: 400 in 4 s

  EXPECT_TRUE(replayed.frames == recorded.frames) << "frames differ (content, sequence or time)";
  ASSERT_EQ(replayed.records.size(), recorded.records.size());
  for (std::size_t i = 0; i < recorded.records.size(); ++i) {
    const std::string d = firstDifference(recorded.records[i], replayed.records[i]);
    ASSERT_EQ(d, "") << "control record " << i << " (t = " << recorded.records[i].t_ns
                     << " ns) differs in " << d;
  }
  EXPECT_EQ(replayed.frames_processed, recorded.frames_processed);
  EXPECT_EQ(replayed.full_frames, recorded.full_frames);
  EXPECT_EQ(replayed.roi_frames, recorded.roi_frames);
  EXPECT_EQ(replayed.frames_with_three, recorded.frames_with_three);
  EXPECT_EQ(replayed.pose_errors, recorded.pose_errors);
  EXPECT_EQ(replayed.commands_sent, recorded.commands_sent);
  // Every CAN frame the replayed service sent (RawCommands, heartbeats) is the recorded one,
  // at the recorded time.
  EXPECT_GT(sends.sent, 100U);
  EXPECT_EQ(sends.as_recorded, sends.sent);
  EXPECT_EQ(sends.differing, 0U);
  EXPECT_EQ(sends.unrecorded, 0U);
  EXPECT_EQ(counters.can_sends_recorded, sends.sent);
  std::printf(
      "%s: %zu frames, %zu control records, %llu CAN frames received and %llu sent: all "
      "identical\n",
      frameFormatName(GetParam()), recorded.frames.size(), recorded.records.size(),
      static_cast<unsigned long long>(counters.can_delivered),
      static_cast<unsigned long long>(sends.sent));
}

INSTANTIATE_TEST_SUITE_P(Formats, RecordReplayFormats,
                         ::testing::Values(FrameFormat::kPng, FrameFormat::kRaw),
                         [](const auto& p) { return std::string(frameFormatName(p.param)); });

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void writeLines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& l : lines) out << l << '\n';
}

bool anyContains(const std::vector<std::string>& errors, const std::string& a,
                 const std::string& b = "") {
  for (const std::string& e : errors) {
    if (e.find(a) != std::string::npos && e.find(b) != std::string::npos) return true;
  }
  return false;
}

// A damaged recording replays to the end: each fault reported with its file and line, the
// bad frame dropped and counted, the bad CAN line skipped and counted.
TEST_F(RecordReplay, DamagedRecordingIsReportedNotFatal) {
  const std::string dir = freshDir("damaged");
  Trace recorded;
  record(dir, FrameFormat::kPng, recorded);
  ASSERT_FALSE(HasFatalFailure());
  const std::string manifest_path = dir + "/" + kManifestFile;
  std::vector<std::string> manifest = readLines(manifest_path);
  // Frame lines of the manifest (1-based line numbers for the messages).
  std::vector<std::size_t> frame_lines;
  for (std::size_t i = 0; i < manifest.size(); ++i) {
    if (manifest[i].rfind("frame ", 0) == 0) frame_lines.push_back(i);
  }
  ASSERT_GT(frame_lines.size(), 40U);
  // 1. Frame 10's file truncated to half.
  const std::string f10 = dir + "/frames/00000010.png";
  fs::resize_file(f10, fs::file_size(f10) / 2);
  // 2. Frame 20's file missing.
  fs::remove(dir + "/frames/00000020.png");
  // 3. Frame 30's manifest line corrupt.
  const std::size_t bad_manifest_line = frame_lines[30] + 1;
  manifest[frame_lines[30]] = "frame 30 30 notatime frames/00000030.png";
  writeLines(manifest_path, manifest);
  // 4. A bad candump line in the middle of the CAN log.
  std::vector<std::string> can = readLines(dir + "/" + kCanLogFile);
  ASSERT_GT(can.size(), 100U);
  can.insert(can.begin() + 50, "(0000000001.000000) sim0 12345#XYZ R");
  writeLines(dir + "/" + kCanLogFile, can);

  Trace replayed;
  ReplayCounters counters;
  ReplaySendCounters sends;
  std::vector<std::string> errors;
  replay(dir, replayed, counters, sends, errors);
  ASSERT_FALSE(HasFatalFailure());
  for (const std::string& e : errors) std::printf("reported: %s\n", e.c_str());

  EXPECT_TRUE(anyContains(errors, "frames/00000010.png", "manifest.txt:"));
  EXPECT_TRUE(anyContains(errors, "frames/00000020.png", "manifest.txt:"));
  EXPECT_TRUE(anyContains(errors, "manifest.txt:" + std::to_string(bad_manifest_line) + ": frame"));
  EXPECT_TRUE(anyContains(errors, "can.log:51:"));
  EXPECT_EQ(errors.size(), 4U);
  EXPECT_EQ(counters.frames_unreadable, 2U);
  EXPECT_EQ(counters.manifest_errors, 1U);
  EXPECT_EQ(counters.can_bad_lines, 1U);
  EXPECT_EQ(counters.frames_delivered, recorded.frames.size() - 3);
  // The service ran to the recording's end on the frames it got.
  EXPECT_EQ(replayed.frames.size(), recorded.frames.size() - 3);
  EXPECT_EQ(replayed.records.size(), recorded.records.size());
  EXPECT_EQ(replayed.frames_processed, recorded.frames_processed - 3);
  EXPECT_EQ(counters.can_delivered + counters.can_sends_recorded, can.size() - 1);
}

TEST_F(RecordReplay, UnusableRecordingsAreRefusedWithTheFileAndLine) {
  const std::string dir = freshDir("refused");
  fs::create_directories(dir);
  auto m = loadManifest(dir);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find(dir + "/manifest.txt: cannot open"), std::string::npos)
      << m.error().message;
  writeLines(dir + "/manifest.txt", {"ssl-homing-recording 1", "camera 640 x 20"});
  m = loadManifest(dir);
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("manifest.txt:2: camera"), std::string::npos)
      << m.error().message;
  // A good manifest without its CAN log.
  writeLines(dir + "/manifest.txt",
             {"ssl-homing-recording 1", "camera 640 480 20", "frames png", "start_ns 0"});
  m = loadManifest(dir);
  ASSERT_TRUE(m) << m.error().message;
  auto r = ReplayHal::open(dir, std::move(m).value(), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("can.log: cannot open"), std::string::npos) << r.error().message;
}

// Recording every third frame: the rate limit keeps 1 in 3, the sequence numbers show the
// gaps, and the replay serves exactly those.
TEST_F(RecordReplay, RecordEveryNthFrame) {
  const std::string dir = freshDir("every3");
  auto w = sim::SimWorld::create(sim_config_, 1);
  ASSERT_TRUE(w);
  sim::SimWorld world = std::move(w).value();
  sim::SimTimeClock clock(world);
  sim::SimHal hal(world, clock, nodes_);
  RecorderOptions ro;
  ro.dir = dir;
  ro.header.width = hal.camera().format().width;
  ro.header.height = hal.camera().format().height;
  ro.header.format = FrameFormat::kRaw;
  ro.record_every = 3;
  auto rec = Recorder::open(ro);
  ASSERT_TRUE(rec) << rec.error().message;
  RecordingCamera camera(hal.camera(), **rec);
  std::uint64_t acquired = 0;
  for (int tick = 0; tick < 1000; ++tick) {  // 2 s: 40 frames
    hal.advance(kTickNs);
    hal::CameraFrame f;
    while (camera.acquire(0, f) == hal::IoResult::kOk) {
      ++acquired;
      camera.release(f);
    }
    (*rec)->drain();
  }
  ASSERT_TRUE((*rec)->finish(clock.nowNs()));
  const RecorderCounters c = (*rec)->counters();
  EXPECT_EQ(c.frames_offered, acquired);
  EXPECT_EQ(c.frames_written, (acquired + 2) / 3);
  EXPECT_EQ(c.frames_skipped, acquired - c.frames_written);
  auto m = loadManifest(dir);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->frames.size(), c.frames_written);
  for (std::size_t i = 1; i < m->frames.size(); ++i) {
    EXPECT_EQ(m->frames[i].sequence - m->frames[i - 1].sequence, 3U);
  }
  ASSERT_TRUE(m->end);
  EXPECT_EQ(m->end->skipped, c.frames_skipped);
}

}  // namespace
}  // namespace ssl::recording
