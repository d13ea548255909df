// RxCheck: arrival statistics and the health verdict; RxCheckTable: the failsafe's view.
#include "hal/rx_check.hpp"

namespace ssl::hal {

const char* toString(RxHealth health) {
  switch (health) {
    case RxHealth::kNeverSeen:
      return "never-seen";
    case RxHealth::kOk:
      return "ok";
    case RxHealth::kLagging:
      return "lagging";
    case RxHealth::kTimedOut:
      return "timed-out";
  }
  return "?";
}

void RxCheck::onReceived(std::int64_t t_ns) {
  if (count_ > 0) {
    const std::int64_t dt = t_ns - last_ns_;
    // Exponential mean with weight 1/8: forgets a single late message within ~8 messages.
    mean_period_ns_ = count_ == 1 ? dt : mean_period_ns_ + (dt - mean_period_ns_) / 8;
  }
  ++count_;
  last_ns_ = t_ns;
}

RxHealth RxCheck::health(std::int64_t now_ns) const {
  if (count_ == 0) return RxHealth::kNeverSeen;
  const std::int64_t gap = now_ns - last_ns_;
  if (gap > config_.timeout_ns) return RxHealth::kTimedOut;
  const auto lag_limit = static_cast<std::int64_t>(config_.lag_factor *
                                                   static_cast<double>(config_.expected_period_ns));
  if (gap > lag_limit || (count_ > 2 && mean_period_ns_ > lag_limit)) return RxHealth::kLagging;
  return RxHealth::kOk;
}

bool RxCheckTable::add(const char* name, const RxCheck& check) {
  if (n_ == kCapacity) return false;
  entries_[n_++] = Entry{name, &check};
  return true;
}

namespace {
int severity(RxHealth h) {
  switch (h) {
    case RxHealth::kOk:
      return 0;
    case RxHealth::kLagging:
      return 1;
    case RxHealth::kNeverSeen:
      return 2;
    case RxHealth::kTimedOut:
      return 3;
  }
  return 3;
}
}  // namespace

RxHealth RxCheckTable::worst(std::int64_t now_ns) const {
  RxHealth w = RxHealth::kOk;
  for (std::size_t i = 0; i < n_; ++i) {
    const RxHealth h = entries_[i].check->health(now_ns);
    if (severity(h) > severity(w)) w = h;
  }
  return w;
}

std::size_t RxCheckTable::report(std::int64_t now_ns, std::span<RxCheckReport> out) const {
  std::size_t k = 0;
  for (; k < n_ && k < out.size(); ++k) {
    const RxCheck& c = *entries_[k].check;
    out[k] = RxCheckReport{entries_[k].name, c.health(now_ns),
                           c.count() > 0 ? now_ns - c.lastNs() : -1, c.meanPeriodNs()};
  }
  return k;
}

}  // namespace ssl::hal
