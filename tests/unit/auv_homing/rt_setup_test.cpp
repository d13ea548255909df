// Tests of the real-time set-up: what is really applied when permitted, and the messages when not.
#include "auv_homing/rt_setup.hpp"

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

namespace ssl::auv_homing {
namespace {

// What the calling thread's scheduling really is.
struct Observed {
  int policy = -1;
  int priority = -1;
  int cpus = 0;
  bool on_cpu0 = false;
  std::string name;
};

Observed observe() {
  Observed o;
  sched_param p{};
  o.policy = ::sched_getscheduler(0);  // 0: the calling thread (Linux: a thread is a task)
  ::sched_getparam(0, &p);
  o.priority = p.sched_priority;
  cpu_set_t set;
  CPU_ZERO(&set);
  ::pthread_getaffinity_np(::pthread_self(), sizeof(set), &set);
  o.cpus = CPU_COUNT(&set);
  o.on_cpu0 = CPU_ISSET(0, &set);
  std::array<char, 16> name{};
  ::pthread_getname_np(::pthread_self(), name.data(), name.size());
  o.name = name.data();
  return o;
}

// Runs `fn` in a fresh thread (so the test's own thread keeps its policy).
template <typename Fn>
void inThread(Fn fn) {
  std::thread t(fn);
  t.join();
}

// This machine may or may not allow SCHED_FIFO (root in a container, a desktop user...): both
// outcomes are checked for what they must mean.
TEST(RtSetup, FifoIsAppliedOrRefusedWithTheReason) {
  inThread([] {
    const Observed before = observe();
    const Status s = applyThreadPolicy({"rt-test", SchedPolicy::kFifo, 10, 0});
    const Observed after = observe();
    EXPECT_EQ(after.name, "rt-test");
    std::cout << "[rt_setup] SCHED_FIFO 10 on CPU 0: " << (s.ok() ? "applied" : s.error().message)
              << "\n";
    if (s.ok()) {
      EXPECT_EQ(after.policy, SCHED_FIFO);
      EXPECT_EQ(after.priority, 10);
      EXPECT_EQ(after.cpus, 1);
      EXPECT_TRUE(after.on_cpu0);
      // Back to normal: always permitted.
      EXPECT_TRUE(applyThreadPolicy({"rt-test", SchedPolicy::kOther, 0, -1}).ok());
      EXPECT_EQ(observe().policy, SCHED_OTHER);
    } else {
      const std::string& m = s.error().message;
      EXPECT_NE(m.find("SCHED_FIFO 10 for 'rt-test' refused ("), std::string::npos) << m;
      EXPECT_EQ(after.policy, before.policy) << m;
      // Pinning to CPU 0 needs no privilege: it succeeded even though FIFO did not.
      EXPECT_EQ(m.find("CPU 0"), std::string::npos) << m;
      EXPECT_TRUE(after.on_cpu0);
      EXPECT_EQ(after.cpus, 1);
    }
  });
}

TEST(RtSetup, OtherWithPriorityZeroAlwaysWorks) {
  inThread([] {
    const Status s = applyThreadPolicy({"telemetry", SchedPolicy::kOther, 0, -1});
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(observe().policy, SCHED_OTHER);
    EXPECT_EQ(observe().name, "telemetry");
  });
}

TEST(RtSetup, LongNamesAreCutToWhatTheKernelKeeps) {
  inThread([] {
    EXPECT_TRUE(applyThreadPolicy({"a-very-long-thread-name", SchedPolicy::kOther, 0, -1}).ok());
    EXPECT_EQ(observe().name, "a-very-long-thr");
  });
}

TEST(RtSetup, PrioritiesOutOfRangeAreRefusedWithTheRange) {
  inThread([] {
    Status s = applyThreadPolicy({"vision", SchedPolicy::kFifo, 0, -1});
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message,
              "SCHED_FIFO 0 for 'vision' refused: the priority must be in 1..99");
    s = applyThreadPolicy({"vision", SchedPolicy::kOther, 5, -1});
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message,
              "SCHED_OTHER 5 for 'vision' refused: the priority must be in 0..0");
    EXPECT_EQ(observe().policy, SCHED_OTHER);
  });
}

TEST(RtSetup, AMissingCpuIsRefusedWithTheCpusThereAre) {
  inThread([] {
    cpu_set_t before;
    CPU_ZERO(&before);
    ::pthread_getaffinity_np(::pthread_self(), sizeof(before), &before);
    const int missing = CPU_SETSIZE - 1;  // no test machine has 1024 CPUs
    const Status s = applyThreadPolicy({"can", SchedPolicy::kOther, 0, missing});
    ASSERT_FALSE(s.ok());
    const std::string& m = s.error().message;
    EXPECT_NE(m.find("CPU 1023 for 'can' refused (EINVAL): CPUs available to the process: "),
              std::string::npos)
        << m;
    // The list names CPU 0 (every machine has it).
    EXPECT_NE(m.find(": 0"), std::string::npos) << m;
    cpu_set_t after;
    CPU_ZERO(&after);
    ::pthread_getaffinity_np(::pthread_self(), sizeof(after), &after);
    EXPECT_TRUE(CPU_EQUAL(&before, &after));
    // Out of any CPU set: refused before asking the kernel.
    const Status far = applyThreadPolicy({"can", SchedPolicy::kOther, 0, 5000});
    ASSERT_FALSE(far.ok());
    EXPECT_NE(far.error().message.find("must be -1 (any) or 0..1023"), std::string::npos);
  });
}

TEST(RtSetup, EveryPartIsTriedAndEveryFailureReported) {
  inThread([] {
    const Status s = applyThreadPolicy({"tracker", SchedPolicy::kFifo, 100, CPU_SETSIZE - 1});
    ASSERT_FALSE(s.ok());
    const std::string& m = s.error().message;
    EXPECT_NE(m.find("CPU 1023 for 'tracker' refused (EINVAL)"), std::string::npos) << m;
    EXPECT_NE(m.find("; SCHED_FIFO 100 for 'tracker' refused: the priority must be in 1..99"),
              std::string::npos)
        << m;
  });
}

// The unprivileged case, made certain whoever runs the test: a child process drops every
// capability and lowers RLIMIT_RTPRIO and RLIMIT_MEMLOCK (always permitted), then asks for
// SCHED_FIFO and mlockall. It reports through a pipe.
std::string runUnprivileged(bool lock_memory) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    rlimit zero{0, 0};
    ::setrlimit(RLIMIT_RTPRIO, &zero);
    rlimit small{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_MEMLOCK, &small);
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
    std::string out;
    if (::syscall(SYS_capset, &header, data) != 0) {
      out = "capset failed";
    } else {
      const Status s =
          lock_memory ? lockMemory() : applyThreadPolicy({"vision", SchedPolicy::kFifo, 80, -1});
      out = s.ok() ? "OK" : s.error().message;
      if (!lock_memory) out += ::sched_getscheduler(0) == SCHED_OTHER ? " [other]" : " [changed]";
    }
    (void)!::write(fds[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string got;
  char buf[512];
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf, sizeof(buf))) > 0) got.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return got;
}

TEST(RtSetup, UnprivilegedFifoSaysWhatWouldAllowIt) {
  const std::string m = runUnprivileged(false);
  EXPECT_EQ(m,
            "SCHED_FIFO 80 for 'vision' refused (EPERM): RLIMIT_RTPRIO is 0 and CAP_SYS_NICE is "
            "not in effect; run with CAP_SYS_NICE or LimitRTPRIO=80 (systemd) / ulimit -r 80 "
            "[other]");
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizer runtime's mlockall does nothing
#else
constexpr bool kSanitized = false;
#endif

const char* const kNoOpLock =
    "mlockall reported success but the kernel shows nothing locked (VmLck: 0 kB): a sanitizer "
    "build (ASan, TSan) makes mlockall a no-op";

TEST(RtSetup, UnprivilegedMlockallSaysWhatWouldAllowIt) {
  const std::string m = runUnprivileged(true);
  std::cout << "[rt_setup] unprivileged: " << m << "\n";
  if (kSanitized) {
    EXPECT_EQ(m, kNoOpLock);
    return;
  }
  // 64 KiB is far below what any process maps: ENOMEM (EPERM on kernels that say so).
  EXPECT_EQ(m.rfind("mlockall refused (E", 0), 0U) << m;
  EXPECT_NE(m.find("RLIMIT_MEMLOCK is 64 KiB, the process maps "), std::string::npos) << m;
  EXPECT_NE(m.find("CAP_IPC_LOCK is not in effect; run with CAP_IPC_LOCK or "
                   "LimitMEMLOCK=infinity (systemd) / ulimit -l unlimited"),
            std::string::npos)
      << m;
}

// VmLck of this process (kB), as the kernel reports it.
long lockedKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(RtSetup, ThreadsCreatedAfterwardsGetTheStackSizeAsked) {
  ASSERT_TRUE(setThreadStackSize(kServiceThreadStackBytes).ok());
  std::size_t seen = 0;
  std::thread t([&] {
    pthread_attr_t attr;
    ASSERT_EQ(pthread_getattr_np(pthread_self(), &attr), 0);
    ASSERT_EQ(pthread_attr_getstacksize(&attr, &seen), 0);
    pthread_attr_destroy(&attr);
  });
  t.join();
  EXPECT_EQ(seen, kServiceThreadStackBytes);
  EXPECT_FALSE(setThreadStackSize(1).ok()) << "below PTHREAD_STACK_MIN: refused, with the size";
  ASSERT_TRUE(setThreadStackSize(8 * 1024 * 1024).ok());  // glibc's default, for the others
}

TEST(RtSetup, LockMemoryLocksOrSaysWhy) {
  // The sanitizers' allocators are not glibc's: their mallopt refuses, and says why.
  const Status allocator = configureAllocatorForLockedMemory();
  EXPECT_EQ(allocator.ok(), !kSanitized) << (allocator.ok() ? "" : allocator.error().message);
  const Status s = lockMemory();
  std::cout << "[rt_setup] mlockall: " << (s.ok() ? "locked" : s.error().message) << "\n";
  if (s.ok()) {
    EXPECT_GT(lockedKb(), 0);
    ASSERT_TRUE(lockedBytes().has_value());
    EXPECT_EQ(*lockedBytes() / 1024, static_cast<std::uint64_t>(lockedKb()));
    ASSERT_TRUE(unlockMemory().ok());
    EXPECT_EQ(lockedKb(), 0);
  } else {
    if (kSanitized) {
      EXPECT_EQ(s.error().message, kNoOpLock);
    } else {
      EXPECT_EQ(s.error().message.rfind("mlockall refused (", 0), 0U) << s.error().message;
    }
    EXPECT_EQ(lockedKb(), 0);
  }
}

}  // namespace
}  // namespace ssl::auv_homing
