// HomingService: the vision, tracker, controller and CAN steps, and the handoffs between them.
#include "homing_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <span>

#include "base/image_digest.hpp"
#include "control/euler_attitude.hpp"
#include "geometry/landmark_pose.hpp"
#include "status_light.hpp"
#include "tracking/face_normal.hpp"
#include "tracking/vehicle_motion.hpp"

namespace ssl::auv_homing {
namespace {

// Processing time on this machine, for the statistics only (never for control decisions:
// those take the HAL clock's time as an argument).
std::int64_t cpuNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// CPU time of the calling thread (a vDSO read, no system call on Linux): what the frame cost
// this thread, without the time it waited for a core (which cpuNowNs() includes).
std::int64_t threadCpuNs() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

Result<std::unique_ptr<HomingService>> HomingService::create(const ServiceParams& params,
                                                             const ServiceIo& io,
                                                             std::int64_t now_ns) {
  if (!params.camera.model) return Error{"service: no camera model"};
  if (io.camera == nullptr || io.can == nullptr) return Error{"service: camera and CAN bus needed"};
  if (params.vision.full_frame_every < 1) {
    return Error{"vision.full_frame_every: must be >= 1, got " +
                 std::to_string(params.vision.full_frame_every)};
  }
  if (params.vision.roi_size_px < 16) {
    return Error{"vision.roi_size_px: must be >= 16, got " +
                 std::to_string(params.vision.roi_size_px)};
  }
  if (params.vision.helper_threads < 0 || params.vision.helper_threads > HelperPool::kMaxHelpers) {
    return Error{"vision.helper_threads: must be in [0, " +
                 std::to_string(HelperPool::kMaxHelpers) + "], got " +
                 std::to_string(params.vision.helper_threads)};
  }
  if (Status s = hal::Thrusters::validate(params.can.thrusters); !s) return s.error();
  if (Status s = hal::DepthSensor::validate(params.can.depth); !s) return s.error();
  if (Status s = hal::CollisionSensor::validate(params.can.collision); !s) return s.error();
  if (static_cast<int>(params.can.thrusters.count) != params.controller.allocation.thruster_count) {
    return Error{"can.thrusters.count (" + std::to_string(params.can.thrusters.count) +
                 ") must equal controller.allocation.thruster_count (" +
                 std::to_string(params.controller.allocation.thruster_count) + ")"};
  }
  std::unique_ptr<HomingService> s(new HomingService(params, io));
  const hal::CameraFormat fmt = io.camera->format();
  const geometry::CameraIntrinsics& in = params.camera.model->intrinsics();
  if (fmt.width != in.width || fmt.height != in.height) {
    return Error{"camera: the camera delivers " + std::to_string(fmt.width) + "x" +
                 std::to_string(fmt.height) + " but the calibration is for " +
                 std::to_string(in.width) + "x" + std::to_string(in.height)};
  }
  Result<detect::Detector> det =
      detect::Detector::create(params.detector, params.target, in.width, in.height);
  if (!det) return det.error().withContext("detector");
  s->detector_.emplace(std::move(det).value());
  if (params.vision.helper_threads > 0) s->detector_->setParallel(&s->helpers_);
  Result<tracking::ParticleFilter> pf = tracking::ParticleFilter::create(
      params.tracker, *params.camera.model, params.target, params.camera.T_vehicle_cam);
  if (!pf) return pf.error().withContext("tracker");
  s->filter_.emplace(std::move(pf).value());
  // The saved live tuning over the configuration's values (both checked: the tuning against
  // the ranges the configuration allows, when it was read).
  control::ControllerConfig tuned = params.controller;
  config::applyTuning(params.tuning, tuned);
  Result<control::HomingController> ctl = control::HomingController::create(tuned);
  if (!ctl) return ctl.error().withContext("controller");
  s->controller_.emplace(std::move(ctl).value());
  s->node_ = std::make_unique<hal::dronecan::DroneCanNode>(*io.can, params.can.node);
  if (!s->node_->valid()) {
    return Error{"can.node_id: must be 1..125, got " + std::to_string(params.can.node.node_id)};
  }
  s->thrusters_ = std::make_unique<hal::Thrusters>(*s->node_, params.can.thrusters);
  s->imu_ = std::make_unique<hal::Imu>(*s->node_, params.can.imu);
  s->depth_ = std::make_unique<hal::DepthSensor>(*s->node_, params.can.depth);
  s->collision_ = std::make_unique<hal::CollisionSensor>(*s->node_, params.can.collision);
  if (io.kill_switch != nullptr) {
    s->kill_ = std::make_unique<hal::KillSwitch>(*io.kill_switch, params.kill_switch, now_ns);
  }
  if (io.leak != nullptr) s->leak_ = std::make_unique<hal::LeakSensor>(*io.leak, now_ns);
  if (io.lights != nullptr) (void)io.lights->set(true);
  if (io.status_led != nullptr) {
    s->status_led_ = std::make_unique<hal::Lights>(*io.status_led, params.status_led);
  }
  s->services_ = std::make_unique<NodeServices>(*s->node_, params.controller, params.tuning,
                                                params.identity, !params.can.params_file.empty(),
                                                s->tuning_changes_, s->param_save_);
  if (!s->services_->serveAll()) return Error{"can: the DroneCAN node refused a service"};
  s->node_->setMode(hal::dronecan::msg::NodeMode::kOperational);
  return s;
}

HomingService::HomingService(const ServiceParams& params, const ServiceIo& io)
    : params_(params),
      io_(io),
      roi_schedule_{params.vision.full_frame_every, params.vision.roi_size_px,
                    params.vision.roi_radius_scale, params.vision.min_confidence_for_roi},
      identification_(params.identification) {}

HomingService::~HomingService() {
  // The thrusters' destructor sends a last zero through the node: it must go first.
  thrusters_.reset();
}

bool HomingService::visionStep(std::int64_t timeout_ns, std::int64_t /*now_ns*/) {
  // Whether a frame came or not: the thread is alive (a silent camera is the failsafe's).
  heartbeats_.beat(ServiceThread::kVision);
  hal::CameraFrame frame;
  const hal::IoResult got = io_.camera->acquire(timeout_ns, frame);
  if (got != hal::IoResult::kOk) {
    if (got == hal::IoResult::kError) ++stats_.camera_errors;
    return false;
  }
  const std::int64_t t0 = cpuNowNs();
  const std::int64_t cpu0 = threadCpuNs();
  if (have_sequence_ && frame.sequence > last_sequence_ + 1) {
    stats_.frames_missed += frame.sequence - last_sequence_ - 1;
  }
  last_sequence_ = frame.sequence;
  have_sequence_ = true;
  if (params_.vision.drop_repeated_frames) {
    const std::uint64_t digest = imageDigest(frame.image);
    const bool repeated = have_digest_ && digest == last_digest_;
    last_digest_ = digest;
    have_digest_ = true;
    if (repeated) {
      ++stats_.frozen_frames;
      io_.camera->release(frame);
      return true;
    }
  }
  (void)estimate_for_vision_.update();
  const TrackerOutput& hint = estimate_for_vision_.read();
  const tracking::FrameSchedule schedule = tracking::scheduleFrame(
      frame_count_, hint.estimate, roi_schedule_, frame.image.width, frame.image.height);
  const bool full = schedule.full_frame;
  ++frame_count_;
  Observation& o = obs_scratch_;
  o.landmarks.clear();
  o.pose = geometry::PoseEstimate{};
  const Status det = detector_->detect(frame.image, schedule.activeRois(), o.landmarks);
  o.t_capture_ns = frame.t_capture_ns;
  o.sequence = frame.sequence;
  o.full_frame = full;
  io_.camera->release(frame);
  if (!det) {
    // A frame the detector refuses is dropped and counted; the tracker hears nothing of it
    // (so, over time, it declares the target lost).
    ++stats_.detect_errors;
    return true;
  }
  if (!geometry::estimatePose(*params_.camera.model, params_.target, o.landmarks, o.pose)) {
    ++stats_.pose_errors;
    o.pose = geometry::PoseEstimate{};
  }
  ++stats_.frames;
  if (full) {
    ++stats_.full_frames;
  } else {
    ++stats_.roi_frames;
  }
  if (o.pose.landmark_case == 3) ++stats_.frames_with_three;
  const std::int64_t t1 = cpuNowNs();
  o.t_done_ns = t1;
  (full ? stats_.vision_full_ns : stats_.vision_roi_ns).record(t1 - t0);
  (full ? stats_.vision_cpu_full_ns : stats_.vision_cpu_roi_ns).record(threadCpuNs() - cpu0);
  if (observations_.tryPush(o)) {
    heartbeats_.observationPushed();
  } else {
    ++stats_.observations_dropped;
  }
  tracker_wake_.notify();
  return true;
}

bool HomingService::trackerStep() {
  heartbeats_.beat(ServiceThread::kTracker);
  bool did = false;
  AttitudeSample a;
  while (attitudes_.tryPop(&a)) {
    attitude_history_.push(a);
    did = true;
  }
  for (Observation* o = observations_.front(); o != nullptr; o = observations_.front()) {
    did = true;
    const std::int64_t t0 = cpuNowNs();
    const std::int64_t cpu0 = threadCpuNs();
    const std::int64_t t = o->t_capture_ns;
    if (have_update_ && t >= last_update_ns_) {
      const tracking::MotionDelta motion = tracking::motionBetween(
          attitude_history_, last_update_ns_, t, params_.motion_speed_sigma_m_s);
      if (!filter_->predict(motion)) ++stats_.tracker_errors;
    }
    if (!filter_->update(t, o->landmarks, o->pose)) ++stats_.tracker_errors;
    last_update_ns_ = std::max(last_update_ns_, t);
    have_update_ = true;
    TrackerOutput& out = tracker_scratch_;
    filter_->estimate(out.estimate);
    out.frame_t_ns = t;
    out.full_frame = o->full_frame;
    out.sequence = o->sequence;
    observations_.popFront();
    heartbeats_.observationConsumed();
    (void)estimate_for_control_.write(out);
    (void)estimate_for_vision_.write(out);
    estimate_seq_.fetch_add(1, std::memory_order_release);
    control_wake_.notify();
    stats_.tracker_ns.record(cpuNowNs() - t0);
    stats_.tracker_cpu_ns.record(threadCpuNs() - cpu0);
  }
  return did;
}

bool HomingService::estimatePending() const {
  return estimate_seq_.load(std::memory_order_acquire) != last_estimate_generation_;
}

void HomingService::controlStep(std::int64_t now_ns, std::uint64_t deadline_misses) {
  heartbeats_.beat(ServiceThread::kControl);
  last_estimate_generation_ = estimate_seq_.load(std::memory_order_acquire);
  (void)sensors_for_control_.update();
  const SensorSnapshot& s = sensors_for_control_.read();
  const rt::TripleBuffer<TrackerOutput>::Update eu = estimate_for_control_.update();
  const TrackerOutput& e = estimate_for_control_.read();
  control::ControllerInputs in;
  in.now_ns = now_ns;
  const bool tracked = e.estimate.status == tracking::TrackStatus::kTracking;
  std::array<control::PatternPrediction, 3> predicted;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const tracking::RoiHint& h = e.estimate.roi[i];
    predicted[i] = {h.role == PatternRole::kSmall, h.in_image, h.radius_px};
  }
  const bool tracking = identification_.admit(tracked, e.estimate.num_supported, predicted);
  if (tracked && !tracking) ++stats_.unidentified_steps;  // withheld as not identified
  in.target.status = tracking ? control::TrackStatus::kTracking : control::TrackStatus::kNone;
  in.target.p_vehicle_target_m = e.estimate.t_vehicle_target_m;
  in.target.confidence = e.estimate.confidence;
  // The face's normal, for the controller's approach on the target's axis (it gates on the
  // sigma itself: one or two patterns leave the tilt to the particles' spread).
  const tracking::FaceNormal face = tracking::faceNormalOf(e.estimate);
  in.target.n_vehicle_face = face.n_vehicle;
  in.target.normal_sigma_rad = face.sigma_rad;
  // The estimate is as fresh as its last support: frames in which no landmark supports the
  // track only carry it forward (IMU rotation, no translation: the vehicle's motion is not
  // measured), so a target the camera has stopped seeing (too close when docking) reads as
  // stale after target.max_age_s instead of steering the vehicle on a frozen position while
  // the confidence decays over loss_timeout_s (measured in scenario D: 1.5 s of steering on
  // the coasting estimate, the nose 0.1 m off the centre at contact).
  in.target.t_ns =
      e.frame_t_ns - static_cast<std::int64_t>(std::llround(e.estimate.time_since_support_s * 1e9));
  in.attitude = s.attitude;
  in.depth_m = s.depth_m;
  in.depth_t_ns = s.depth_t_ns;
  in.collision_adc = s.collision_adc;
  in.camera_t_ns = eu.generation == 0 ? control::kNeverNs : e.frame_t_ns;
  in.kill_switch = s.kill_switch;
  in.kill_switch_t_ns = s.kill_switch_t_ns;
  in.leak = s.leak;
  in.leak_t_ns = s.leak_t_ns;
  in.can_bus_off = s.can_bus_off;
  in.esc_t_ns = s.esc_t_ns;
  // Live tuning accepted on the CAN thread (param.GetSet), from this step on.
  TuningChange change;
  while (tuning_changes_.tryPop(&change)) controller_->setTunable(change.param, change.value);
  const control::ControllerOutput out = controller_->step(in);
  ++stats_.control_steps;
  if (out.state != state_.load(std::memory_order_relaxed)) {
    ++stats_.state_changes;
    failsafe_cause_.store(out.failsafe.cause, std::memory_order_relaxed);
    state_.store(out.state, std::memory_order_release);
  }
  ThrusterDemand& d = demand_.writeBuffer();
  d.count = out.thruster_count;
  for (int i = 0; i < kMaxThrusters; ++i) {
    d.command[static_cast<std::size_t>(i)] =
        i < out.thruster_count ? static_cast<float>(out.thrusters[i]) : 0.0F;
  }
  d.kill = out.failsafe.action == control::FailsafeAction::kKill;
  d.frame_t_ns = eu.is_new ? e.frame_t_ns : 0;
  d.full_frame = e.full_frame;
  (void)demand_.publish();
  can_wake_.notify();

  ControlRecord& r = record_scratch_;
  r.t_ns = now_ns;
  r.out = out;
  r.sensors = s;
  r.track_status = e.estimate.status;
  r.target_vehicle_m = e.estimate.t_vehicle_target_m;
  r.face_normal_vehicle = in.target.n_vehicle_face;
  r.face_normal_sigma_rad = in.target.normal_sigma_rad;
  r.range_m = e.estimate.range_m;
  r.confidence = e.estimate.confidence;
  r.landmarks = e.estimate.num_supported;
  r.latency_ms = last_latency_ms_.load(std::memory_order_relaxed);
  r.deadline_misses = deadline_misses;
  r.full_frame = e.full_frame;
  if (!records_.tryPush(r)) ++stats_.records_dropped;
}

void HomingService::canStep(std::int64_t now_ns) {
  heartbeats_.beat(ServiceThread::kCan);
  services_->setArmed(thrusters_->armed());
  (void)node_->poll(now_ns);
  services_->step(now_ns);
  logStateChange(now_ns);
  hal::ImuSample is;
  while (imu_->pop(is)) {
    if (!is.has_attitude) continue;
    const auto& q = is.q_ned_body_xyzw;
    const Eigen::Quaterniond qwb(q[3], q[0], q[1], q[2]);
    AttitudeSample as;
    as.t_ns = is.t_ns;
    as.q_world_body = qwb;
    as.rate_body_rad_s =
        Eigen::Vector3d(is.angular_rate_body_rad_s[0], is.angular_rate_body_rad_s[1],
                        is.angular_rate_body_rad_s[2]);
    sensors_.attitude = control::attitudeOf(qwb, as.rate_body_rad_s, is.t_ns);
    sensors_.q_world_body = qwb;
    if (!attitudes_.tryPush(as)) ++stats_.attitude_dropped;
  }
  if (depth_->hasSample()) {
    sensors_.depth_m = depth_->latest().depth_m;
    sensors_.depth_t_ns = depth_->latest().t_ns;
  }
  if (collision_->lastNs() > 0) {
    sensors_.collision_adc = static_cast<int>(
        std::lround(double{collision_->voltage()} * params_.can.collision_counts_per_volt));
    sensors_.collision_t_ns = collision_->lastNs();
  }
  if (kill_) {
    kill_->poll(now_ns);
    sensors_.kill_switch = kill_->killed();
    sensors_.kill_switch_t_ns = now_ns;
    // The kill switch stops the thrusters from this thread, in this period: waiting for the
    // controller's next step (20 Hz) and its kill demand made the edge-to-zero-command time
    // 20 ms of debounce plus up to a control period (70 ms measured in the VM, issue 18).
    if (sensors_.kill_switch && thrusters_->armed()) thrusters_->disarm(now_ns);
  }
  if (leak_) {
    leak_->poll(now_ns);
    sensors_.leak = leak_->alarm();
    sensors_.leak_t_ns = now_ns;
  }
  sensors_.can_bus_off = io_.can->state() == hal::CanBusState::kBusOff;
  std::int64_t oldest_esc_ns = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < params_.can.thrusters.count; ++i) {
    const hal::Thrusters::EscTelemetry& esc = thrusters_->esc(i);
    if (!esc.seen) {
      oldest_esc_ns = control::kNeverNs;  // an ESC never heard from counts from start-up
      break;
    }
    oldest_esc_ns = std::min(oldest_esc_ns, esc.t_ns);
  }
  sensors_.esc_t_ns = oldest_esc_ns;
  (void)sensors_for_control_.write(sensors_);

  if (demand_.update().is_new) {
    const ThrusterDemand& d = demand_.read();
    // A demand the controller made before it saw the kill switch must not re-arm them.
    if (d.kill || sensors_.kill_switch) {
      if (thrusters_->armed()) thrusters_->disarm(now_ns);
    } else {
      if (!thrusters_->armed()) thrusters_->arm();
      thrusters_->setCommand(
          std::span<const float>(d.command.data(), static_cast<std::size_t>(d.count)), now_ns);
      if (d.frame_t_ns > pending_latency_.frame_t_ns) {
        pending_latency_ = d;
        latency_pending_ = true;
      }
    }
  }
  const std::uint64_t before = thrusters_->counters().commands_sent;
  thrusters_->poll(now_ns);
  if (latency_pending_ && thrusters_->armed() && thrusters_->counters().commands_sent > before) {
    const std::int64_t latency = now_ns - pending_latency_.frame_t_ns;
    (pending_latency_.full_frame ? stats_.latency_full_ns : stats_.latency_roi_ns).record(latency);
    last_latency_ms_.store(1e-6 * static_cast<double>(latency), std::memory_order_relaxed);
    latency_pending_ = false;
  }
  if (status_led_) {
    // The CAN thread owns the vehicle's lines; the state is the control thread's atomic.
    const hal::LightMode want = statusLightMode(state_.load(std::memory_order_relaxed));
    if (want != status_led_->mode()) status_led_->setMode(want, now_ns);
    status_led_->poll(now_ns);
  }
}

void HomingService::stopThrusters(std::int64_t now_ns) {
  (void)thrusters_->stop(now_ns);
  // Off as the service stops: a dark LED is a vehicle that is not homing.
  if (status_led_) status_led_->setMode(hal::LightMode::kOff, now_ns);
}

bool HomingService::popRecord(ControlRecord& out) { return records_.tryPop(&out); }

void HomingService::slowStep() {
  if (!param_save_.pending()) return;
  const std::string& path = params_.can.params_file;
  bool ok = false;
  if (param_save_.op() == ParamSaveChannel::Op::kSave) {
    ok = static_cast<bool>(
        config::writeFileAtomically(path, config::formatTuningFile(param_save_.values())));
  } else {
    std::error_code ec;
    std::filesystem::remove(path, ec);  // absent already is erased
    ok = !ec;
  }
  param_save_.complete(ok);
}

void HomingService::logStateChange(std::int64_t now_ns) {
  const control::HomingState state = state_.load(std::memory_order_acquire);
  if (state == logged_state_) return;
  char text[hal::dronecan::msg::LogMessage::kMaxText + 1];
  const bool safe = state == control::HomingState::kSafe;
  if (safe) {
    (void)std::snprintf(text, sizeof text, "state %s -> SAFE (%s)",
                        control::stateName(logged_state_),
                        control::reasonName(failsafe_cause_.load(std::memory_order_relaxed)));
  } else {
    (void)std::snprintf(text, sizeof text, "state %s -> %s", control::stateName(logged_state_),
                        control::stateName(state));
  }
  services_->log(safe ? hal::dronecan::msg::LogMessage::Level::kError
                      : hal::dronecan::msg::LogMessage::Level::kInfo,
                 text, now_ns);
  logged_state_ = state;
}

}  // namespace ssl::auv_homing
