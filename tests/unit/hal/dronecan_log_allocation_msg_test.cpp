// uavcan.protocol.debug.LogMessage and dynamic_node_id.Allocation: round trips at the limits,
// refusal of malformed payloads, byte-exact vectors from pydronecan.
//
// The reference vectors were produced with pydronecan 1.0.27 (github dronecan/pydronecan,
// run against the dronecan/DSDL definitions): fill the message object, then
// bytes_from_bits(obj._pack(tao=True)), which is what its transport sends on classic CAN.
#include <gtest/gtest.h>

#include <string>

#include "dronecan_msg_bytes.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/node_id_allocation.hpp"

namespace ssl::hal::dronecan {
namespace {

using msg::LogMessage;
using msg::NodeIdAllocation;
using test::Bytes;
using test::encoded;
using test::prefix;

TEST(LogMessageMsg, TypeFigures) {
  EXPECT_EQ(LogMessage::kType.id, 16383);
  EXPECT_EQ(LogMessage::kType.signature, 0xD654A48E0C049D75ull);  // pydronecan's
  // pydronecan's get_max_bitlen() is 983 bits, with the text's 7-bit prefix the tail drops.
  EXPECT_EQ(LogMessage::kType.max_payload_bytes, (983u - 7) / 8);
}

TEST(LogMessageMsg, MatchesPydronecan) {
  // pydronecan: level.value 2 (WARNING), source "homing", text "depth lost".
  LogMessage m;
  m.level = LogMessage::Level::kWarning;
  ASSERT_TRUE(m.setSource("homing"));
  ASSERT_TRUE(m.setText("depth lost"));
  const Bytes vector{0x46, 0x68, 0x6F, 0x6D, 0x69, 0x6E, 0x67, 0x64, 0x65,
                     0x70, 0x74, 0x68, 0x20, 0x6C, 0x6F, 0x73, 0x74};
  EXPECT_EQ(encoded(m), vector);
  // pydronecan: level 1 (INFO), source and text empty: the level and the 5-bit zero length.
  LogMessage empty;
  empty.level = LogMessage::Level::kInfo;
  EXPECT_EQ(encoded(empty), Bytes{0x20});

  LogMessage d;
  ASSERT_TRUE(LogMessage::decode(vector, d));
  EXPECT_EQ(d.level, LogMessage::Level::kWarning);
  EXPECT_EQ(d.sourceView(), "homing");
  EXPECT_EQ(d.textView(), "depth lost");
  ASSERT_TRUE(LogMessage::decode(Bytes{0x20}, d));
  EXPECT_EQ(d.level, LogMessage::Level::kInfo);
  EXPECT_EQ(d.source_length, 0u);
  EXPECT_EQ(d.text_length, 0u);
}

TEST(LogMessageMsg, LongestMatchesPydronecan) {
  // pydronecan: level 3 (ERROR), source "S" * 31, text "T" * 90: 122 bytes, 0x7F (level 3,
  // length 31), 31 x 0x53, 90 x 0x54.
  Bytes vector{0x7F};
  vector.insert(vector.end(), 31, 0x53);
  vector.insert(vector.end(), 90, 0x54);
  ASSERT_EQ(vector.size(), LogMessage::kType.max_payload_bytes);
  LogMessage m;
  m.level = LogMessage::Level::kError;
  ASSERT_TRUE(m.setSource(std::string(31, 'S')));
  ASSERT_TRUE(m.setText(std::string(90, 'T')));
  EXPECT_EQ(encoded(m), vector);
  LogMessage d;
  ASSERT_TRUE(LogMessage::decode(vector, d));
  EXPECT_EQ(d.sourceView(), std::string(31, 'S'));
  EXPECT_EQ(d.textView(), std::string(90, 'T'));
  EXPECT_EQ(test::encodeInto(d, vector.size() - 1), kEncodeError);
  // Too long: a 91-character text.
  vector.push_back(0x54);
  EXPECT_FALSE(LogMessage::decode(vector, d));
  EXPECT_LE(d.text_length, LogMessage::kMaxText);
}

TEST(LogMessageMsg, SettersTruncateButSaySo) {
  LogMessage m;
  EXPECT_FALSE(m.setText(std::string(90, 'a') + "overflow"));
  EXPECT_EQ(m.textView(), std::string(90, 'a'));
  EXPECT_FALSE(m.setSource(std::string(31, 'b') + "c"));
  EXPECT_EQ(m.sourceView(), std::string(31, 'b'));
  EXPECT_TRUE(m.setText(""));
  EXPECT_EQ(m.text_length, 0u);
  EXPECT_NE(encoded(m).size(), 0u);  // what was stored is sendable
}

TEST(LogMessageMsg, RejectsMalformedPayloadsAndSaturatesTheLevel) {
  LogMessage d;
  EXPECT_FALSE(LogMessage::decode(Bytes{}, d));
  // The source says 6 characters: cut anywhere inside them is too short.
  const Bytes vector{0x46, 0x68, 0x6F, 0x6D, 0x69, 0x6E, 0x67};
  for (std::size_t n = 1; n < vector.size(); ++n) {
    EXPECT_FALSE(LogMessage::decode(prefix(vector, n), d)) << n;
  }
  EXPECT_TRUE(LogMessage::decode(vector, d));
  EXPECT_LE(d.source_length, LogMessage::kMaxSource);
  // Levels are 3 bits: unnamed 4..7 pass through, beyond saturates to 7 (spec: saturated).
  LogMessage m;
  m.level = static_cast<LogMessage::Level>(9);
  EXPECT_EQ(encoded(m), Bytes{0xE0});
  ASSERT_TRUE(LogMessage::decode(Bytes{0xA0}, d));
  EXPECT_EQ(static_cast<int>(d.level), 5);
  m.source_length = 32;
  std::array<std::uint8_t, 256> buf{};
  EXPECT_EQ(m.encode(buf), kEncodeError);
  m.source_length = 0;
  m.text_length = 91;
  EXPECT_EQ(m.encode(buf), kEncodeError);
}

// --- dynamic_node_id.Allocation -------------------------------------------------------

TEST(NodeIdAllocationMsg, TypeFiguresAndConstants) {
  EXPECT_EQ(NodeIdAllocation::kType.id, 1);
  EXPECT_EQ(NodeIdAllocation::kType.signature, 0x0B2A812620A11D40ull);  // pydronecan's
  // pydronecan: 141 bits with the unique id's 5-bit prefix, which the tail array drops.
  EXPECT_EQ(NodeIdAllocation::kType.max_payload_bytes, (141u - 5) / 8);
  // The constants of the DSDL text.
  EXPECT_EQ(NodeIdAllocation::kMaxRequestPeriodMs, 1000);
  EXPECT_EQ(NodeIdAllocation::kMinRequestPeriodMs, 600);
  EXPECT_EQ(NodeIdAllocation::kMaxFollowupDelayMs, 400);
  EXPECT_EQ(NodeIdAllocation::kMinFollowupDelayMs, 0);
  EXPECT_EQ(NodeIdAllocation::kFollowupTimeoutMs, 500);
  EXPECT_EQ(NodeIdAllocation::kMaxLengthOfUniqueIdInRequest, 6);
  EXPECT_EQ(NodeIdAllocation::kAnyNodeId, 0);
}

TEST(NodeIdAllocationMsg, MatchesPydronecan) {
  // pydronecan: node_id 125, first_part_of_unique_id True, unique_id A0..A5 (a first request).
  NodeIdAllocation a;
  a.node_id = 125;
  a.first_part_of_unique_id = true;
  for (std::size_t i = 0; i < 6; ++i) a.unique_id[i] = static_cast<std::uint8_t>(0xA0 + i);
  a.unique_id_length = 6;
  const Bytes vector{0xFB, 0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5};
  EXPECT_EQ(encoded(a), vector);
  // pydronecan: node_id 0, False, unique_id 01..10 (16 bytes: the longest, 17 bytes).
  NodeIdAllocation full;
  for (std::size_t i = 0; i < 16; ++i) full.unique_id[i] = static_cast<std::uint8_t>(i + 1);
  full.unique_id_length = 16;
  Bytes full_vector{0x00};
  for (std::uint8_t i = 1; i <= 16; ++i) full_vector.push_back(i);
  EXPECT_EQ(encoded(full), full_vector);
  // pydronecan: node_id 200 saturates to 127; False; no unique id.
  NodeIdAllocation sat;
  sat.node_id = 200;
  EXPECT_EQ(encoded(sat), Bytes{0xFE});

  NodeIdAllocation d;
  ASSERT_TRUE(NodeIdAllocation::decode(vector, d));
  EXPECT_EQ(d.node_id, 125);
  EXPECT_TRUE(d.first_part_of_unique_id);
  ASSERT_EQ(d.unique_id_length, 6u);
  EXPECT_EQ(d.unique_id[5], 0xA5);
  ASSERT_TRUE(NodeIdAllocation::decode(full_vector, d));
  EXPECT_EQ(d.node_id, 0);
  EXPECT_FALSE(d.first_part_of_unique_id);
  EXPECT_EQ(d.unique_id_length, 16u);
  EXPECT_EQ(d.unique_id[15], 16);
}

TEST(NodeIdAllocationMsg, RejectsMalformedPayloads) {
  NodeIdAllocation d;
  EXPECT_FALSE(NodeIdAllocation::decode(Bytes{}, d));
  ASSERT_TRUE(NodeIdAllocation::decode(Bytes{0xFF}, d));  // node 127, no unique id
  EXPECT_EQ(d.node_id, 127);
  EXPECT_EQ(d.unique_id_length, 0u);
  EXPECT_FALSE(NodeIdAllocation::decode(Bytes(18, 0x01), d));  // 17 bytes of unique id
  EXPECT_LE(d.unique_id_length, NodeIdAllocation::kMaxUniqueId);
  NodeIdAllocation a;
  a.unique_id_length = 17;
  std::array<std::uint8_t, 32> buf{};
  EXPECT_EQ(a.encode(buf), kEncodeError);
  a.unique_id_length = 16;
  EXPECT_EQ(test::encodeInto(a, 16), kEncodeError);
}

}  // namespace
}  // namespace ssl::hal::dronecan
