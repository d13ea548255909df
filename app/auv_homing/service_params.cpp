// ServiceParams from a loaded configuration.
#include "service_params.hpp"

namespace ssl::auv_homing {

ServiceParams serviceParamsOf(const config::ServiceConfig& config) {
  ServiceParams p;
  p.camera = config.camera;
  p.target = config.target;
  p.vision = config.vision;
  p.detector.response.arithmetic = config.vision.arithmetic;
  p.detector.paper.arithmetic = config.vision.arithmetic;
  p.tracker = config.tracker;
  p.controller = config.controller;
  p.tuning = config.tuning;
  p.can = config.can;
  if (config.gpio.kill_switch) p.kill_switch = config.gpio.kill_switch->behaviour;
  if (config.gpio.status_led) p.status_led = config.gpio.status_led->pattern;
  return p;
}

}  // namespace ssl::auv_homing
