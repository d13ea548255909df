// Fuzz target: the configuration loaders (service, controller, target, sim vehicle and world).
#include <cstddef>
#include <cstdint>
#include <string>

#include "config/controller_yaml.hpp"
#include "config/service_config.hpp"
#include "config/target_yaml.hpp"
#include "fuzz_check.hpp"
#include "sim_io/sim_yaml.hpp"

namespace {

const std::string kName = "fuzz.yaml";

// Every error is "fuzz.yaml:LINE: ..." (or "fuzz.yaml: ..."): it names the file, whatever
// the bytes, including errors of the files it refers to (which are wrapped, not replaced).
template <typename R>
void checkError(const R& r) {
  if (r.ok()) return;
  FUZZ_CHECK(r.error().message.rfind(kName + ":", 0) == 0);
}

}  // namespace

// The same text goes to each loader: the seeds are the repository's files of every kind, and
// a mutation of one kind of file is a (mostly refused) input for the others. Relative paths
// resolve where the repository's own files are, so the seeds load the files they name.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  checkError(ssl::config::parseServiceConfig(text, kName, SSL_SOURCE_DIR "/config"));
  checkError(ssl::config::parseControllerYaml(text, kName));
  checkError(ssl::config::parseTargetYaml(text, kName));
  checkError(ssl::sim_io::parseVehicleYaml(text, kName));
  checkError(ssl::sim_io::parseWorldYaml(text, kName, SSL_SOURCE_DIR "/sim/config"));
  return 0;
}
