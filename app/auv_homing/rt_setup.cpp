// Scheduling policy, CPU affinity and memory locking of the service, with errors that say why.
#include "auv_homing/rt_setup.hpp"

#include <linux/capability.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "drivers/sys_error.hpp"

namespace ssl::auv_homing {

namespace {

std::string errName(int error) {
  const char* name = drivers::errnoName(error);
  return name != nullptr ? name : "errno " + std::to_string(error);
}

// Whether `cap` is in the calling thread's effective set (capget; no libcap needed).
bool hasCapability(int cap) {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (::syscall(SYS_capget, &header, data) != 0) return false;
  const auto word = static_cast<unsigned>(cap) / 32U;
  const auto bit = static_cast<unsigned>(cap) % 32U;
  return word < _LINUX_CAPABILITY_U32S_3 && (data[word].effective & (1U << bit)) != 0;
}

std::string limitText(rlim_t value) {
  return value == RLIM_INFINITY ? "unlimited" : std::to_string(value);
}

// "64 KiB", "8 MiB" (rounded down), "unlimited".
std::string bytesText(std::uint64_t bytes) {
  if (bytes == RLIM_INFINITY) return "unlimited";
  constexpr std::uint64_t kKiB = 1024;
  if (bytes >= kKiB * kKiB) return std::to_string(bytes / (kKiB * kKiB)) + " MiB";
  if (bytes >= kKiB) return std::to_string(bytes / kKiB) + " KiB";
  return std::to_string(bytes) + " bytes";
}

// "0-1,4" for a CPU set.
std::string cpuListText(const cpu_set_t& set) {
  std::string out;
  int run_start = -1;
  for (int cpu = 0; cpu <= CPU_SETSIZE; ++cpu) {
    const bool in = cpu < CPU_SETSIZE && CPU_ISSET(cpu, &set);
    if (in && run_start < 0) run_start = cpu;
    if (!in && run_start >= 0) {
      if (!out.empty()) out += ",";
      out += std::to_string(run_start);
      if (cpu - 1 > run_start) out += "-" + std::to_string(cpu - 1);
      run_start = -1;
    }
  }
  return out.empty() ? "none" : out;
}

std::string affinityProblem(const ThreadPolicy& policy) {
  const std::string who = "CPU " + std::to_string(policy.cpu) + " for '" + policy.name + "'";
  if (policy.cpu < -1 || policy.cpu >= CPU_SETSIZE) {
    return who + " refused: must be -1 (any) or 0.." + std::to_string(CPU_SETSIZE - 1);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(policy.cpu), &set);
  const int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set);
  if (rc == 0) return {};
  std::string why = who + " refused (" + errName(rc) + ")";
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof(allowed), &allowed) == 0) {
    why += ": CPUs available to the process: " + cpuListText(allowed);
  } else {
    why += ": " + drivers::errnoText(rc);
  }
  return why;
}

std::string schedulingProblem(const ThreadPolicy& policy) {
  const int native = policy.sched == SchedPolicy::kFifo ? SCHED_FIFO : SCHED_OTHER;
  const std::string who =
      std::string(policy.sched == SchedPolicy::kFifo ? "SCHED_FIFO " : "SCHED_OTHER ") +
      std::to_string(policy.priority) + " for '" + policy.name + "'";
  const int lo = ::sched_get_priority_min(native);
  const int hi = ::sched_get_priority_max(native);
  if (policy.priority < lo || policy.priority > hi) {
    return who + " refused: the priority must be in " + std::to_string(lo) + ".." +
           std::to_string(hi);
  }
  sched_param param{};
  param.sched_priority = policy.priority;
  const int rc = ::pthread_setschedparam(::pthread_self(), native, &param);
  if (rc == 0) return {};
  std::string why = who + " refused (" + errName(rc) + ")";
  if (rc == EPERM) {
    rlimit rt{};
    ::getrlimit(RLIMIT_RTPRIO, &rt);
    const bool nice_cap = hasCapability(CAP_SYS_NICE);
    const std::string prio = std::to_string(policy.priority);
    const bool limit_too_low =
        rt.rlim_cur != RLIM_INFINITY && rt.rlim_cur < static_cast<rlim_t>(policy.priority);
    if (!nice_cap && limit_too_low) {
      why += ": RLIMIT_RTPRIO is " + limitText(rt.rlim_cur) +
             " and CAP_SYS_NICE is not in effect; run with CAP_SYS_NICE or LimitRTPRIO=" + prio +
             " (systemd) / ulimit -r " + prio;
    } else {
      why += ": although " +
             std::string(nice_cap ? "CAP_SYS_NICE is in effect"
                                  : "RLIMIT_RTPRIO is " + limitText(rt.rlim_cur)) +
             "; the cgroup may have no real-time budget (CONFIG_RT_GROUP_SCHED, "
             "cpu.rt_runtime_us) or a container or seccomp policy refuses real-time scheduling";
    }
  }
  return why;
}

// A "Key:  1234 kB" line of a /proc file (status, smaps_rollup) in bytes, or nullopt if absent.
std::optional<std::uint64_t> kibField(const char* file, const char* key) {
  std::ifstream in(file);
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) return std::stoull(line.substr(prefix.size())) * 1024U;
  }
  return std::nullopt;
}

std::optional<std::uint64_t> statusBytes(const char* key) {
  return kibField("/proc/self/status", key);
}

// VmSize of the process in bytes (what mlockall(MCL_CURRENT) must lock), 0 if unknown.
std::uint64_t mappedBytes() { return statusBytes("VmSize").value_or(0); }

}  // namespace

Status applyThreadPolicy(const ThreadPolicy& policy) {
  if (!policy.name.empty()) {
    // The kernel keeps 15 characters; longer names are refused (ERANGE), so cut them.
    const std::string name = policy.name.substr(0, 15);
    (void)::pthread_setname_np(::pthread_self(), name.c_str());
  }
  std::string problems;
  if (policy.cpu != -1) problems = affinityProblem(policy);
  const std::string sched = schedulingProblem(policy);
  if (!sched.empty()) problems += (problems.empty() ? "" : "; ") + sched;
  if (problems.empty()) return Status::okStatus();
  return Error{problems};
}

Status lockMemory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    // Believe the kernel, not the return value: the sanitizers' runtimes replace mlockall
    // with a no-op that returns 0.
    if (statusBytes("VmLck").value_or(1) == 0) {
      return Error{
          "mlockall reported success but the kernel shows nothing locked (VmLck: 0 kB): a "
          "sanitizer build (ASan, TSan) makes mlockall a no-op"};
    }
    return Status::okStatus();
  }
  const int error = errno;
  rlimit lim{};
  ::getrlimit(RLIMIT_MEMLOCK, &lim);
  std::string why =
      "mlockall refused (" + errName(error) + "): RLIMIT_MEMLOCK is " + bytesText(lim.rlim_cur);
  if (const std::uint64_t mapped = mappedBytes(); mapped != 0) {
    why += ", the process maps " + bytesText(mapped);
  }
  why += hasCapability(CAP_IPC_LOCK) ? " (CAP_IPC_LOCK is in effect)"
                                     : " and CAP_IPC_LOCK is not in effect";
  why += "; run with CAP_IPC_LOCK or LimitMEMLOCK=infinity (systemd) / ulimit -l unlimited";
  return Error{why};
}

Status configureAllocatorForLockedMemory() {
  // mallopt returns 1 on success, 0 on error (and sets no errno). A sanitizer build's
  // allocator replaces glibc's, and its mallopt refuses every option: said so below.
  if (::mallopt(M_TRIM_THRESHOLD, -1) != 1) {
    return Error{
        "mallopt(M_TRIM_THRESHOLD, -1) failed: not glibc's allocator (a sanitizer build "
        "replaces it)"};
  }
  if (::mallopt(M_MMAP_MAX, 0) != 1) return Error{"mallopt(M_MMAP_MAX, 0) failed"};
  if (::mallopt(M_ARENA_MAX, 1) != 1) return Error{"mallopt(M_ARENA_MAX, 1) failed"};
  return Status::okStatus();
}

Status setThreadStackSize(std::size_t bytes) {
  pthread_attr_t attr;
  if (int e = ::pthread_attr_init(&attr); e != 0) {
    return Error{"pthread_attr_init: " + drivers::errnoText(e)};
  }
  int e = ::pthread_attr_setstacksize(&attr, bytes);
  if (e == 0) e = ::pthread_setattr_default_np(&attr);
  ::pthread_attr_destroy(&attr);
  if (e != 0) {
    return Error{"thread stack size " + std::to_string(bytes) + " B: " + drivers::errnoText(e)};
  }
  return Status::okStatus();
}

std::optional<std::uint64_t> lockedBytes() { return statusBytes("VmLck"); }

std::optional<std::uint64_t> lockedResidentBytes() {
  return kibField("/proc/self/smaps_rollup", "Locked");
}

Status unlockMemory() {
  if (::munlockall() == 0) return Status::okStatus();
  return Error{"munlockall failed: " + drivers::errnoText(errno)};
}

}  // namespace ssl::auv_homing
