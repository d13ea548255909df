// Real-time set-up of the process and its threads: scheduling, CPU affinity, locked memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "auv_homing/thread_policy.hpp"
#include "base/result.hpp"

namespace ssl::auv_homing {

// Applies `policy` to the calling thread: its name (pthread_setname_np), then its CPU
// affinity (pthread_setaffinity_np; -1 leaves it alone), then its scheduling policy and
// priority (pthread_setschedparam). Every part is attempted even when an earlier one failed;
// the Status lists what could not be done and why, e.g.
//   "SCHED_FIFO 80 for 'vision' refused (EPERM): RLIMIT_RTPRIO is 0 and the process lacks
//    CAP_SYS_NICE; run with CAP_SYS_NICE or LimitRTPRIO=80 (systemd) / ulimit -r 80"
//   "CPU 3 for 'vision' refused (EINVAL): CPUs available to the process: 0-1"
// so the service can log it and carry on (unless threads.require_rt). A failed name is not an
// error (names are cosmetic). Not for the loop: it allocates (messages) and makes system calls.
Status applyThreadPolicy(const ThreadPolicy& policy);

// mlockall(MCL_CURRENT | MCL_FUTURE): every page of the process, present and future, stays in
// RAM (no page fault on the real-time path after start-up). The error says why it failed and
// what would let it succeed, e.g. "mlockall refused (ENOMEM): RLIMIT_MEMLOCK is 8 MiB, the
// process maps 212 MiB; run with CAP_IPC_LOCK or LimitMEMLOCK=infinity (systemd) / ulimit -l
// unlimited". Success is checked with the kernel (VmLck in /proc/self/status): a sanitizer
// build's mlockall is a no-op that reports success, and says so here.
Status lockMemory();

// glibc's allocator for a process whose memory is locked: freed memory stays with the
// process (no trimming of the heap top, M_TRIM_THRESHOLD -1) and large blocks come from the
// heap, not from their own mmap (M_MMAP_MAX 0), so that memory once faulted in and locked at
// start-up is reused instead of handed back and faulted in again on a later allocation (a
// page fault and a fresh lock on whatever thread allocates); and one arena (M_ARENA_MAX 1):
// each thread's own arena reserves 64 MiB, which MCL_FUTURE counts against RLIMIT_MEMLOCK,
// and the service's threads allocate only at start-up, so they have nothing to contend for.
// Call before lockMemory().
Status configureAllocatorForLockedMemory();

// The stack size of every thread created from now on (std::thread included:
// pthread_setattr_default_np). glibc's default is RLIMIT_STACK, 8 MiB: under mlockall every
// thread's whole stack is faulted in and locked, 8 MiB of RAM per thread for a few KiB used.
inline constexpr std::size_t kServiceThreadStackBytes = 512 * 1024;
Status setThreadStackSize(std::size_t bytes);

// The kernel's VmLck of this process in bytes (locked memory), or nullopt if unknown. It
// counts locked mappings whole, resident or not (a malloc arena's reserve, a stack's guard):
// lockedResidentBytes() is the RAM they hold.
std::optional<std::uint64_t> lockedBytes();
// The locked pages actually in RAM (the "Locked:" line of /proc/self/smaps_rollup).
std::optional<std::uint64_t> lockedResidentBytes();

// munlockall() (tests; a service keeps its memory locked until it exits).
Status unlockMemory();

}  // namespace ssl::auv_homing
