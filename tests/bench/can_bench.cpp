// can-bench: DroneCAN encode + send of esc.RawCommand on the mock bus, and reassembly.
#include <benchmark/benchmark.h>

#include <array>
#include <cstring>

#include "hal/clock.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "hal/vehicle/thrusters.hpp"

namespace {

using namespace ssl::hal;
using namespace ssl::hal::dronecan;

msg::RawCommand command(std::size_t n) {
  msg::RawCommand rc;
  rc.count = n;
  for (std::size_t i = 0; i < n; ++i) rc.cmd[i] = static_cast<std::int16_t>(1000 * i - 3000);
  return rc;
}

// Serialization + transfer framing + MockCanBus::send (a vector push_back into reserved
// memory: the floor of what a send can cost; SocketCAN adds a syscall per frame).
void BM_RawCommandEncodeSend(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ManualClock clock;
  mock::MockCanBus bus(clock, 16, 1 << 16);
  DroneCanNode node(bus, {.node_id = 10});
  const msg::RawCommand rc = command(n);
  for (auto _ : state) {
    benchmark::DoNotOptimize(node.publish(rc, 8, 0));
    if (bus.sent().size() > (1 << 16) - 8) bus.clearSent();
  }
  state.counters["frames"] = static_cast<double>(framesForPayload((14 * n + 7) / 8));
}
BENCHMARK(BM_RawCommandEncodeSend)->Arg(4)->Arg(6)->Arg(8);

// The same through Thrusters (limiter, float -> int14, schedule check) at every call.
void BM_ThrustersPollSend(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  ManualClock clock;
  mock::MockCanBus bus(clock, 16, 1 << 16);
  DroneCanNode node(bus, {.node_id = 10});
  Thrusters th(node, {.count = n, .rate_hz = 200.0});
  th.arm();
  std::array<float, 8> sp{0.1f, -0.2f, 0.3f, -0.4f, 0.5f, -0.6f, 0.7f, -0.8f};
  std::int64_t t = 0;
  for (auto _ : state) {
    th.setCommand(sp, t);
    th.poll(t);  // every call is a send slot: t advances by the 5 ms period
    t += 5'000'000;
    if (bus.sent().size() > (1 << 16) - 8) bus.clearSent();
  }
}
BENCHMARK(BM_ThrustersPollSend)->Arg(4)->Arg(8);

// Reassembly of an 8-thruster command (3 frames, CRC check) by the receiver.
void BM_ReceiveRawCommand8(benchmark::State& state) {
  TransferReceiver rx;
  rx.accept(msg::RawCommand::kType);
  std::array<std::uint8_t, 64> payload{};
  const std::size_t len = command(8).encode(payload);
  std::array<std::array<CanFrame, 3>, 32> transfers{};
  for (std::uint8_t tid = 0; tid < 32; ++tid) {
    encodeTransfer({8, 1030, msg::RawCommand::kType.signature, 10, tid}, {payload.data(), len},
                   transfers[tid]);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    RxTransfer t;
    for (const CanFrame& f : transfers[k]) benchmark::DoNotOptimize(rx.push(f, t));
    k = (k + 1) % 32;
  }
}
BENCHMARK(BM_ReceiveRawCommand8);

// Baseline: copying the three frames of one transfer, for the ratio.
void BM_CopyThreeFrames(benchmark::State& state) {
  std::array<CanFrame, 3> a{};
  std::array<CanFrame, 3> b{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(a);
    std::memcpy(b.data(), a.data(), sizeof(a));
    benchmark::DoNotOptimize(b);
  }
}
BENCHMARK(BM_CopyThreeFrames);

}  // namespace
BENCHMARK_MAIN();
