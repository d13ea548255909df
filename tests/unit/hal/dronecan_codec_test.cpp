// Golden tests of the DroneCAN primitives: CRCs, signatures, float16, bit order, CAN ids,
// tail bytes and whole frames, each vector derived by hand from the specification.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/dsdl_signature.hpp"
#include "hal/dronecan/float16.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_crc.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace ssl::hal::dronecan {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes bytesOf(const CanFrame& f) { return Bytes(f.data.begin(), f.data.begin() + f.dlc); }

template <typename Msg>
Bytes encoded(const Msg& m) {
  std::array<std::uint8_t, 128> buf{};
  const std::size_t n = m.encode(buf);
  EXPECT_NE(n, kEncodeError);
  if (n == kEncodeError) return {};
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

// --- CRCs and signatures --------------------------------------------------------------

TEST(TransferCrc, SpecificationCheckValue) {
  // Spec 4.1: CRC-16-CCITT-FALSE, "Check: 0x29B1" (the CRC of the ASCII "123456789").
  TransferCrc crc;
  for (const char c : std::string_view("123456789")) crc.add(static_cast<std::uint8_t>(c));
  EXPECT_EQ(crc.value(), 0x29B1);
}

TEST(TransferCrc, SeedIsTheCrcOfTheSignatureLittleEndian) {
  // The seed of RawCommand: CRC of 1D 95 EC D7 87 5C 7F 21 (0x217F5C87D7EC951D, LSB first).
  // 0xE4B8 was computed with the specification's reference code (ported to Python), and
  // it agrees with the seed tables other implementations ship.
  EXPECT_EQ(TransferCrc::seeded(msg::RawCommand::kType.signature).value(), 0xE4B8);
  TransferCrc by_hand;
  for (const int b : {0x1D, 0x95, 0xEC, 0xD7, 0x87, 0x5C, 0x7F, 0x21}) {
    by_hand.add(static_cast<std::uint8_t>(b));
  }
  EXPECT_EQ(by_hand.value(), 0xE4B8);
  EXPECT_EQ(TransferCrc::seeded(msg::EscStatus::kType.signature).value(), 0x1591);
}

TEST(DsdlSignature, SpecificationCheckValueAndOurTypes) {
  // Spec 3: CRC-64-WE, "Check: 0x62EC59E3F1A4F00A".
  EXPECT_EQ(dsdlSignature("123456789"), 0x62EC59E3F1A4F00Aull);
  // The message headers static_assert their signatures; one runtime check keeps the test
  // meaningful if someone deletes the static_assert.
  EXPECT_EQ(dsdlSignature(msg::NodeStatus::kNormalizedDefinition), 0x0F0868D0C1A7C6F1ull);
  EXPECT_NE(dsdlSignature("uavcan.protocol.NodeStatus\nsaturated uint32 uptime_sec"),
            msg::NodeStatus::kType.signature);
}

// --- float16 --------------------------------------------------------------------------

TEST(Float16, GoldenValues) {
  EXPECT_EQ(floatToHalf(0.0f), 0x0000);
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(1.0f), 0x3C00);      // exponent 15, mantissa 0
  EXPECT_EQ(floatToHalf(-2.0f), 0xC000);     // sign, exponent 16
  EXPECT_EQ(floatToHalf(0.1f), 0x2E66);      // 0.1 = 1.6 * 2^-4: 0x2E66 = 0.0999756
  EXPECT_EQ(floatToHalf(65504.0f), 0x7BFF);  // largest finite half
  EXPECT_EQ(floatToHalf(65519.0f), 0x7BFF);  // below the midpoint to 65536
  EXPECT_EQ(floatToHalf(65520.0f), 0x7C00);  // the midpoint rounds up: infinity
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::quiet_NaN()), 0x7FFF);  // as libuavcan
  EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::quiet_NaN()), 0xFFFF);
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0x0001);  // half of it: tie, away from zero
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -26)), 0x0000);
  // A tie between 0x3C00 (1.0) and 0x3C01 (1 + 2^-10) goes away from zero, like libuavcan
  // (IEEE ties-to-even would give 0x3C00).
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3C01);
  // Just below the tie rounds down.
  EXPECT_EQ(floatToHalf(std::nextafter(1.0f + std::ldexp(1.0f, -11), 0.0f)), 0x3C00);
}

TEST(Float16, EveryHalfRoundTripsExactly) {
  for (std::uint32_t h = 0; h <= 0xFFFF; ++h) {
    const auto half = static_cast<std::uint16_t>(h);
    const float f = halfToFloat(half);
    const bool is_nan = (half & 0x7C00u) == 0x7C00u && (half & 0x3FFu) != 0;
    if (is_nan) {
      ASSERT_TRUE(std::isnan(f)) << h;
      ASSERT_EQ(floatToHalf(f), (half & 0x8000u) | 0x7FFFu) << h;
    } else {
      ASSERT_EQ(floatToHalf(f), half) << h;
    }
  }
  EXPECT_EQ(halfToFloat(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(halfToFloat(0x7BFF), 65504.0f);
  EXPECT_TRUE(std::isinf(halfToFloat(0xFC00)));
}

TEST(Float16, RoundsToTheNearestHalf) {
  // Every float between two consecutive positive halves goes to the nearer one.
  for (std::uint16_t h = 0; h < 0x7BFF; h = static_cast<std::uint16_t>(h + 7)) {
    const float lo = halfToFloat(h);
    const float hi = halfToFloat(static_cast<std::uint16_t>(h + 1));
    const float quarter = lo + (hi - lo) * 0.25f;
    const float three_quarters = lo + (hi - lo) * 0.75f;
    ASSERT_EQ(floatToHalf(quarter), h) << h;
    ASSERT_EQ(floatToHalf(three_quarters), h + 1) << h;
  }
}

// --- bit order ------------------------------------------------------------------------

TEST(BitStream, SpecificationUnionExample) {
  // Spec 3 "Unions": tag 1 in 2 bits, then uint8 7: "01000001 11000000".
  std::array<std::uint8_t, 2> buf{};
  BitWriter w(buf);
  w.writeUnsigned(1, 2);
  w.writeUnsigned(7, 8);
  EXPECT_EQ(w.bitLength(), 10u);
  EXPECT_EQ(buf[0], 0b01000001);
  EXPECT_EQ(buf[1], 0b11000000);
}

TEST(BitStream, SpecificationByteAndBitOrderExample) {
  // Spec 3 "Byte order and bit order": 0xbeda/12 bits, -1/3, -5/4, -1/2, 0x88/4.
  //  0xbeda truncated to 12 bits is 0xEDA: low byte first, 0xDA = 11011010, then the high
  //  4 bits 1110; -1 in 3 bits: 111; -5 in 4 bits: 1011; -1 in 2 bits: 11; 0x88 truncated
  //  to 4 bits: 1000. Stream: 11011010 1110|111|1 011|11|100 0 -> DA EF 7C 00 (zero pad).
  std::array<std::uint8_t, 4> buf{};
  BitWriter w(buf);
  w.writeUnsigned(0xbeda, 12);
  w.writeSigned(-1, 3);
  w.writeSigned(-5, 4);
  w.writeSigned(-1, 2);
  w.writeUnsigned(0x88, 4);
  EXPECT_FALSE(w.overflow());
  EXPECT_EQ(w.byteLength(), 4u);
  EXPECT_EQ(Bytes(buf.begin(), buf.end()), (Bytes{0xDA, 0xEF, 0x7C, 0x00}));

  BitReader r(buf);
  EXPECT_EQ(r.readUnsigned(12), 0xEDAu);
  EXPECT_EQ(r.readSigned(3), -1);
  EXPECT_EQ(r.readSigned(4), -5);
  EXPECT_EQ(r.readSigned(2), -1);
  EXPECT_EQ(r.readUnsigned(4), 0x8u);
  EXPECT_FALSE(r.overflow());
}

TEST(BitStream, RoundTripsEveryWidthAtEveryOffset) {
  for (unsigned offset = 0; offset < 8; ++offset) {
    for (unsigned bits = 1; bits <= 64; ++bits) {
      std::array<std::uint8_t, 16> buf{};
      const std::uint64_t value = 0xA5C3F00F12345678ull & (bits == 64 ? ~0ull : (1ull << bits) - 1);
      BitWriter w(buf);
      w.writeUnsigned(0, offset);
      w.writeUnsigned(value, bits);
      w.writeUnsigned(1, 1);  // a marker after the field
      ASSERT_FALSE(w.overflow());
      BitReader r(buf);
      r.skip(offset);
      ASSERT_EQ(r.readUnsigned(bits), value) << "offset " << offset << " bits " << bits;
      ASSERT_EQ(r.readUnsigned(1), 1u);
    }
  }
}

TEST(BitStream, OverflowIsStickyAndReadsZero) {
  std::array<std::uint8_t, 2> buf{};
  BitWriter w(buf);
  w.writeUnsigned(0xFFFF, 16);
  w.writeUnsigned(1, 1);
  EXPECT_TRUE(w.overflow());
  BitReader r(buf);
  EXPECT_EQ(r.readUnsigned(12), 0xFFFu);
  EXPECT_EQ(r.readUnsigned(8), 0u);  // only 4 bits left
  EXPECT_TRUE(r.overflow());
  EXPECT_EQ(r.readUnsigned(1), 0u);
}

TEST(BitStream, SaturatedCasts) {
  std::array<std::uint8_t, 8> buf{};
  BitWriter w(buf);
  w.writeSignedSaturated(10000, 14);   // -> 8191 = 0x1FFF
  w.writeSignedSaturated(-10000, 14);  // -> -8192 = 0x2000
  w.writeUnsignedSaturated(300, 7);    // -> 127
  w.writeFloat16(1e6f);                // finite: -> 65504 (0x7BFF), not infinity
  BitReader r(buf);
  EXPECT_EQ(r.readSigned(14), 8191);
  EXPECT_EQ(r.readSigned(14), -8192);
  EXPECT_EQ(r.readUnsigned(7), 127u);
  EXPECT_EQ(r.readUnsigned(16), 0x7BFFu);
}

// --- CAN id and tail byte -------------------------------------------------------------

TEST(CanId, MessageLayout) {
  // priority 8, type 1030 (0x406), source 10: 01000 | 0000010000000110 | 0 | 0001010
  // = (8 << 24) | (0x406 << 8) | 10 = 0x0804060A.
  EXPECT_EQ(messageCanId(8, 1030, 10), 0x0804060Au);
  const CanIdFields f = parseCanId(0x0804060Au);
  EXPECT_EQ(f.kind, TransferKind::kMessage);
  EXPECT_EQ(f.priority, 8);
  EXPECT_EQ(f.data_type_id, 1030);
  EXPECT_EQ(f.source_node_id, 10);
  // Largest values: priority 31, type 65535, node 127 fill all 29 bits but bit 7.
  EXPECT_EQ(messageCanId(31, 0xFFFF, 127), 0x1FFFFF7Fu);
}

TEST(CanId, AnonymousAndServiceLayouts) {
  // Anonymous: priority 30, discriminator 0x2AAA, type id 1 -> source 0, bit 7 clear.
  const std::uint32_t anon = anonymousCanId(30, 0x2AAA, 1);
  EXPECT_EQ(anon, (30u << 24) | (0x2AAAu << 10) | (1u << 8));
  const CanIdFields a = parseCanId(anon);
  EXPECT_EQ(a.kind, TransferKind::kAnonymous);
  EXPECT_EQ(a.discriminator, 0x2AAA);
  EXPECT_EQ(a.data_type_id, 1);
  // Service request GetNodeInfo (1) from 10 to 42, priority 4:
  // 00100 | 00000001 | 1 | 0101010 | 1 | 0001010 = 0x04 01 AA 8A.
  const std::uint32_t svc = serviceCanId(4, 1, true, 42, 10);
  EXPECT_EQ(svc, 0x0401AA8Au);
  const CanIdFields s = parseCanId(svc);
  EXPECT_EQ(s.kind, TransferKind::kRequest);
  EXPECT_EQ(s.destination_node_id, 42);
  EXPECT_EQ(s.source_node_id, 10);
  EXPECT_EQ(parseCanId(serviceCanId(4, 1, false, 42, 10)).kind, TransferKind::kResponse);
}

TEST(TailByte, PackAndParse) {
  // start=1 end=1 toggle=0 tid=3: 1 1 0 00011 = 0xC3.
  EXPECT_EQ((TailByte{true, true, false, 3}.pack()), 0xC3);
  // start=0 end=0 toggle=1 tid=31: 0 0 1 11111 = 0x3F.
  EXPECT_EQ((TailByte{false, false, true, 31}.pack()), 0x3F);
  const TailByte t = TailByte::parse(0x45);  // 0 1 0 00101
  EXPECT_FALSE(t.start);
  EXPECT_TRUE(t.end);
  EXPECT_FALSE(t.toggle);
  EXPECT_EQ(t.transfer_id, 5);
}

TEST(TailByte, ForwardDistanceFromTheSpecification) {
  EXPECT_EQ(transferIdForwardDistance(0, 0), 0);
  EXPECT_EQ(transferIdForwardDistance(0, 5), 5);
  EXPECT_EQ(transferIdForwardDistance(31, 30), 31);
  EXPECT_EQ(transferIdForwardDistance(31, 0), 1);
}

// --- whole frames ---------------------------------------------------------------------

TEST(Frames, RawCommandFourThrustersIsOneFrame) {
  // cmd = {1, -1, 8191, -8192}, 14 bits each, low byte then the high 6 bits:
  //    1 = 0x0001: 00000001 000000     -1 = 0x3FFF: 11111111 111111
  // 8191 = 0x1FFF: 11111111 011111  -8192 = 0x2000: 00000000 100000
  // 56 bits: 00000001 00000011 11111111 11111111 11110111 11000000 00100000
  //        = 01 03 FF FF F7 C0 20; tail (single frame, tid 3) = 0xC3.
  msg::RawCommand rc;
  rc.count = 4;
  rc.cmd = {1, -1, 8191, -8192};
  const Bytes payload = encoded(rc);
  ASSERT_EQ(payload, (Bytes{0x01, 0x03, 0xFF, 0xFF, 0xF7, 0xC0, 0x20}));

  std::array<CanFrame, 4> frames{};
  const MessageHeader h{8, msg::RawCommand::kType.id, msg::RawCommand::kType.signature, 10, 3};
  ASSERT_EQ(encodeTransfer(h, payload, frames, 77), 1u);
  EXPECT_EQ(frames[0].id, 0x0804060Au);
  EXPECT_TRUE(frames[0].isExtended());
  EXPECT_EQ(frames[0].timestamp_ns, 77);
  EXPECT_EQ(bytesOf(frames[0]), (Bytes{0x01, 0x03, 0xFF, 0xFF, 0xF7, 0xC0, 0x20, 0xC3}));

  msg::RawCommand back;
  ASSERT_TRUE(msg::RawCommand::decode(payload, back));
  EXPECT_EQ(back.count, 4u);
  EXPECT_EQ(back.cmd[2], 8191);
  EXPECT_EQ(back.cmd[3], -8192);
}

TEST(Frames, RawCommandEightThrustersIsThreeFramesWithTheCrcFirst) {
  // cmd = {0, 100, -100, 4096, -4096, 8191, -8192, 1}: 112 bits = 14 bytes, e.g.
  //    0: 00000000 000000; 100 = 0x0064: 01100100 000000; -100 = 0x3F9C: 10011100 111111
  // giving 00 01 90 09 CF C0 10 00 C3 FD F0 08 00 40 (same rules as the test above).
  // CRC = CRC-16-CCITT-FALSE over the signature (LSB first) then the 14 bytes = 0x364C,
  // from the specification's reference code. Stream: 4C 36 | payload, cut in 7s:
  //   frame 0: 4C 36 00 01 90 09 CF + tail start=1 end=0 toggle=0 tid=0 -> 0x80
  //   frame 1: C0 10 00 C3 FD F0 08 + tail start=0 end=0 toggle=1 tid=0 -> 0x20
  //   frame 2: 00 40               + tail start=0 end=1 toggle=0 tid=0 -> 0x40
  msg::RawCommand rc;
  rc.count = 8;
  rc.cmd = {0, 100, -100, 4096, -4096, 8191, -8192, 1};
  const Bytes payload = encoded(rc);
  ASSERT_EQ(payload, (Bytes{0x00, 0x01, 0x90, 0x09, 0xCF, 0xC0, 0x10, 0x00, 0xC3, 0xFD, 0xF0, 0x08,
                            0x00, 0x40}));
  TransferCrc crc = TransferCrc::seeded(msg::RawCommand::kType.signature);
  crc.add(payload);
  EXPECT_EQ(crc.value(), 0x364C);

  std::array<CanFrame, 4> frames{};
  const MessageHeader h{8, msg::RawCommand::kType.id, msg::RawCommand::kType.signature, 10, 0};
  ASSERT_EQ(encodeTransfer(h, payload, frames), 3u);
  EXPECT_EQ(bytesOf(frames[0]), (Bytes{0x4C, 0x36, 0x00, 0x01, 0x90, 0x09, 0xCF, 0x80}));
  EXPECT_EQ(bytesOf(frames[1]), (Bytes{0xC0, 0x10, 0x00, 0xC3, 0xFD, 0xF0, 0x08, 0x20}));
  EXPECT_EQ(bytesOf(frames[2]), (Bytes{0x00, 0x40, 0x40}));
  for (const CanFrame& f : frames) {
    if (f.dlc > 0) {
      EXPECT_EQ(f.id, 0x0804060Au);
    }
  }
}

TEST(Frames, NodeStatusGolden) {
  // uptime 0x01020304 -> 04 03 02 01; health 1 (2 bits: 01), mode 2 (3 bits: 010),
  // sub_mode 5 (3 bits: 101) -> 01010101 = 0x55; vendor code 0xBEEF -> EF BE.
  msg::NodeStatus ns;
  ns.uptime_sec = 0x01020304;
  ns.health = msg::NodeHealth::kWarning;
  ns.mode = msg::NodeMode::kMaintenance;
  ns.sub_mode = 5;
  ns.vendor_specific_status_code = 0xBEEF;
  const Bytes payload = encoded(ns);
  EXPECT_EQ(payload, (Bytes{0x04, 0x03, 0x02, 0x01, 0x55, 0xEF, 0xBE}));
  msg::NodeStatus back;
  ASSERT_TRUE(msg::NodeStatus::decode(payload, back));
  EXPECT_EQ(back.mode, msg::NodeMode::kMaintenance);
  EXPECT_EQ(back.sub_mode, 5);
  // Node 127, priority 31 (the lowest), tid 31: CAN id (31<<24)|(341<<8)|127 = 0x1F01557F.
  std::array<CanFrame, 1> frames{};
  ASSERT_EQ(encodeTransfer({31, 341, msg::NodeStatus::kType.signature, 127, 31}, payload, frames),
            1u);
  EXPECT_EQ(frames[0].id, 0x1F01557Fu);
  EXPECT_EQ(frames[0].data[7], 0xDF);  // 1 1 0 11111
}

TEST(Frames, StaticPressureAndEscStatusGolden) {
  // 101325 Pa as float32 is 0x47C5E680 -> 80 E6 C5 47; variance 1.0 -> half 0x3C00 -> 00 3C.
  msg::StaticPressure sp;
  sp.static_pressure_pa = 101325.0f;
  sp.static_pressure_variance_pa2 = 1.0f;
  EXPECT_EQ(encoded(sp), (Bytes{0x80, 0xE6, 0xC5, 0x47, 0x00, 0x3C}));

  // error_count 7 -> 07 00 00 00; 25 V -> half 0x4E40 -> 40 4E; 1 A -> 00 3C;
  // 288.75 K -> half 0x5C83 -> 83 5C; rpm -1234 in 18 bits = 0x3FB2E: 2E, FB, then the top
  // two bits 11; power 50 in 7 bits 0110010; index 3 in 5 bits 00011:
  // 11 0110010 00011 + 2 pad bits = 11011001 00001100 = D9 0C.
  msg::EscStatus es;
  es.error_count = 7;
  es.voltage_v = 25.0f;
  es.current_a = 1.0f;
  es.temperature_k = 288.75f;
  es.rpm = -1234;
  es.power_rating_pct = 50;
  es.esc_index = 3;
  const Bytes payload = encoded(es);
  EXPECT_EQ(payload, (Bytes{0x07, 0x00, 0x00, 0x00, 0x40, 0x4E, 0x00, 0x3C, 0x83, 0x5C, 0x2E, 0xFB,
                            0xD9, 0x0C}));
  msg::EscStatus back;
  ASSERT_TRUE(msg::EscStatus::decode(payload, back));
  EXPECT_EQ(back.rpm, -1234);
  EXPECT_EQ(back.esc_index, 3);
  EXPECT_FLOAT_EQ(back.temperature_k, 288.75f);
}

TEST(Frames, EncoderRejectsInvalidHeadersAndShortOutput) {
  const Bytes payload(14, 0);
  std::array<CanFrame, 2> two{};
  EXPECT_EQ(encodeTransfer({8, 1030, 0, 10, 0}, payload, two), 0u);  // needs 3 frames
  std::array<CanFrame, 3> three{};
  EXPECT_EQ(encodeTransfer({8, 1030, 0, 0, 0}, payload, three), 0u);    // anonymous source
  EXPECT_EQ(encodeTransfer({8, 1030, 0, 128, 0}, payload, three), 0u);  // node id > 127
  EXPECT_EQ(encodeTransfer({32, 1030, 0, 10, 0}, payload, three), 0u);  // priority > 31
  EXPECT_EQ(encodeTransfer({8, 1030, 0, 10, 32}, payload, three), 0u);  // transfer id > 31
  EXPECT_EQ(framesForPayload(0), 1u);
  EXPECT_EQ(framesForPayload(7), 1u);
  EXPECT_EQ(framesForPayload(8), 2u);   // 10 bytes with the CRC
  EXPECT_EQ(framesForPayload(12), 2u);  // 14 bytes: exactly two frames
  EXPECT_EQ(framesForPayload(13), 3u);
}

TEST(Messages, DecodersRejectUnexpectedLengths) {
  msg::RawCommand rc;
  EXPECT_FALSE(msg::RawCommand::decode(Bytes{0x01, 0x02, 0x03}, rc));  // 24 bits: 1 item + 10
  EXPECT_TRUE(msg::RawCommand::decode(Bytes{0x01, 0x02}, rc));         // 16 bits: 1 item + 2
  EXPECT_FALSE(msg::RawCommand::decode(Bytes(36, 0), rc));             // 20 items + 8 bits
  msg::EscStatus es;
  EXPECT_FALSE(msg::EscStatus::decode(Bytes(13, 0), es));
  EXPECT_FALSE(msg::EscStatus::decode(Bytes(15, 0), es));
  msg::NodeStatus ns;
  EXPECT_FALSE(msg::NodeStatus::decode(Bytes(6, 0), ns));
  msg::StaticPressure sp;
  EXPECT_FALSE(msg::StaticPressure::decode(Bytes(5, 0), sp));
}

}  // namespace
}  // namespace ssl::hal::dronecan
