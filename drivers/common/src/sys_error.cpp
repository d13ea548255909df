// errnoText / errnoName on glibc's thread-safe strerrorname_np / strerrordesc_np.
#include "drivers/sys_error.hpp"

#include <cstring>

namespace ssl::drivers {

const char* errnoName(int error) { return ::strerrorname_np(error); }

std::string errnoText(int error) {
  const char* name = ::strerrorname_np(error);
  const char* desc = ::strerrordesc_np(error);
  if (name == nullptr || desc == nullptr) return "errno " + std::to_string(error);
  return std::string(name) + " (" + desc + ")";
}

}  // namespace ssl::drivers
