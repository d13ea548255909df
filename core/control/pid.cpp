// Pid: the update step (terms, limits, anti-windup) and configuration checks.
#include "control/pid.hpp"

#include <algorithm>
#include <cmath>

#include "control/angle.hpp"
#include "control/field_checks.hpp"

namespace ssl::control {

Status validatePid(const PidConfig& c, const std::string& prefix) {
  const std::string p = prefix.empty() ? "" : prefix + ".";
  const std::pair<double, const char*> non_negative[] = {
      {c.kp, "kp"},
      {c.ki, "ki"},
      {c.kd, "kd"},
      {c.rate_limit_per_s, "rate_limit_per_s"},
      {c.derivative_filter_s, "derivative_filter_s"},
      {c.tracking_gain_per_s, "tracking_gain_per_s"},
      {c.integral_limit, "integral_limit"},
      {c.integral_zone, "integral_zone"},
  };
  for (const auto& [v, name] : non_negative) {
    if (Status s = detail::requireNonNegative(v, p + name); !s) return s;
  }
  if (!std::isfinite(c.output_min)) {
    return Error{p + "output_min: must be finite, got " + detail::formatNumber(c.output_min)};
  }
  if (!std::isfinite(c.output_max)) {
    return Error{p + "output_max: must be finite, got " + detail::formatNumber(c.output_max)};
  }
  if (!(c.output_min < c.output_max)) {
    return Error{p + "output_max: must be > output_min (" + detail::formatNumber(c.output_min) +
                 "), got " + detail::formatNumber(c.output_max)};
  }
  return {};
}

double Pid::update(double setpoint, double measurement, double dt_s, double feedforward) {
  return step(setpoint, measurement, 0.0, false, dt_s, feedforward);
}

double Pid::updateWithRate(double setpoint, double measurement, double measurement_rate,
                           double dt_s, double feedforward) {
  return step(setpoint, measurement, measurement_rate, true, dt_s, feedforward);
}

void Pid::retune(const PidConfig& config) {
  config_ = config;
  integral_ =
      config_.ki > 0.0 ? std::clamp(integral_, config_.output_min, config_.output_max) : 0.0;
  if (config_.integral_limit > 0.0) {
    integral_ = std::clamp(integral_, -config_.integral_limit, config_.integral_limit);
  }
}

void Pid::reset(double output) {
  integral_ = config_.ki > 0.0 ? std::clamp(output, config_.output_min, config_.output_max) : 0.0;
  has_previous_ = false;
  filter_primed_ = false;
  filtered_rate_ = 0.0;
  terms_ = PidTerms{};
  terms_.i = integral_;
  terms_.output = std::clamp(output, config_.output_min, config_.output_max);
  terms_.unlimited = terms_.output;
}

double Pid::step(double setpoint, double measurement, double rate, bool have_rate, double dt_s,
                 double feedforward) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return terms_.output;
  const PidConfig& c = config_;
  const double error = c.wrap_angle ? wrapPi(setpoint - measurement) : setpoint - measurement;

  // Derivative on measurement: the setpoint's steps do not kick the output.
  double raw_rate = 0.0;
  if (have_rate) {
    raw_rate = rate;
  } else if (has_previous_) {
    const double diff = measurement - previous_measurement_;
    raw_rate = (c.wrap_angle ? wrapPi(diff) : diff) / dt_s;
  }
  if (!std::isfinite(error) || !std::isfinite(raw_rate) || !std::isfinite(feedforward)) {
    return terms_.output;  // a bad input never reaches the output or the state
  }
  if (have_rate || has_previous_) {
    if (c.derivative_filter_s > 0.0 && filter_primed_) {
      filtered_rate_ += dt_s / (c.derivative_filter_s + dt_s) * (raw_rate - filtered_rate_);
    } else {
      filtered_rate_ = raw_rate;
    }
    filter_primed_ = true;
  }
  previous_measurement_ = measurement;
  has_previous_ = true;

  PidTerms t;
  t.p = c.kp * error;
  t.i = integral_;
  t.d = -c.kd * filtered_rate_;
  t.unlimited = t.p + t.i + t.d + feedforward;
  double out = std::clamp(t.unlimited, c.output_min, c.output_max);
  if (c.rate_limit_per_s > 0.0) {
    const double step_max = c.rate_limit_per_s * dt_s;
    out = std::clamp(out, terms_.output - step_max, terms_.output + step_max);
  }
  t.output = out;

  // Integrate after computing the output (the output uses the integral so far). With ki = 0
  // there is no integral action at all (back-calculation would otherwise build a term);
  // outside the integral zone neither.
  if (c.ki > 0.0 && (c.integral_zone <= 0.0 || std::abs(error) <= c.integral_zone)) {
    switch (c.anti_windup) {
      case AntiWindup::kNone:
        integral_ += c.ki * error * dt_s;
        break;
      case AntiWindup::kClamp: {
        const bool pushing_up = t.unlimited > out && error > 0.0;
        const bool pushing_down = t.unlimited < out && error < 0.0;
        if (!pushing_up && !pushing_down) integral_ += c.ki * error * dt_s;
        break;
      }
      case AntiWindup::kBackCalculation: {
        double kt = c.tracking_gain_per_s;
        if (kt <= 0.0) kt = c.kp > 0.0 ? c.ki / c.kp : 1.0;
        integral_ += (c.ki * error + kt * (out - t.unlimited)) * dt_s;
        break;
      }
    }
  }
  if (c.integral_limit > 0.0) {
    integral_ = std::clamp(integral_, -c.integral_limit, c.integral_limit);
  }
  terms_ = t;
  return out;
}

}  // namespace ssl::control
