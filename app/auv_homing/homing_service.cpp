// HomingService: the vision, tracker, controller and CAN steps, and the handoffs between them.
#include "homing_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <span>

#include "base/image_digest.hpp"
#include "geometry/landmark_pose.hpp"

namespace ssl::service {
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

control::Attitude attitudeOf(const hal::ImuSample& s, const Eigen::Quaterniond& q) {
  control::Attitude a;
  // ZYX Euler angles of body -> NED.
  a.yaw_rad = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                         1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  a.pitch_rad = std::asin(std::clamp(2.0 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
  a.roll_rad = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()),
                          1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  // Body rates as Euler rates: exact enough for the small roll and pitch of a hovering
  // vehicle with its centre of buoyancy above its centre of gravity.
  a.roll_rate_rad_s = s.angular_rate_body_rad_s[0];
  a.pitch_rate_rad_s = s.angular_rate_body_rad_s[1];
  a.yaw_rate_rad_s = s.angular_rate_body_rad_s[2];
  a.t_ns = s.t_ns;
  return a;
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
  Result<Detector> det = Detector::create(params.detector, params.target, in.width, in.height);
  if (!det) return det.error().withContext("detector");
  s->detector_.emplace(std::move(det).value());
  if (params.vision.helper_threads > 0) s->detector_->setParallel(&s->helpers_);
  Result<tracking::ParticleFilter> pf = tracking::ParticleFilter::create(
      params.tracker, *params.camera.model, params.target, params.camera.T_vehicle_cam);
  if (!pf) return pf.error().withContext("tracker");
  s->filter_.emplace(std::move(pf).value());
  Result<control::HomingController> ctl = control::HomingController::create(params.controller);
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
  s->node_->setMode(hal::dronecan::msg::NodeMode::kOperational);
  return s;
}

HomingService::HomingService(const ServiceParams& params, const ServiceIo& io)
    : params_(params), io_(io) {}

HomingService::~HomingService() {
  // The thrusters' destructor sends a last zero through the node: it must go first.
  thrusters_.reset();
}

int HomingService::scheduleRois(const TrackerOutput& hint, int width, int height) {
  int n = 0;
  for (const tracking::RoiHint& h : hint.estimate.roi) {
    if (!h.in_image) continue;
    const double side = std::max(static_cast<double>(params_.vision.roi_size_px),
                                 params_.vision.roi_radius_scale * h.radius_px + 4.0 * h.sigma_px);
    const int half = static_cast<int>(std::ceil(0.5 * side));
    const int cx = static_cast<int>(std::lround(h.centre_px.x()));
    const int cy = static_cast<int>(std::lround(h.centre_px.y()));
    const int x0 = std::clamp(cx - half, 0, width);
    const int y0 = std::clamp(cy - half, 0, height);
    const int x1 = std::clamp(cx + half, 0, width);
    const int y1 = std::clamp(cy + half, 0, height);
    if (x1 - x0 < 8 || y1 - y0 < 8) continue;
    rois_[static_cast<std::size_t>(n++)] = Rect{x0, y0, x1 - x0, y1 - y0};
  }
  return n;
}

bool HomingService::visionStep(std::int64_t timeout_ns, std::int64_t /*now_ns*/) {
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
  const tracking::TrackEstimate& e = hint.estimate;
  bool full = frame_count_ % static_cast<std::uint64_t>(params_.vision.full_frame_every) == 0 ||
              e.status != tracking::TrackStatus::kTracking ||
              e.confidence < params_.vision.min_confidence_for_roi;
  int n = full ? 0 : scheduleRois(hint, frame.image.width, frame.image.height);
  if (n == 0) full = true;
  ++frame_count_;
  Observation& o = obs_scratch_;
  o.landmarks.clear();
  o.pose = geometry::PoseEstimate{};
  const Status det =
      detector_->detect(frame.image, std::span<const Rect>(rois_.data(), n), o.landmarks);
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
  if (!observations_.tryPush(o)) ++stats_.observations_dropped;
  tracker_wake_.notify();
  return true;
}

const AttitudeSample* HomingService::attitudeAt(std::int64_t t_ns) const {
  const AttitudeSample* best = nullptr;
  std::int64_t best_dt = 0;
  for (std::size_t i = 0; i < attitude_count_; ++i) {
    const AttitudeSample& a = attitude_history_[i];
    const std::int64_t dt = a.t_ns > t_ns ? a.t_ns - t_ns : t_ns - a.t_ns;
    if (best == nullptr || dt < best_dt) {
      best = &a;
      best_dt = dt;
    }
  }
  return best;
}

bool HomingService::gyroRotationBetween(std::int64_t t0_ns, std::int64_t t1_ns,
                                        Eigen::Quaterniond& q_prev_curr) const {
  // The samples in time order: the oldest is attitude_count_ behind the head.
  const std::size_t size = attitude_history_.size();
  const std::size_t first = (attitude_head_ + size - attitude_count_) % size;
  if (attitude_count_ == 0 || attitude_history_[first].t_ns > t0_ns) return false;
  q_prev_curr = Eigen::Quaterniond::Identity();
  for (std::size_t n = 0; n < attitude_count_; ++n) {
    const AttitudeSample& a = attitude_history_[(first + n) % size];
    const bool last = n + 1 == attitude_count_;
    const AttitudeSample* next = last ? nullptr : &attitude_history_[(first + n + 1) % size];
    // [a.t_ns, next's) at the mean of the two rates (trapezoid); after the newest sample,
    // its rate held.
    const std::int64_t end_ns = last ? t1_ns : next->t_ns;
    const std::int64_t from = std::max(a.t_ns, t0_ns);
    const std::int64_t to = std::min(end_ns, t1_ns);
    if (to <= from) continue;
    const Eigen::Vector3d w =
        last ? a.rate_body_rad_s
             : Eigen::Vector3d(0.5 * (a.rate_body_rad_s + next->rate_body_rad_s));
    const Eigen::Vector3d angle = w * (1e-9 * static_cast<double>(to - from));
    const double theta = angle.norm();
    if (theta > 0.0) {
      q_prev_curr = q_prev_curr * Eigen::Quaterniond(Eigen::AngleAxisd(theta, angle / theta));
    }
  }
  q_prev_curr.normalize();
  return true;
}

tracking::MotionDelta HomingService::motionBetween(std::int64_t t0_ns, std::int64_t t1_ns) const {
  tracking::MotionDelta m;
  m.dt_s = std::max(0.0, 1e-9 * static_cast<double>(t1_ns - t0_ns));
  // The attitude change between the two frames from the gyro, integrated over the samples
  // between them. The AHRS's attitude solution carries white noise per sample (the simulated
  // one 0.46 degrees on the heading), so the difference of two solutions is off by ~0.65
  // degrees, 5-6 px at f = 500 px, every frame; the integrated gyro by ~0.01 degrees over
  // 50 ms (the simulator's gyro noise and bias). With the difference of solutions, the
  // predicted landmark fell 5-14 px from where it was detected at 9 m, 2-4 times the rotation
  // sigma (measured, auv-homing --lockstep), so that the tracker's support, which it measures
  // under the prediction, came and went with the landmark in view, and the controller read
  // the estimate as stale (frames with three landmarks in 100 s: 416 instead of 1123).
  // Without gyro samples back to t0 (at the start), the difference of the two solutions.
  if (gyroRotationBetween(t0_ns, t1_ns, m.q_prev_curr)) {
    m.rotation_sigma_rad = 0.002 + 0.02 * m.dt_s;
  } else {
    const AttitudeSample* a0 = attitudeAt(t0_ns);
    const AttitudeSample* a1 = attitudeAt(t1_ns);
    if (a0 != nullptr && a1 != nullptr) {
      m.q_prev_curr = (a0->q_world_body.conjugate() * a1->q_world_body).normalized();
    }
    m.rotation_sigma_rad = 0.005 + 0.02 * m.dt_s;
  }
  // The horizontal motion is not measured, so it is zero with the configured speed
  // uncertainty.
  const double sigma = params_.motion_speed_sigma_m_s * m.dt_s;
  m.translation_sigma_m = Eigen::Vector3d(sigma, sigma, 0.5 * sigma);
  return m;
}

bool HomingService::trackerStep() {
  bool did = false;
  AttitudeSample a;
  while (attitudes_.tryPop(&a)) {
    attitude_history_[attitude_head_] = a;
    attitude_head_ = (attitude_head_ + 1) % attitude_history_.size();
    attitude_count_ = std::min(attitude_count_ + 1, attitude_history_.size());
    did = true;
  }
  for (Observation* o = observations_.front(); o != nullptr; o = observations_.front()) {
    did = true;
    const std::int64_t t0 = cpuNowNs();
    const std::int64_t cpu0 = threadCpuNs();
    const std::int64_t t = o->t_capture_ns;
    if (have_update_ && t >= last_update_ns_) {
      if (!filter_->predict(motionBetween(last_update_ns_, t))) ++stats_.tracker_errors;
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

void HomingService::controlStep(std::int64_t now_ns) {
  last_estimate_generation_ = estimate_seq_.load(std::memory_order_acquire);
  (void)sensors_for_control_.update();
  const SensorSnapshot& s = sensors_for_control_.read();
  const rt::TripleBuffer<TrackerOutput>::Update eu = estimate_for_control_.update();
  const TrackerOutput& e = estimate_for_control_.read();
  control::ControllerInputs in;
  in.now_ns = now_ns;
  bool tracking = e.estimate.status == tracking::TrackStatus::kTracking;
  // Identification (IdentificationConfig): latched per track, cleared when it is lost.
  if (!tracking) {
    identified_ = false;
  } else if (e.estimate.num_supported >= 2) {
    identified_ = true;
  }
  if (tracking && !identified_ && params_.identification.enabled) {
    bool small_expected = false;
    for (std::size_t i = 0; i < e.estimate.roi.size(); ++i) {
      const tracking::RoiHint& h = e.estimate.roi[i];
      small_expected =
          small_expected || (h.role == PatternRole::kSmall && h.in_image &&
                             h.radius_px >= params_.identification.min_small_radius_px);
    }
    if (small_expected) {
      tracking = false;
      ++stats_.unidentified_steps;
    }
  }
  in.target.status = tracking ? control::TrackStatus::kTracking : control::TrackStatus::kNone;
  in.target.p_vehicle_target_m = e.estimate.t_vehicle_target_m;
  in.target.confidence = e.estimate.confidence;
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
  const control::ControllerOutput out = controller_->step(in);
  ++stats_.control_steps;
  if (out.state != state_.load(std::memory_order_relaxed)) {
    ++stats_.state_changes;
    state_.store(out.state, std::memory_order_relaxed);
  }
  ThrusterDemand& d = demand_.writeBuffer();
  d.count = out.thruster_count;
  for (int i = 0; i < 8; ++i) {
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
  r.range_m = e.estimate.range_m;
  r.confidence = e.estimate.confidence;
  r.landmarks = e.estimate.num_supported;
  r.latency_ms = last_latency_ms_.load(std::memory_order_relaxed);
  if (!records_.tryPush(r)) ++stats_.records_dropped;
}

void HomingService::canStep(std::int64_t now_ns) {
  (void)node_->poll(now_ns);
  hal::ImuSample is;
  while (imu_->pop(is)) {
    if (!is.has_attitude) continue;
    const auto& q = is.q_ned_body_xyzw;
    const Eigen::Quaterniond qwb(q[3], q[0], q[1], q[2]);
    sensors_.attitude = attitudeOf(is, qwb);
    sensors_.q_world_body = qwb;
    AttitudeSample as;
    as.t_ns = is.t_ns;
    as.q_world_body = qwb;
    as.rate_body_rad_s =
        Eigen::Vector3d(is.angular_rate_body_rad_s[0], is.angular_rate_body_rad_s[1],
                        is.angular_rate_body_rad_s[2]);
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
    if (d.kill) {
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
}

void HomingService::stopThrusters(std::int64_t now_ns) { (void)thrusters_->stop(now_ns); }

bool HomingService::popRecord(ControlRecord& out) { return records_.tryPop(&out); }

}  // namespace ssl::service
