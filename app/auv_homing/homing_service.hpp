// HomingService: the homing program's work, as one step function per thread, and its handoffs.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "base/result.hpp"
#include "control/homing_controller.hpp"
#include "control/target_identification.hpp"
#include "detect/detector.hpp"
#include "geometry/camera_model.hpp"
#include "hal/camera.hpp"
#include "hal/can_bus.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/gpio.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/leak_sensor.hpp"
#include "hal/vehicle/lights.hpp"
#include "hal/vehicle/thrusters.hpp"
#include "heartbeats.hpp"
#include "helper_pool.hpp"
#include "node_services.hpp"
#include "param_save_channel.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/loop_timer.hpp"
#include "rt/spsc_ring.hpp"
#include "rt/triple_buffer.hpp"
#include "service_messages.hpp"
#include "service_params.hpp"
#include "target/target.hpp"
#include "tracking/attitude_history.hpp"
#include "tracking/particle_filter.hpp"
#include "tracking/roi_schedule.hpp"
#include "tracking/tracker_config.hpp"
#include "wakeup.hpp"

namespace ssl::auv_homing {

// The hardware, as the HAL sees it. The service does not own these; they outlive it.
// kill_switch and leak may be null only where the HAL has none (then they read as "never
// received" and the failsafe trips on them, as it should).
struct ServiceIo {
  hal::Camera* camera = nullptr;
  hal::CanBus* can = nullptr;
  hal::GpioInput* kill_switch = nullptr;
  hal::GpioInput* leak = nullptr;
  hal::GpioOutput* lights = nullptr;
  hal::GpioOutput* status_led = nullptr;  // optional: the state, as statusLightMode() says
};

// Counters and latency, read at exit (and by tests) when the threads are stopped.
struct ServiceStats {
  std::uint64_t frames = 0;
  std::uint64_t full_frames = 0;
  std::uint64_t roi_frames = 0;
  std::uint64_t frames_with_three = 0;  // frames where the pose came from three landmarks
  std::uint64_t detect_errors = 0;      // frames dropped because detection failed
  std::uint64_t frozen_frames = 0;      // frames dropped as a repeat of the one before
  std::uint64_t camera_errors = 0;      // acquire() failures (camera gone, being reopened)
  // Frames the camera dropped before the vision thread took them (gaps in the sequence
  // numbers): the vision thread behind, missing its frame deadlines (CPU starvation).
  std::uint64_t frames_missed = 0;
  std::uint64_t pose_errors = 0;
  std::uint64_t observations_dropped = 0;  // vision -> tracker ring full
  std::uint64_t attitude_dropped = 0;
  std::uint64_t records_dropped = 0;
  std::uint64_t tracker_errors = 0;
  std::uint64_t control_steps = 0;
  std::uint64_t state_changes = 0;
  // Controller steps at which a tracked target was withheld from the controller as not
  // identified (a lone landmark where the small patterns should show).
  std::uint64_t unidentified_steps = 0;
  // Frame capture -> the first RawCommand that carries a command computed from it.
  rt::LatencyHistogram latency_full_ns;
  rt::LatencyHistogram latency_roi_ns;
  // Per-frame processing time on the vision thread (acquire done -> observation pushed).
  rt::LatencyHistogram vision_full_ns;
  rt::LatencyHistogram vision_roi_ns;
  rt::LatencyHistogram tracker_ns;
  // The same steps' CPU time on their own thread (CLOCK_THREAD_CPUTIME_ID): the cost of a
  // frame, without the time spent waiting for a core when the machine is loaded.
  rt::LatencyHistogram vision_cpu_full_ns;
  rt::LatencyHistogram vision_cpu_roi_ns;
  rt::LatencyHistogram tracker_cpu_ns;
  // The fixed-rate loops' deadlines (rt::LoopTimer): late_starts are the cycles that started
  // a period or more late (the thread's overruns), worst_lateness_ns the worst of them. Set
  // by the runner when its threads have stopped (recordLoopStats); the CAN loop's only in
  // real time (lock-step runs CAN on every tick, with no timer of its own).
  rt::DeadlineStats control_loop;
  rt::DeadlineStats can_loop;
};

// The program's work. One step function per thread; each is called by exactly one thread
// (or, in lock-step, all by one), and the threads meet only in the lock-free handoffs:
//   vision  --Observation (SPSC ring)-->   tracker   --TrackerOutput (triple buffer)--> controller
//   tracker --TrackerOutput (triple buffer)--> vision (ROI hints)
//   can     --AttitudeSample (SPSC ring)--> tracker
//   can     --SensorSnapshot (triple buffer)--> controller --ThrusterDemand (triple buffer)--> can
//   controller --ControlRecord (SPSC ring)--> telemetry (popRecord)
// The CAN thread owns the bus, the DroneCAN node and every device on it; the vision thread
// owns the camera and the detector; the tracker owns the particle filter; the controller
// the state machine. Every buffer is sized in create(): the steps allocate nothing.
class HomingService {
 public:
  static Result<std::unique_ptr<HomingService>> create(const ServiceParams& params,
                                                       const ServiceIo& io, std::int64_t now_ns);
  ~HomingService();
  HomingService(const HomingService&) = delete;
  HomingService& operator=(const HomingService&) = delete;

  // Vision thread: waits up to timeout_ns for a frame, detects (full frame or ROIs), estimates
  // the pose, hands the observation over, releases the frame. False if no frame came.
  bool visionStep(std::int64_t timeout_ns, std::int64_t now_ns);
  // Tracker thread: folds in the attitude samples and observations waiting. False if there
  // was nothing to do.
  bool trackerStep();
  // Controller thread: one control step at now_ns on the latest estimate and sensors.
  // `deadline_misses`: the control schedule's count so far, for the telemetry record.
  void controlStep(std::int64_t now_ns, std::uint64_t deadline_misses);
  // Whether the tracker published an estimate the controller has not used yet (the control
  // thread steps at once on it, besides its fixed rate: the frame-to-command latency).
  [[nodiscard]] bool estimatePending() const;
  // CAN thread: reads the bus (sensors), the GPIO inputs, sends the thruster command when
  // its slot is due and the heartbeat.
  void canStep(std::int64_t now_ns);
  // CAN thread: thrusters to zero and disarmed (every exit path ends here).
  void stopThrusters(std::int64_t now_ns);
  // Telemetry thread: the next controller record, if any.
  bool popRecord(ControlRecord& out);
  // Telemetry thread (or lock-step, once per tick): work the CAN thread handed over because
  // it may block, today the tuning file's save or erase (param.ExecuteOpcode).
  void slowStep();
  // A DroneCAN RestartNode was accepted (disarmed): the runner ends the run, main exits
  // for systemd to restart the program. Any thread.
  [[nodiscard]] bool restartRequested() const { return services_->restartRequested(); }

  // What each thread may sleep on between steps (real-time runner): a new observation for
  // the tracker, a new estimate for the controller, a new thruster demand for the CAN thread.
  [[nodiscard]] Wakeup& trackerWakeup() { return tracker_wake_; }
  [[nodiscard]] Wakeup& controlWakeup() { return control_wake_; }
  [[nodiscard]] Wakeup& canWakeup() { return can_wake_; }
  // The vision thread's helpers (vision.helper_threads of them, each a thread calling
  // helperPool().serve()): the real-time runner starts them.
  [[nodiscard]] int helperThreads() const { return params_.vision.helper_threads; }
  [[nodiscard]] HelperPool& helperPool() { return helpers_; }
  [[nodiscard]] const HelperPool& helperPool() const { return helpers_; }

  // Each step function beats its thread's counter once per call (visionStep also when no
  // frame came); the vision and tracker steps count the observations handed over and taken.
  // Read by the liveness monitor, from any thread.
  [[nodiscard]] const Heartbeats& heartbeats() const { return heartbeats_; }
  // The runner's loop timing, once its threads have stopped (see ServiceStats).
  void recordLoopStats(const rt::DeadlineStats& control, const rt::DeadlineStats& can) {
    stats_.control_loop = control;
    stats_.can_loop = can;
  }

  [[nodiscard]] const ServiceStats& stats() const { return stats_; }
  [[nodiscard]] control::HomingState state() const { return state_.load(); }
  [[nodiscard]] const hal::Thrusters& thrusters() const { return *thrusters_; }
  [[nodiscard]] const tracking::ParticleFilter& tracker() const { return *filter_; }
  [[nodiscard]] const hal::dronecan::DroneCanNode& node() const { return *node_; }
  [[nodiscard]] const NodeServices& nodeServices() const { return *services_; }

 private:
  HomingService(const ServiceParams& params, const ServiceIo& io);
  // CAN thread: a LogMessage for each state change the controller made (SAFE with its cause).
  void logStateChange(std::int64_t now_ns);

  ServiceParams params_;
  ServiceIo io_;

  // Vision thread.
  std::optional<detect::Detector> detector_;
  HelperPool helpers_;  // the detector's ParallelFor when vision.helper_threads > 0
  std::uint64_t frame_count_ = 0;
  std::uint64_t last_digest_ = 0;
  std::uint32_t last_sequence_ = 0;
  bool have_sequence_ = false;
  bool have_digest_ = false;
  tracking::RoiScheduleConfig roi_schedule_;  // params_.vision's scheduling part
  Observation obs_scratch_;

  // Tracker thread.
  std::optional<tracking::ParticleFilter> filter_;
  tracking::AttitudeHistory attitude_history_;
  std::int64_t last_update_ns_ = 0;
  bool have_update_ = false;
  TrackerOutput tracker_scratch_;

  // Controller thread.
  std::optional<control::HomingController> controller_;
  std::uint64_t last_estimate_generation_ = 0;
  ControlRecord record_scratch_;
  control::TargetIdentification identification_;

  // CAN thread.
  std::unique_ptr<hal::dronecan::DroneCanNode> node_;
  std::unique_ptr<hal::Thrusters> thrusters_;
  std::unique_ptr<hal::Imu> imu_;
  std::unique_ptr<hal::DepthSensor> depth_;
  std::unique_ptr<hal::CollisionSensor> collision_;
  std::unique_ptr<hal::KillSwitch> kill_;
  std::unique_ptr<hal::LeakSensor> leak_;
  std::unique_ptr<hal::Lights> status_led_;
  std::unique_ptr<NodeServices> services_;  // GetNodeInfo, RestartNode, param.*, LogMessage
  control::HomingState logged_state_ = control::HomingState::kSearch;
  SensorSnapshot sensors_;
  std::uint64_t last_demand_generation_ = 0;
  std::uint64_t last_commands_sent_ = 0;
  ThrusterDemand pending_latency_;  // demand whose first RawCommand is awaited
  bool latency_pending_ = false;
  std::atomic<double> last_latency_ms_{0.0};  // CAN thread writes, controller reads

  // Handoffs.
  rt::SpscRing<Observation, 8> observations_;
  rt::SpscRing<AttitudeSample, 256> attitudes_;
  rt::TripleBuffer<TrackerOutput> estimate_for_control_;
  rt::TripleBuffer<TrackerOutput> estimate_for_vision_;
  rt::TripleBuffer<SensorSnapshot> sensors_for_control_;
  rt::TripleBuffer<ThrusterDemand> demand_;
  rt::SpscRing<ControlRecord, 256> records_;
  TuningRing tuning_changes_;    // CAN (param.GetSet) -> controller
  ParamSaveChannel param_save_;  // CAN (param.ExecuteOpcode) <-> telemetry (the file)
  std::atomic<std::uint32_t> failsafe_cause_{0};  // controller -> CAN (the state's log line)
  std::atomic<control::HomingState> state_{control::HomingState::kSearch};
  std::atomic<std::uint64_t> estimate_seq_{0};  // tracker: estimates published
  Wakeup tracker_wake_;                         // vision -> tracker: an observation was pushed
  Wakeup control_wake_;                         // tracker -> control: an estimate was published
  Wakeup can_wake_;                             // control -> CAN: a demand was published
  Heartbeats heartbeats_;                       // each thread's, for the liveness monitor

  ServiceStats stats_;
};

}  // namespace ssl::auv_homing
