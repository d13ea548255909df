// Fuzz target: the DroneCAN message decoders (every type the vehicle receives or sends).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"

namespace {

namespace dc = ssl::hal::dronecan;

// Whatever decode() accepts, encode() can write again within the type's maximum length, and
// from then on the bytes are a fixed point: decode(encode(m)) re-encodes to the same bytes.
// (The first pass may change the bytes: padding and void bits are zeroed, NaN payloads
// canonicalised, out-of-range values saturated.)
template <typename Msg>
void roundTrip(std::span<const std::uint8_t> payload) {
  Msg m;
  if (!Msg::decode(payload, m)) return;
  std::array<std::uint8_t, 256> first{};
  const std::size_t n1 = m.encode(first);
  FUZZ_CHECK(n1 != dc::kEncodeError);
  FUZZ_CHECK(n1 <= Msg::kType.max_payload_bytes);
  Msg again;
  FUZZ_CHECK(Msg::decode(std::span<const std::uint8_t>(first.data(), n1), again));
  std::array<std::uint8_t, 256> second{};
  const std::size_t n2 = again.encode(second);
  FUZZ_CHECK(n2 == n1);
  for (std::size_t i = 0; i < n1; ++i) FUZZ_CHECK(first[i] == second[i]);
}

}  // namespace

// The payload is handed to every decoder: most refuse it (length), the rest must agree with
// their encoder.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> payload(data, size);
  roundTrip<dc::msg::AhrsSolution>(payload);
  roundTrip<dc::msg::RawImu>(payload);
  roundTrip<dc::msg::EscStatus>(payload);
  roundTrip<dc::msg::RawCommand>(payload);
  roundTrip<dc::msg::NodeStatus>(payload);
  roundTrip<dc::msg::KeyValue>(payload);
  roundTrip<dc::msg::StaticPressure>(payload);
  roundTrip<dc::msg::StaticTemperature>(payload);
  return 0;
}
