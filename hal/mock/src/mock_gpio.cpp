// MockGpioInput / MockGpioOutput.
#include "hal/mock/mock_gpio.hpp"

namespace ssl::hal::mock {

void MockGpioInput::bouncyEdge(bool level, std::int64_t t_ns, int bounces,
                               std::int64_t spacing_ns) {
  bool l = level;
  std::int64_t t = t_ns;
  for (int i = 0; i < bounces; ++i) {
    debouncer_.rawEdge(l, t);
    l = !l;
    t += spacing_ns;
  }
  debouncer_.rawEdge(level, t);  // settles
  (void)l;
}

IoResult MockGpioInput::poll(std::int64_t now_ns, GpioEvent& event) {
  if (failing_) return IoResult::kError;
  return debouncer_.poll(now_ns, event) ? IoResult::kOk : IoResult::kWouldBlock;
}

IoResult MockGpioInput::read(bool& active) {
  if (failing_) return IoResult::kError;
  active = debouncer_.level();
  return IoResult::kOk;
}

IoResult MockGpioOutput::set(bool active) {
  if (failing_) return IoResult::kError;
  if (active != level_) ++transitions_;
  level_ = active;
  ++sets_;
  return IoResult::kOk;
}

}  // namespace ssl::hal::mock
