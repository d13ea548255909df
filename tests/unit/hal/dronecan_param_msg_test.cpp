// uavcan.protocol.param: GetSet (with the Value and NumericValue unions) and ExecuteOpcode:
// round trips at the limits, refusal of malformed payloads, byte-exact vectors from pydronecan.
//
// The reference vectors were produced with pydronecan 1.0.27 (github dronecan/pydronecan,
// run against the dronecan/DSDL definitions): fill the Request/Response object, then
// bytes_from_bits(obj._pack(tao=True)), which is what its transport sends on classic CAN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dronecan_msg_bytes.hpp"
#include "hal/dronecan/bit_stream.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/param_value.hpp"

namespace ssl::hal::dronecan {
namespace {

using msg::ParamExecuteOpcode;
using msg::ParamExecuteOpcodeRequest;
using msg::ParamExecuteOpcodeResponse;
using msg::ParamGetSet;
using msg::ParamGetSetRequest;
using msg::ParamGetSetResponse;
using msg::ParamNumericValue;
using msg::ParamValue;
using test::Bytes;
using test::encoded;
using test::fromHex;
using test::prefix;

TEST(ParamMsg, TypeFigures) {
  EXPECT_EQ(ParamGetSet::kType.id, 11);
  EXPECT_EQ(ParamGetSet::kType.signature, 0xA7B622F939D1A4D5ull);  // pydronecan's
  // pydronecan's max bit lengths, 1791 and 2967, count the name's 7-bit prefix; the tail array
  // drops it.
  EXPECT_EQ(ParamGetSet::kType.max_request_bytes, (1791u - 7) / 8);
  EXPECT_EQ(ParamGetSet::kType.max_response_bytes, (2967u - 7) / 8);
  EXPECT_EQ(ParamExecuteOpcode::kType.id, 10);
  EXPECT_EQ(ParamExecuteOpcode::kType.signature, 0x3B131AC5EB69D2CDull);
  EXPECT_EQ(ParamExecuteOpcode::kType.max_request_bytes, 7u);   // 56 bits
  EXPECT_EQ(ParamExecuteOpcode::kType.max_response_bytes, 7u);  // 49 bits
  EXPECT_EQ(ParamValue::kSignature, 0x29F14BF484727267ull);
  EXPECT_EQ(ParamNumericValue::kSignature, 0x0DA6D6FEA22E3587ull);
  EXPECT_EQ(ParamValue::kMaxBits, 1035u);  // pydronecan's get_max_bitlen()
  EXPECT_EQ(ParamNumericValue::kMaxBits, 66u);
}

// --- GetSet request -------------------------------------------------------------------

TEST(ParamGetSetMsg, RequestsMatchPydronecan) {
  // pydronecan: index 0x1ABC, value.string_value "on", name "LED_MODE".
  ParamGetSetRequest s;
  s.index = 0x1ABC;
  ASSERT_TRUE(s.value.setString("on"));
  ASSERT_TRUE(s.setName("LED_MODE"));
  const Bytes string_vector{0xBC, 0xD4, 0x02, 0x6F, 0x6E, 0x4C, 0x45,
                            0x44, 0x5F, 0x4D, 0x4F, 0x44, 0x45};
  EXPECT_EQ(encoded(s), string_vector);
  // pydronecan: index 7, value.integer_value -2, name "N".
  ParamGetSetRequest i;
  i.index = 7;
  i.value = ParamValue::ofInteger(-2);
  ASSERT_TRUE(i.setName("N"));
  const Bytes integer_vector{0x07, 0x01, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x4E};
  EXPECT_EQ(encoded(i), integer_vector);
  // pydronecan: index 0, value.empty, name "EMPTY".
  ParamGetSetRequest e;
  ASSERT_TRUE(e.setName("EMPTY"));
  EXPECT_EQ(encoded(e), (Bytes{0x00, 0x00, 0x45, 0x4D, 0x50, 0x54, 0x59}));
  // pydronecan: index 9000 (saturated to 8191), value.real_value -0.5, empty name.
  ParamGetSetRequest sat;
  sat.index = 9000;
  sat.value = ParamValue::ofReal(-0.5f);
  const Bytes saturated_vector{0xFF, 0xFA, 0x00, 0x00, 0x00, 0xBF};
  EXPECT_EQ(encoded(sat), saturated_vector);
  // Not a pydronecan vector: pydronecan "saturates" -inf in a float32 to -FLT_MAX (FF FF 7F
  // FF); we send it as it is (00 00 80 FF), as libuavcan does (a float32 held in a float
  // keeps its value, inf included) and as our float16 fields do.
  sat.value = ParamValue::ofReal(-std::numeric_limits<float>::infinity());
  EXPECT_EQ(encoded(sat), (Bytes{0xFF, 0xFA, 0x00, 0x00, 0x80, 0xFF}));

  ParamGetSetRequest d;
  ASSERT_TRUE(ParamGetSetRequest::decode(string_vector, d));
  EXPECT_EQ(d.index, 0x1ABC);
  EXPECT_EQ(d.value.tag, ParamValue::Tag::kString);
  EXPECT_EQ(d.value.stringView(), "on");
  EXPECT_EQ(d.nameView(), "LED_MODE");
  ASSERT_TRUE(ParamGetSetRequest::decode(integer_vector, d));
  EXPECT_EQ(d.index, 7);
  EXPECT_EQ(d.value.tag, ParamValue::Tag::kInteger);
  EXPECT_EQ(d.value.integer_value, -2);
  EXPECT_EQ(d.nameView(), "N");
  ASSERT_TRUE(ParamGetSetRequest::decode(saturated_vector, d));
  EXPECT_EQ(d.index, 8191);
  EXPECT_EQ(d.value.tag, ParamValue::Tag::kReal);
  EXPECT_EQ(d.value.real_value, -0.5f);
  ASSERT_TRUE(ParamGetSetRequest::decode(Bytes{0xFF, 0xFA, 0x00, 0x00, 0x80, 0xFF}, d));
  EXPECT_TRUE(std::isinf(d.value.real_value) && d.value.real_value < 0.0f);
  EXPECT_EQ(d.name_length, 0u);
}

// pydronecan: index 8191, a 128-character string value (chr(0x20 + i % 95)), a 92-character
// name ("ABC...Z" repeated): 223 bytes, the longest request.
const Bytes full_request_bytes = fromHex(
    "FFFC80202122232425262728292A2B2C2D2E2F303132333435363738393A3B3C3D3E3F404142434445464748"
    "494A4B4C4D4E4F505152535455565758595A5B5C5D5E5F606162636465666768696A6B6C6D6E6F7071727374"
    "75767778797A7B7C7D7E202122232425262728292A2B2C2D2E2F303132333435363738393A3B3C3D3E3F4041"
    "42434445464748494A4B4C4D4E4F505152535455565758595A4142434445464748494A4B4C4D4E4F50515253"
    "5455565758595A4142434445464748494A4B4C4D4E4F505152535455565758595A4142434445464748494A4B"
    "4C4D4E");

TEST(ParamGetSetMsg, LongestRequestMatchesPydronecan) {
  ASSERT_EQ(full_request_bytes.size(), ParamGetSet::kType.max_request_bytes);
  ParamGetSetRequest r;
  r.index = 8191;
  std::string value;
  for (int i = 0; i < 128; ++i) value.push_back(static_cast<char>(0x20 + i % 95));
  ASSERT_TRUE(r.value.setString(value));
  std::string name;
  for (int i = 0; i < 92; ++i) name.push_back(static_cast<char>('A' + i % 26));
  ASSERT_TRUE(r.setName(name));
  EXPECT_EQ(encoded(r), full_request_bytes);

  ParamGetSetRequest d;
  ASSERT_TRUE(ParamGetSetRequest::decode(full_request_bytes, d));
  EXPECT_EQ(d.value.stringView(), value);
  EXPECT_EQ(d.nameView(), name);
  EXPECT_EQ(test::encodeInto(d, full_request_bytes.size() - 1), kEncodeError);
}

TEST(ParamGetSetMsg, RequestRejectsMalformedPayloads) {
  ParamGetSetRequest d;
  // Too short: the index and the union's tag take 2 bytes, the integer 8 more.
  const Bytes integer_vector{0x07, 0x01, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x4E};
  for (std::size_t n = 0; n < 10; ++n) {
    EXPECT_FALSE(ParamGetSetRequest::decode(prefix(integer_vector, n), d)) << n;
  }
  EXPECT_TRUE(ParamGetSetRequest::decode(prefix(integer_vector, 10), d));  // empty name
  // A string cut short of its length prefix (says 2, carries 1).
  EXPECT_FALSE(ParamGetSetRequest::decode(Bytes{0xBC, 0xD4, 0x02, 0x6F}, d));
  // Too long: a 93-character name.
  Bytes longer = full_request_bytes;
  longer.push_back('Z');
  EXPECT_FALSE(ParamGetSetRequest::decode(longer, d));
  EXPECT_LE(d.name_length, ParamGetSetRequest::kMaxName);
  // Union tags 5, 6, 7 name no field (3-bit tag, 5 fields).
  for (const int tag : {5, 6, 7}) {
    const Bytes bad{0x00, static_cast<std::uint8_t>(tag), 0, 0, 0, 0, 0, 0, 0, 0};
    EXPECT_FALSE(ParamGetSetRequest::decode(bad, d)) << tag;
  }
  // A string length of 129 (the 8-bit prefix can say up to 255).
  Bytes over{0x00, 0x04, 129};
  over.resize(over.size() + 129, 'a');
  EXPECT_FALSE(ParamGetSetRequest::decode(over, d));
  EXPECT_LE(d.value.string_length, ParamValue::kMaxString);
  over[2] = 128;  // the same bytes with a length of 128: one byte of name left over
  ASSERT_TRUE(ParamGetSetRequest::decode(over, d));
  EXPECT_EQ(d.value.string_length, 128u);
  EXPECT_EQ(d.nameView(), "a");
}

TEST(ParamGetSetMsg, RequestEncodeRefusesWhatCannotBeSent) {
  ParamGetSetRequest r;
  std::array<std::uint8_t, 512> buf{};
  r.name_length = 93;
  EXPECT_EQ(r.encode(buf), kEncodeError);
  r.name_length = 0;
  r.value.tag = static_cast<ParamValue::Tag>(5);
  EXPECT_EQ(r.encode(buf), kEncodeError);
  r.value.tag = ParamValue::Tag::kString;
  r.value.string_length = 129;
  EXPECT_EQ(r.encode(buf), kEncodeError);
  EXPECT_FALSE(r.setName(std::string(93, 'x')));
  EXPECT_TRUE(r.setName(std::string(92, 'x')));
  ParamValue v;
  EXPECT_FALSE(v.setString(std::string(129, 's')));
  EXPECT_EQ(v.tag, ParamValue::Tag::kEmpty);  // unchanged
}

// --- GetSet response ------------------------------------------------------------------

TEST(ParamGetSetMsg, ResponsesMatchPydronecan) {
  // pydronecan: value.real_value 1.5, default_value.real_value -0.25, max_value.real_value 100,
  // min_value.integer_value -5, name "GAIN".
  ParamGetSetResponse r;
  r.value = ParamValue::ofReal(1.5f);
  r.default_value = ParamValue::ofReal(-0.25f);
  r.max_value = ParamNumericValue::ofReal(100.0f);
  r.min_value = ParamNumericValue::ofInteger(-5);
  ASSERT_TRUE(r.setName("GAIN"));
  const Bytes real_vector{0x02, 0x00, 0x00, 0xC0, 0x3F, 0x02, 0x00, 0x00, 0x80, 0xBE,
                          0x02, 0x00, 0x00, 0xC8, 0x42, 0x01, 0xFB, 0xFF, 0xFF, 0xFF,
                          0xFF, 0xFF, 0xFF, 0xFF, 0x47, 0x41, 0x49, 0x4E};
  EXPECT_EQ(encoded(r), real_vector);
  // pydronecan: value.boolean_value 1, the three others empty, name "ARM".
  ParamGetSetResponse b;
  b.value = ParamValue::ofBoolean(true);
  ASSERT_TRUE(b.setName("ARM"));
  EXPECT_EQ(encoded(b), (Bytes{0x03, 0x01, 0x00, 0x00, 0x00, 0x41, 0x52, 0x4D}));

  ParamGetSetResponse d;
  ASSERT_TRUE(ParamGetSetResponse::decode(real_vector, d));
  EXPECT_EQ(d.value.tag, ParamValue::Tag::kReal);
  EXPECT_EQ(d.value.real_value, 1.5f);
  EXPECT_EQ(d.default_value.real_value, -0.25f);
  EXPECT_EQ(d.max_value.tag, ParamNumericValue::Tag::kReal);
  EXPECT_EQ(d.max_value.real_value, 100.0f);
  EXPECT_EQ(d.min_value.tag, ParamNumericValue::Tag::kInteger);
  EXPECT_EQ(d.min_value.integer_value, -5);
  EXPECT_EQ(d.nameView(), "GAIN");
}

// pydronecan: value.string_value "v" * 128, default_value.string_value "d" * 128,
// max_value.integer_value 2^63-1, min_value.integer_value -2^63, name "n" * 92: 370 bytes,
// the longest response.
const Bytes full_response_bytes = fromHex(
    "0480767676767676767676767676767676767676767676767676767676767676767676767676767676767676"
    "7676767676767676767676767676767676767676767676767676767676767676767676767676767676767676"
    "7676767676767676767676767676767676767676767676767676767676767676767676767676767676760480"
    "6464646464646464646464646464646464646464646464646464646464646464646464646464646464646464"
    "6464646464646464646464646464646464646464646464646464646464646464646464646464646464646464"
    "6464646464646464646464646464646464646464646464646464646464646464646464646464646401FFFFFF"
    "FFFFFFFF7F0100000000000000806E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E"
    "6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E"
    "6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E6E");

TEST(ParamGetSetMsg, LongestResponseMatchesPydronecan) {
  ASSERT_EQ(full_response_bytes.size(), ParamGetSet::kType.max_response_bytes);
  ParamGetSetResponse r;
  ASSERT_TRUE(r.value.setString(std::string(128, 'v')));
  ASSERT_TRUE(r.default_value.setString(std::string(128, 'd')));
  r.max_value = ParamNumericValue::ofInteger(std::numeric_limits<std::int64_t>::max());
  r.min_value = ParamNumericValue::ofInteger(std::numeric_limits<std::int64_t>::min());
  ASSERT_TRUE(r.setName(std::string(92, 'n')));
  EXPECT_EQ(encoded(r), full_response_bytes);

  ParamGetSetResponse d;
  ASSERT_TRUE(ParamGetSetResponse::decode(full_response_bytes, d));
  EXPECT_EQ(d.value.stringView(), std::string(128, 'v'));
  EXPECT_EQ(d.default_value.stringView(), std::string(128, 'd'));
  EXPECT_EQ(d.max_value.integer_value, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(d.min_value.integer_value, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(d.name_length, 92u);
  Bytes longer = full_response_bytes;
  longer.push_back('n');
  EXPECT_FALSE(ParamGetSetResponse::decode(longer, d));
}

TEST(ParamGetSetMsg, ResponseRejectsMalformedPayloads) {
  ParamGetSetResponse d;
  // Four empty unions, each a byte (void + tag), and an empty name: the shortest response.
  ASSERT_TRUE(ParamGetSetResponse::decode(Bytes{0x00, 0x00, 0x00, 0x00}, d));
  EXPECT_EQ(d.value.tag, ParamValue::Tag::kEmpty);
  EXPECT_EQ(d.min_value.tag, ParamNumericValue::Tag::kEmpty);
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_FALSE(ParamGetSetResponse::decode(Bytes(n, 0x00), d)) << n;
  }
  // Bad tags: Value 5..7 in value or default_value; NumericValue 3 (2-bit tag, 3 fields).
  EXPECT_FALSE(ParamGetSetResponse::decode(Bytes{0x05, 0x00, 0x00, 0x00}, d));
  EXPECT_FALSE(ParamGetSetResponse::decode(Bytes{0x00, 0x07, 0x00, 0x00}, d));
  EXPECT_FALSE(ParamGetSetResponse::decode(Bytes{0x00, 0x00, 0x03, 0x00}, d));
  EXPECT_FALSE(ParamGetSetResponse::decode(Bytes{0x00, 0x00, 0x00, 0x03}, d));
  // Void bits are ignored on reception (all set here, every tag 0).
  ASSERT_TRUE(ParamGetSetResponse::decode(Bytes{0xF8, 0xF8, 0xFC, 0xFC}, d));
  EXPECT_EQ(d.min_value.tag, ParamNumericValue::Tag::kEmpty);
  // min_value says integer, and one of its 8 bytes follows.
  EXPECT_FALSE(ParamGetSetResponse::decode(Bytes{0x00, 0x00, 0x00, 0x01, 0xFB}, d));
}

TEST(ParamValueMsg, EveryArmRoundTripsThroughTheBitStream) {
  // Written after 5 void bits, as in GetSet's response (the union starts mid-byte).
  const ParamValue values[] = {ParamValue{},
                               ParamValue::ofInteger(std::numeric_limits<std::int64_t>::min()),
                               ParamValue::ofInteger(std::numeric_limits<std::int64_t>::max()),
                               ParamValue::ofReal(-3.25f), ParamValue::ofBoolean(true)};
  for (const ParamValue& v : values) {
    std::array<std::uint8_t, 16> buf{};
    BitWriter w(buf);
    w.writeVoid(5);
    ASSERT_TRUE(v.write(w));
    ASSERT_FALSE(w.overflow());
    BitReader r(std::span<const std::uint8_t>(buf.data(), w.byteLength()));
    r.skip(5);
    ParamValue d;
    ASSERT_TRUE(ParamValue::read(r, d));
    EXPECT_EQ(d.tag, v.tag);
    EXPECT_EQ(d.integer_value, v.integer_value);
    EXPECT_EQ(d.real_value, v.real_value);
    EXPECT_EQ(d.boolean_value, v.boolean_value);
  }
  ParamNumericValue bad;
  bad.tag = static_cast<ParamNumericValue::Tag>(3);
  std::array<std::uint8_t, 16> buf{};
  BitWriter w(buf);
  EXPECT_FALSE(bad.write(w));
}

// --- ExecuteOpcode --------------------------------------------------------------------

TEST(ParamExecuteOpcodeMsg, MatchesPydronecan) {
  // pydronecan: Request(opcode=1, argument=-123456789012), Response(argument=2^47-1, ok=True),
  // and the saturation of argument -2^62 (request, opcode 0) and 2^62 (response, ok False).
  const Bytes request_vector{0x01, 0xEC, 0xE5, 0x66, 0x41, 0xE3, 0xFF};
  EXPECT_EQ(encoded(ParamExecuteOpcodeRequest{ParamExecuteOpcode::kOpcodeErase, -123456789012}),
            request_vector);
  const Bytes response_vector{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x80};
  EXPECT_EQ(encoded(ParamExecuteOpcodeResponse{0x7FFFFFFFFFFF, true}), response_vector);
  EXPECT_EQ(encoded(ParamExecuteOpcodeRequest{ParamExecuteOpcode::kOpcodeSave, -(1LL << 62)}),
            (Bytes{0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80}));
  EXPECT_EQ(encoded(ParamExecuteOpcodeResponse{1LL << 62, false}),
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x00}));

  ParamExecuteOpcodeRequest req;
  ASSERT_TRUE(ParamExecuteOpcodeRequest::decode(request_vector, req));
  EXPECT_EQ(req.opcode, ParamExecuteOpcode::kOpcodeErase);
  EXPECT_EQ(req.argument, -123456789012);
  ParamExecuteOpcodeResponse resp;
  ASSERT_TRUE(ParamExecuteOpcodeResponse::decode(response_vector, resp));
  EXPECT_EQ(resp.argument, 0x7FFFFFFFFFFF);
  EXPECT_TRUE(resp.ok);
}

TEST(ParamExecuteOpcodeMsg, Int48LimitsRoundTripAndOtherLengthsAreRefused) {
  for (const std::int64_t a : {-(1LL << 47), -1LL, 0LL, (1LL << 47) - 1}) {
    ParamExecuteOpcodeRequest req;
    ASSERT_TRUE(ParamExecuteOpcodeRequest::decode(encoded(ParamExecuteOpcodeRequest{255, a}), req));
    EXPECT_EQ(req.argument, a);
    EXPECT_EQ(req.opcode, 255);
    ParamExecuteOpcodeResponse resp;
    ASSERT_TRUE(
        ParamExecuteOpcodeResponse::decode(encoded(ParamExecuteOpcodeResponse{a, true}), resp));
    EXPECT_EQ(resp.argument, a);
  }
  ParamExecuteOpcodeRequest req;
  ParamExecuteOpcodeResponse resp;
  for (const std::size_t n : {0u, 6u, 8u}) {
    EXPECT_FALSE(ParamExecuteOpcodeRequest::decode(Bytes(n, 0), req)) << n;
    EXPECT_FALSE(ParamExecuteOpcodeResponse::decode(Bytes(n, 0), resp)) << n;
  }
  EXPECT_EQ(test::encodeInto(ParamExecuteOpcodeRequest{}, 6), kEncodeError);
  EXPECT_EQ(test::encodeInto(ParamExecuteOpcodeResponse{}, 6), kEncodeError);
}

}  // namespace
}  // namespace ssl::hal::dronecan
