// HelperPool: every work item runs exactly once per job, whoever runs it, with or without
// helpers, and a job's items are all done when run() returns (also under ThreadSanitizer:
// label tsan).
#include "auv_homing/helper_pool.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>
#include <vector>

namespace ssl::auv_homing {
namespace {

// Each item adds its job's stamp to its own slot; with a plain int per slot, two threads
// running one item, or an item running after run() returned, is a data race (TSan) and a
// wrong sum.
struct Job {
  std::array<int, 64> hits{};
  int stamp = 0;
  static void run(void* ctx, int i) {
    auto* j = static_cast<Job*>(ctx);
    j->hits[static_cast<std::size_t>(i)] += j->stamp;
  }
};

void expectEachOnce(HelperPool& pool, int jobs, int n) {
  Job job;
  for (int k = 1; k <= jobs; ++k) {
    job.stamp = k;
    pool.run(n, &Job::run, &job);
    const int expected = k * (k + 1) / 2;  // 1 + 2 + ... + k
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(job.hits[static_cast<std::size_t>(i)], expected) << "job " << k << " item " << i;
    }
  }
}

TEST(HelperPool, WithoutHelpersTheCallerRunsEveryItem) {
  HelperPool pool;
  EXPECT_EQ(pool.serving(), 0);
  expectEachOnce(pool, 20, 8);
  EXPECT_EQ(pool.helped(), 0U);
}

TEST(HelperPool, AnEmptyJobReturnsAtOnce) {
  HelperPool pool;
  Job job;
  job.stamp = 1;
  pool.run(0, &Job::run, &job);
  for (int h : job.hits) EXPECT_EQ(h, 0);
}

class HelperPoolThreads : public ::testing::TestWithParam<int> {};

// Many short jobs with 1-3 helpers: the helpers wake for some, sleep through others, are
// late for some (the caller has done everything): each item still runs once per job.
TEST_P(HelperPoolThreads, EveryItemRunsOncePerJob) {
  HelperPool pool;
  std::atomic<bool> stop{false};
  std::vector<std::thread> helpers;
  for (int i = 0; i < GetParam(); ++i) helpers.emplace_back([&] { pool.serve(stop); });
  while (pool.serving() < GetParam()) std::this_thread::yield();
  expectEachOnce(pool, 3000, 8);
  expectEachOnce(pool, 200, 64);
  stop.store(true);
  for (std::thread& t : helpers) t.join();
  EXPECT_EQ(pool.serving(), 0);
  // Not asserted that helpers took items (a loaded machine may never run them in time);
  // printed, to see that they do.
  std::printf("[helper_pool] %d helper(s): %llu of %d items done by helpers\n", GetParam(),
              static_cast<unsigned long long>(pool.helped()), 3000 * 8 + 200 * 64);
}

INSTANTIATE_TEST_SUITE_P(Helpers, HelperPoolThreads, ::testing::Values(1, 2, 3));

// Items that take a while (so that the helper, once awake, takes some): still once each.
TEST(HelperPool, SlowItemsAreSharedAndRunOnce) {
  HelperPool pool;
  std::atomic<bool> stop{false};
  std::thread helper([&] { pool.serve(stop); });
  while (pool.serving() < 1) std::this_thread::yield();
  struct Slow {
    std::array<int, 8> hits{};
    static void run(void* ctx, int i) {
      auto* s = static_cast<Slow*>(ctx);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      ++s->hits[static_cast<std::size_t>(i)];
    }
  } slow;
  for (int k = 0; k < 50; ++k) pool.run(8, &Slow::run, &slow);
  stop.store(true);
  helper.join();
  for (int h : slow.hits) EXPECT_EQ(h, 50);
  // 400 items of 0.5 ms each, the caller sleeping in each: the helper gets to run.
  EXPECT_GT(pool.helped(), 0U);
}

}  // namespace
}  // namespace ssl::auv_homing
