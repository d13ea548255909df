// GpiodInput / GpiodOutput: debouncing and counting on top of LineRequest.
#include "drivers/gpiod_line.hpp"

#include <poll.h>

#include <ctime>

#include "drivers/sys_error.hpp"
#include "line_request.hpp"

namespace ssl::drivers {

Result<std::unique_ptr<GpiodInput>> GpiodInput::open(const GpioLineConfig& config) {
  if (config.debounce_ns < 0) return Error{"GPIO " + config.chip + ": debounce_ns < 0"};
  auto line = LineRequest::requestInput(config);
  if (!line.ok()) return line.error();
  const int v = line.value()->value();
  if (v < 0) return Error{"GPIO " + config.chip + ": cannot read the line: " + errnoText(-v)};
  return std::unique_ptr<GpiodInput>(
      new GpiodInput(std::move(line.value()), config.debounce_ns, v == 1));
}

GpiodInput::GpiodInput(std::unique_ptr<LineRequest> line, std::int64_t debounce_ns, bool level)
    : line_(std::move(line)), debouncer_(debounce_ns, level), last_raw_level_(level) {}

GpiodInput::~GpiodInput() = default;

hal::IoResult GpiodInput::drainKernelEvents() {
  RawEdge edges[16];
  for (;;) {
    const int n = line_->readEdges(edges, 16);
    if (n < 0) return hal::IoResult::kError;
    for (int i = 0; i < n; ++i) {
      // Two edges the same way in a row: the one between them was lost.
      if (edges[i].active == last_raw_level_) ++lost_edges_;
      last_raw_level_ = edges[i].active;
      debouncer_.rawEdge(edges[i].active, edges[i].t_ns);
    }
    if (n < 16) return hal::IoResult::kOk;
  }
}

hal::IoResult GpiodInput::poll(std::int64_t now_ns, hal::GpioEvent& event) {
  if (drainKernelEvents() == hal::IoResult::kError) return hal::IoResult::kError;
  return debouncer_.poll(now_ns, event) ? hal::IoResult::kOk : hal::IoResult::kWouldBlock;
}

hal::IoResult GpiodInput::read(bool& active) {
  if (drainKernelEvents() == hal::IoResult::kError) return hal::IoResult::kError;
  active = debouncer_.level();
  return hal::IoResult::kOk;
}

hal::GpioInputCounters GpiodInput::counters() const {
  return {debouncer_.events(), debouncer_.bounces(), lost_edges_ + debouncer_.overflow()};
}

hal::IoResult GpiodInput::waitEdge(std::int64_t timeout_ns) {
  pollfd p{line_->eventFd(), POLLIN, 0};
  timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
              static_cast<long>(timeout_ns % 1'000'000'000)};
  const int r = retryOnEintr([&] { return ::ppoll(&p, 1, &ts, nullptr); });
  if (r < 0) return hal::IoResult::kError;
  return r == 0 ? hal::IoResult::kWouldBlock : hal::IoResult::kOk;
}

int GpiodInput::eventFd() const { return line_->eventFd(); }

Result<std::unique_ptr<GpiodOutput>> GpiodOutput::open(const GpioLineConfig& config) {
  auto line = LineRequest::requestOutput(config);
  if (!line.ok()) return line.error();
  return std::unique_ptr<GpiodOutput>(
      new GpiodOutput(std::move(line.value()), config.initial_active));
}

GpiodOutput::GpiodOutput(std::unique_ptr<LineRequest> line, bool level)
    : line_(std::move(line)), level_(level) {}

GpiodOutput::~GpiodOutput() = default;

hal::IoResult GpiodOutput::set(bool active) {
  if (line_->setValue(active) != 0) return hal::IoResult::kError;
  level_ = active;
  return hal::IoResult::kOk;
}

}  // namespace ssl::drivers
