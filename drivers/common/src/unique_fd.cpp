// UniqueFd: close() in one place.
#include "drivers/unique_fd.hpp"

#include <unistd.h>

namespace ssl::drivers {

void UniqueFd::reset(int fd) {
  // close() is not retried on EINTR: on Linux the descriptor is released either way, and a
  // retry could close a descriptor another thread has just been given.
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

}  // namespace ssl::drivers
