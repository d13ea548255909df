// RxCheck: per-message expected rate and timeout; reports a silent or lagging sensor.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace ssl::hal {

// As opendbc/panda's RX checks: every message the failsafe relies on has an expected period
// and a timeout. Lagging (still alive, but slower than expected) and timed out (silent) are
// reported separately so the failsafe can warn on the first and act on the second.
struct RxCheckConfig {
  std::int64_t expected_period_ns = 0;  // nominal interval between messages
  std::int64_t timeout_ns = 0;          // silence longer than this: timed out
  double lag_factor = 1.5;              // interval (mean or current gap) above this x period
};

enum class RxHealth : std::uint8_t { kNeverSeen, kOk, kLagging, kTimedOut };

const char* toString(RxHealth health);

class RxCheck {
 public:
  RxCheck() = default;
  explicit RxCheck(const RxCheckConfig& config) : config_(config) {}

  // A valid message arrived at t_ns (its reception timestamp).
  void onReceived(std::int64_t t_ns);

  [[nodiscard]] RxHealth health(std::int64_t now_ns) const;
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::int64_t lastNs() const { return last_ns_; }
  // Mean interval (exponential average over ~8 messages); 0 before two messages.
  [[nodiscard]] std::int64_t meanPeriodNs() const { return mean_period_ns_; }
  [[nodiscard]] const RxCheckConfig& config() const { return config_; }

 private:
  RxCheckConfig config_;
  std::uint64_t count_ = 0;
  std::int64_t last_ns_ = 0;
  std::int64_t mean_period_ns_ = 0;
};

// One line of the table the failsafe reads.
struct RxCheckReport {
  const char* name = "";
  RxHealth health = RxHealth::kNeverSeen;
  std::int64_t age_ns = -1;  // since the last message; -1 if never seen
  std::int64_t mean_period_ns = 0;
};

// A fixed table of named checks owned elsewhere (by the devices), for the failsafe.
class RxCheckTable {
 public:
  static constexpr std::size_t kCapacity = 32;

  bool add(const char* name, const RxCheck& check);  // false when full
  [[nodiscard]] std::size_t size() const { return n_; }
  // Worst health over the table: kTimedOut > kNeverSeen > kLagging > kOk.
  [[nodiscard]] RxHealth worst(std::int64_t now_ns) const;
  // Fills `out` with up to out.size() lines; returns how many.
  [[nodiscard]] std::size_t report(std::int64_t now_ns, std::span<RxCheckReport> out) const;

 private:
  struct Entry {
    const char* name = "";
    const RxCheck* check = nullptr;
  };
  std::array<Entry, kCapacity> entries_{};
  std::size_t n_ = 0;
};

}  // namespace ssl::hal
