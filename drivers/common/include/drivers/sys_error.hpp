// errno values as text for error messages, and the EINTR-retry helper every driver uses.
#pragma once

#include <cerrno>
#include <string>

namespace ssl::drivers {

// "ENODEV (No such device)"; "errno 4242" for a value the C library does not know.
// Thread-safe (strerror() is not); allocates, so for error reports, not the per-frame path.
[[nodiscard]] std::string errnoText(int error);

// The symbolic name alone ("ENODEV"), or nullptr when unknown. Thread-safe, no allocation.
[[nodiscard]] const char* errnoName(int error);

// Calls fn() again while it fails with EINTR (a signal is not an I/O error). fn returns the
// system call's result (-1 and errno on failure).
template <typename Fn>
auto retryOnEintr(Fn&& fn) {
  for (;;) {
    auto r = fn();
    if (r != -1 || errno != EINTR) return r;
  }
}

}  // namespace ssl::drivers
