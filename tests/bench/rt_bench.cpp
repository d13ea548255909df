// rt-bench: push+pop throughput of SpscRing and TripleBuffer against a mutex + std::deque
// baseline measured in the same run (ratios survive a noisy or different machine).
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rt/latency_histogram.hpp"
#include "rt/spsc_ring.hpp"
#include "rt/triple_buffer.hpp"

namespace {

// The size of an IMU sample (time stamp, gyro, accelerometer).
struct Sample {
  std::int64_t t_ns = 0;
  float gyro[3] = {};
  float accel[3] = {};
};

Sample makeSample(std::int64_t i) {
  Sample s;
  s.t_ns = i;
  s.gyro[0] = static_cast<float>(i);
  return s;
}

constexpr std::size_t kCapacity = 1024;

// The baseline: what one writes without a lock-free queue, bounded like the ring (a real-time
// queue cannot grow without limit; an unbounded one would also let the producer run ahead
// while the consumer is descheduled, measuring the scheduler rather than the queue).
class MutexDeque {
 public:
  bool tryPush(const Sample& s) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() == kCapacity) return false;
    queue_.push_back(s);
    return true;
  }
  bool tryPop(Sample* out) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    *out = queue_.front();
    queue_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::deque<Sample> queue_;
};

// ---- One thread: a push then a pop per iteration (the uncontended cost of each call).

ssl::rt::SpscRing<Sample, kCapacity> g_same_thread_ring;

void BM_SpscRing_SameThread(benchmark::State& state) {
  auto& ring = g_same_thread_ring;
  Sample out;
  std::int64_t i = 0;
  for (auto _ : state) {
    (void)ring.tryPush(makeSample(i++));
    (void)ring.tryPop(&out);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SpscRing_SameThread);

void BM_MutexDeque_SameThread(benchmark::State& state) {
  static MutexDeque q;
  Sample out;
  std::int64_t i = 0;
  for (auto _ : state) {
    (void)q.tryPush(makeSample(i++));
    (void)q.tryPop(&out);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MutexDeque_SameThread);

// ---- Two threads: thread 0 pushes, thread 1 pops; both run the same number of iterations,
// so every message pushed is popped and the queue is empty at the end of each run. A side
// that finds the queue full or empty waits: the time is what one message costs end
// to end at full rate. Waiting sides yield: on a machine with more runnable threads than
// cores, a pure spin would burn the other side's time slice.

ssl::rt::SpscRing<Sample, kCapacity> g_ring;

void BM_SpscRing_TwoThreads(benchmark::State& state) {
  if (state.thread_index() == 0) {
    std::int64_t i = 0;
    for (auto _ : state) {
      while (g_ring.freeSlots() == 0) std::this_thread::yield();
      (void)g_ring.tryPush(makeSample(i++));
    }
    state.SetItemsProcessed(state.iterations());  // messages, counted once (producer side)
  } else {
    Sample out;
    for (auto _ : state) {
      while (!g_ring.tryPop(&out)) std::this_thread::yield();
      benchmark::DoNotOptimize(out);
    }
  }
}
BENCHMARK(BM_SpscRing_TwoThreads)->Threads(2)->UseRealTime();

MutexDeque g_deque;

void BM_MutexDeque_TwoThreads(benchmark::State& state) {
  if (state.thread_index() == 0) {
    std::int64_t i = 0;
    for (auto _ : state) {
      while (!g_deque.tryPush(makeSample(i))) std::this_thread::yield();
      ++i;
    }
    state.SetItemsProcessed(state.iterations());  // messages, counted once (producer side)
  } else {
    Sample out;
    for (auto _ : state) {
      while (!g_deque.tryPop(&out)) std::this_thread::yield();
      benchmark::DoNotOptimize(out);
    }
  }
}
BENCHMARK(BM_MutexDeque_TwoThreads)->Threads(2)->UseRealTime();

// ---- Latest value: one publish and one update per iteration, same thread (the cost of each
// call; the two-thread case is a producer and a reader that never wait for each other).

void BM_TripleBuffer_PublishUpdate(benchmark::State& state) {
  static ssl::rt::TripleBuffer<Sample> tb;
  std::int64_t i = 0;
  for (auto _ : state) {
    tb.write(makeSample(i++));
    benchmark::DoNotOptimize(tb.update());
    benchmark::DoNotOptimize(tb.read());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TripleBuffer_PublishUpdate);

// Records each benchmark's items per second so main() can print ratios.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // A single run, or the median of repetitions (--benchmark_repetitions=N).
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      const auto it = r.counters.find("items_per_second");
      if (it != r.counters.end()) rate_[r.run_name.str()] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  [[nodiscard]] double rate(const std::string& name) const {
    const auto it = rate_.find(name);
    return it == rate_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> rate_;
};

// ---- What matters to a real-time producer: how long one push can take while the consumer
// is busy with the queue. Each push is timed (steady_clock, ~20 ns of overhead on both
// sides); a push to a full queue is a drop in both cases (the producer never waits). The
// mutex's tail is the consumer holding the lock when it is preempted: the producer then
// waits for a whole scheduler slice.

template <typename Queue, typename Push, typename Pop>
ssl::rt::LatencyHistogram pushLatency(Queue& q, Push push, Pop pop, int messages) {
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    Sample out;
    while (!done.load(std::memory_order_acquire)) {
      if (!pop(q, &out)) std::this_thread::yield();
      benchmark::DoNotOptimize(out);
    }
  });
  ssl::rt::LatencyHistogram h;
  for (int i = 0; i < messages; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)push(q, makeSample(i));
    const auto t1 = std::chrono::steady_clock::now();
    h.record(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  return h;
}

void printLatency(const char* what, const ssl::rt::LatencyHistogram& h) {
  std::printf("%-26s p50 %6lld ns  p99 %6lld ns  p99.9 %8lld ns  max %9lld ns\n", what,
              static_cast<long long>(h.percentileNs(0.5)),
              static_cast<long long>(h.percentileNs(0.99)),
              static_cast<long long>(h.percentileNs(0.999)), static_cast<long long>(h.maxNs()));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto ratio = [&](const char* what, const char* ours, const char* base) {
    const double a = reporter.rate(ours);
    const double b = reporter.rate(base);
    if (a <= 0.0 || b <= 0.0) return;
    std::printf("%-34s %8.2f M msg/s vs %7.2f M msg/s  x%5.1f\n", what, a / 1e6, b / 1e6, a / b);
  };
  std::printf("\n== push+pop throughput, SpscRing vs mutex + std::deque (same run) ==\n");
  ratio("one thread (push, pop)", "BM_SpscRing_SameThread", "BM_MutexDeque_SameThread");
  ratio("two threads (producer, consumer)", "BM_SpscRing_TwoThreads/real_time/threads:2",
        "BM_MutexDeque_TwoThreads/real_time/threads:2");

  constexpr int kPushes = 1'000'000;
  std::printf("\n== producer push latency, consumer draining concurrently (%d pushes) ==\n",
              kPushes);
  static ssl::rt::SpscRing<Sample, kCapacity> ring;
  static MutexDeque deque;
  const auto ring_h = pushLatency(
      ring, [](auto& q, const Sample& v) { return q.tryPush(v); },
      [](auto& q, Sample* out) { return q.tryPop(out); }, kPushes);
  const auto deque_h = pushLatency(
      deque, [](auto& q, const Sample& v) { return q.tryPush(v); },
      [](auto& q, Sample* out) { return q.tryPop(out); }, kPushes);
  printLatency("SpscRing::tryPush", ring_h);
  printLatency("mutex + deque push", deque_h);
  if (ring_h.percentileNs(0.999) > 0 && ring_h.maxNs() > 0) {
    std::printf("mutex / ring: p99.9 x%.1f, max x%.1f\n",
                static_cast<double>(deque_h.percentileNs(0.999)) /
                    static_cast<double>(ring_h.percentileNs(0.999)),
                static_cast<double>(deque_h.maxNs()) / static_cast<double>(ring_h.maxNs()));
  }
  benchmark::Shutdown();
  return 0;
}
