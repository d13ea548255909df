// Pid: a PID controller with anti-windup, derivative on measurement, output and rate limits.
#pragma once

#include <string>

#include "base/result.hpp"

namespace ssl::control {

// How the integrator is kept from winding up while the output is limited.
enum class AntiWindup {
  kNone,             // integrate always (for comparison in tests; not for a vehicle)
  kClamp,            // conditional integration: stop integrating while the output is limited
                     // and the error would push it further into the limit
  kBackCalculation,  // the integrator also tracks (applied - unlimited output) at tracking_gain
};

// Gains and limits. Units are the caller's: for the homing controller the error is in m or
// rad and the output a force (N) or torque (N m).
struct PidConfig {
  double kp = 0.0;           // proportional gain (output per unit error), >= 0
  double ki = 0.0;           // integral gain (output per unit error per s), >= 0
  double kd = 0.0;           // derivative gain (output per unit of measurement rate), >= 0
  double output_min = -1.0;  // output limits, output_min < output_max
  double output_max = 1.0;
  // Largest change of the output per second (both directions); 0: no rate limit. The limit
  // is what keeps a thruster from stepping (current spikes, mechanical stress).
  double rate_limit_per_s = 0.0;
  // Time constant of the first-order low-pass on the measurement's derivative (s); 0: none.
  // Differentiating a noisy measurement amplifies its noise; ~2-5 controller periods is usual.
  double derivative_filter_s = 0.0;
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  // Back-calculation gain (1/s); 0 selects ki / kp (1 / Ti, the textbook choice), or 1 if
  // kp is 0.
  double tracking_gain_per_s = 0.0;
  // |integral term| bound (output units); 0: none besides the anti-windup.
  double integral_limit = 0.0;
  // Integrate only while |error| <= this (error units); 0: always. The integral is for the
  // small steady error a disturbance leaves (current, buoyancy); during a large transient (a
  // 4 m approach, a 1 m depth step) it would only build up a term that then takes a long
  // time to unwind and overshoots. Outside the zone the integral is kept, not cleared.
  double integral_zone = 0.0;
  // The error and measurement differences are angles: wrapped to (-pi, pi].
  bool wrap_angle = false;
};

// Checks every field; the message names the field under `prefix` ("yaw_pid.kp: must be >= 0,
// got -1").
Status validatePid(const PidConfig& config, const std::string& prefix);

// The terms of the last update, for telemetry and tests.
struct PidTerms {
  double p = 0.0;
  double i = 0.0;  // the integral term used in the output (before this update's integration)
  double d = 0.0;
  double unlimited = 0.0;  // p + i + d + feedforward
  double output = 0.0;     // after the output limits and the rate limit
};

// The controller. Derivative on measurement (no kick when the setpoint steps), computed from
// successive measurements or taken from a rate sensor (updateWithRate). Time is passed in
// (dt_s); no allocation, no exceptions.
class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidConfig& config) : config_(config) {}

  // One step: the output for `setpoint` and `measurement`, `dt_s` after the previous step.
  // `feedforward` is added before the limits. A step with dt_s <= 0, or with any input not
  // finite, changes nothing and returns the previous output.
  double update(double setpoint, double measurement, double dt_s, double feedforward = 0.0);

  // The same, with the measurement's rate from a sensor (e.g. the gyro for yaw) instead of
  // differencing the measurement.
  double updateWithRate(double setpoint, double measurement, double measurement_rate, double dt_s,
                        double feedforward = 0.0);

  // Forgets the past: the integral term becomes `output` (clamped to the limits; 0 when ki is
  // 0), so the next output starts near it (bumpless transfer), and the rate limit starts
  // from it; the derivative state is cleared.
  void reset(double output = 0.0);
  // New gains and limits while running (a live tuning): the state is kept, so the output
  // does not jump (the integral is held in output units); it is clamped to the new limits,
  // and dropped when ki becomes 0.
  void retune(const PidConfig& config);

  [[nodiscard]] double output() const { return terms_.output; }
  [[nodiscard]] double integral() const { return integral_; }
  [[nodiscard]] const PidTerms& terms() const { return terms_; }
  // The last output differs from the unlimited one (output or rate limit active).
  [[nodiscard]] bool limited() const { return terms_.output != terms_.unlimited; }
  [[nodiscard]] const PidConfig& config() const { return config_; }

 private:
  double step(double setpoint, double measurement, double rate, bool have_rate, double dt_s,
              double feedforward);

  PidConfig config_;
  double integral_ = 0.0;  // the integral term, in output units
  double previous_measurement_ = 0.0;
  bool has_previous_ = false;
  bool filter_primed_ = false;
  double filtered_rate_ = 0.0;
  PidTerms terms_;
};

}  // namespace ssl::control
