// Service transfers (spec 4.1): the receiver takes only requests addressed to its node, the
// node answers on the requester's transfer id and priority, bounded per poll, deferred or not.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/mock/mock_can_bus.hpp"

namespace ssl::hal::dronecan {
namespace {

// A service of our own for the test (not a uavcan type): requests up to 40 bytes, responses
// up to 60. Its signature only seeds the multi-frame CRC.
constexpr ServiceType kEcho{200, 0x0123456789ABCDEFull, 40, 60, "test.Echo"};
constexpr std::uint8_t kServer = 10;
constexpr std::uint8_t kClient = 127;  // the GUI tool's usual id

std::vector<CanFrame> request(std::uint8_t from, std::uint8_t to, std::uint8_t tid,
                              std::uint8_t priority, const std::vector<std::uint8_t>& payload,
                              const ServiceType& type = kEcho) {
  std::array<CanFrame, 16> frames{};
  const ServiceHeader h{priority, type.id, type.signature, from, to, true, tid};
  const std::size_t n = encodeServiceTransfer(h, payload, frames, 0);
  EXPECT_GT(n, 0u);
  return {frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(n)};
}

// Answers with the request's bytes reversed and a marker; kNoResponse for an empty request,
// kDeferResponse for a request starting with 0xDE.
struct Echo final : ServiceHandler {
  std::vector<ServiceCall> calls;
  std::size_t onRequest(const RxTransfer& request, const ServiceCall& call,
                        std::span<std::uint8_t> response) override {
    calls.push_back(call);
    if (request.payload.empty()) return kNoResponse;
    if (request.payload[0] == 0xDE) return kDeferResponse;
    std::size_t n = 0;
    response[n++] = 0xEC;
    for (std::size_t i = request.payload.size(); i-- > 0;) response[n++] = request.payload[i];
    return n;
  }
};

TEST(ServiceTransfers, TheReceiverTakesOnlyRequestsForItsNodeAndTypes) {
  TransferReceiver rx;
  ASSERT_TRUE(rx.acceptRequests(kEcho));
  RxTransfer out;
  const auto frames = request(kClient, kServer, 3, 30, {1, 2, 3});
  ASSERT_EQ(frames.size(), 1u);
  // No local node id yet: nothing addressed is ours.
  EXPECT_FALSE(rx.push(frames[0], out));
  EXPECT_EQ(rx.counters().ignored_service, 1u);
  rx.setLocalNodeId(kServer);
  ASSERT_TRUE(rx.push(frames[0], out));
  EXPECT_EQ(out.kind, TransferKind::kRequest);
  EXPECT_EQ(out.data_type_id, kEcho.id);
  EXPECT_EQ(out.source_node_id, kClient);
  EXPECT_EQ(out.destination_node_id, kServer);
  EXPECT_EQ(out.transfer_id, 3);
  EXPECT_EQ(out.priority, 30);
  EXPECT_EQ(std::vector<std::uint8_t>(out.payload.begin(), out.payload.end()),
            (std::vector<std::uint8_t>{1, 2, 3}));
  // Another node's request, a response (we accepted requests only), an unknown service.
  EXPECT_FALSE(rx.push(request(kClient, 11, 4, 30, {1})[0], out));
  std::array<CanFrame, 4> resp{};
  ASSERT_EQ(encodeServiceTransfer({30, kEcho.id, kEcho.signature, kClient, kServer, false, 5},
                                  std::vector<std::uint8_t>{9}, resp),
            1u);
  EXPECT_FALSE(rx.push(resp[0], out));
  EXPECT_FALSE(rx.push(request(kClient, kServer, 6, 30, {1}, {201, 1, 8, 8, "x"})[0], out));
  EXPECT_EQ(rx.counters().ignored_service, 4u);
  // A message with the service's id is still a message: not accepted, another counter.
  EXPECT_FALSE(rx.push(CanFrame::extended(messageCanId(30, kEcho.id, kClient), {0xC0}), out));
  EXPECT_EQ(rx.counters().ignored_type, 1u);
}

TEST(ServiceTransfers, MultiFrameRequestsAndLengthLimitsPerDirection) {
  TransferReceiver rx;
  rx.setLocalNodeId(kServer);
  ASSERT_TRUE(rx.acceptRequests(kEcho));
  std::vector<std::uint8_t> payload(40);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  RxTransfer out;
  int delivered = 0;
  for (const CanFrame& f : request(kClient, kServer, 0, 16, payload)) delivered += rx.push(f, out);
  ASSERT_EQ(delivered, 1);
  EXPECT_EQ(std::vector<std::uint8_t>(out.payload.begin(), out.payload.end()), payload);
  // One byte over the request's maximum is refused, though the response may be longer.
  payload.push_back(0);
  for (const CanFrame& f : request(kClient, kServer, 1, 16, payload)) delivered += rx.push(f, out);
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(rx.counters().too_long, 1u);
  // A service whose request could not be held is refused at set-up.
  EXPECT_FALSE(rx.acceptRequests({202, 1, TransferReceiver::kMaxPayloadBytes + 1, 1, "big"}));
}

TEST(ServiceTransfers, TheNodeAnswersOnTheRequestersTransferIdAndPriority) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = kServer});
  Echo echo;
  ASSERT_TRUE(node.serve(kEcho, echo));
  EXPECT_FALSE(node.serve(kEcho, echo));  // one handler per type
  // 20 bytes: a two-frame request; the 21-byte response takes four frames.
  std::vector<std::uint8_t> payload(20);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i + 1);
  for (const CanFrame& f : request(kClient, kServer, 17, 24, payload)) bus.queueRx(f);
  (void)node.poll(0);
  ASSERT_EQ(echo.calls.size(), 1u);
  EXPECT_EQ(echo.calls[0].client_node_id, kClient);

  // The client's view: its receiver takes responses addressed to it.
  TransferReceiver client;
  client.setLocalNodeId(kClient);
  ASSERT_TRUE(client.acceptResponses(kEcho));
  RxTransfer out;
  int responses = 0;
  for (const CanFrame& f : bus.sent()) {
    const CanIdFields id = parseCanId(f.id);
    if (id.kind == TransferKind::kMessage) continue;  // the heartbeat
    EXPECT_EQ(id.kind, TransferKind::kResponse);
    EXPECT_EQ(id.priority, 24);
    EXPECT_EQ(id.source_node_id, kServer);
    EXPECT_EQ(id.destination_node_id, kClient);
    EXPECT_EQ(TailByte::parse(f.data[f.dlc - 1]).transfer_id, 17);
    responses += client.push(f, out);
  }
  ASSERT_EQ(responses, 1);
  ASSERT_EQ(out.payload.size(), 21u);
  EXPECT_EQ(out.payload[0], 0xEC);
  EXPECT_EQ(out.payload[1], 20);
  EXPECT_EQ(out.payload[20], 1);
  EXPECT_EQ(node.counters().responses_sent, 1u);
}

TEST(ServiceTransfers, WorkPerPollIsBoundedAndMalformedRequestsAreCounted) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = kServer, .max_requests_per_poll = 2});
  Echo echo;
  ASSERT_TRUE(node.serve(kEcho, echo));
  // Five clients ask at once: two are served in this period, three dropped (they retry).
  for (std::uint8_t c = 1; c <= 5; ++c) {
    for (const CanFrame& f : request(c, kServer, 0, 20, {c})) bus.queueRx(f);
  }
  (void)node.poll(0);
  EXPECT_EQ(echo.calls.size(), 2u);
  EXPECT_EQ(node.counters().requests_dropped, 3u);
  EXPECT_EQ(node.counters().responses_sent, 2u);
  // An empty request is malformed for this handler: no response, counted.
  for (const CanFrame& f : request(1, kServer, 1, 20, {})) bus.queueRx(f);
  (void)node.poll(0);
  EXPECT_EQ(node.counters().requests_malformed, 1u);
  EXPECT_EQ(node.counters().responses_sent, 2u);
}

TEST(ServiceTransfers, ADeferredRequestIsAnsweredLaterWithItsCall) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = kServer});
  Echo echo;
  ASSERT_TRUE(node.serve(kEcho, echo));
  for (const CanFrame& f : request(kClient, kServer, 9, 12, {0xDE, 1})) bus.queueRx(f);
  (void)node.poll(0);
  ASSERT_EQ(echo.calls.size(), 1u);
  EXPECT_EQ(node.counters().responses_sent, 0u);
  bus.clearSent();
  const std::array<std::uint8_t, 1> ok{1};
  ASSERT_EQ(node.respond(kEcho, echo.calls[0], ok, 5'000'000), IoResult::kOk);
  ASSERT_EQ(bus.sent().size(), 1u);
  const CanFrame& f = bus.sent()[0];
  EXPECT_EQ(f.id, serviceCanId(12, kEcho.id, false, kClient, kServer));
  EXPECT_EQ(TailByte::parse(f.data[f.dlc - 1]).transfer_id, 9);
  // A response longer than the node can send is an error, not a truncation.
  const std::vector<std::uint8_t> too_long(DroneCanNode::kMaxResponseBytes + 1);
  EXPECT_EQ(node.respond(kEcho, echo.calls[0], too_long, 0), IoResult::kError);
  EXPECT_EQ(node.counters().response_errors, 1u);
}

}  // namespace
}  // namespace ssl::hal::dronecan
