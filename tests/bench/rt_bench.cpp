// rt-bench: push+pop throughput of SpscRing and TripleBuffer against a mutex + std::deque
// baseline measured in the same run (ratios survive a noisy or different machine).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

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

void BM_SpscRing_SameThread(benchmark::State& state) {
  static ssl::rt::SpscRing<Sample, kCapacity> ring;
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
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const auto it = r.counters.find("items_per_second");
      if (it != r.counters.end()) rate_[r.benchmark_name()] = it->second.value;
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
  benchmark::Shutdown();
  return 0;
}
