// uavcan.protocol.GetNodeInfo and RestartNode: round trips at the limits, refusal of malformed
// payloads, and byte-exact vectors from pydronecan.
//
// The reference vectors were produced with pydronecan 1.0.27 (github dronecan/pydronecan,
// run against the dronecan/DSDL definitions): fill the Request/Response object, then
// bytes_from_bits(obj._pack(tao=True)), which is what its transport sends on classic CAN.
#include <gtest/gtest.h>

#include <string>

#include "dronecan_msg_bytes.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/restart_node.hpp"

namespace ssl::hal::dronecan {
namespace {

using msg::GetNodeInfo;
using msg::GetNodeInfoRequest;
using msg::GetNodeInfoResponse;
using msg::RestartNode;
using msg::RestartNodeRequest;
using msg::RestartNodeResponse;
using test::Bytes;
using test::encoded;
using test::fromHex;
using test::prefix;

TEST(GetNodeInfoMsg, TypeFigures) {
  EXPECT_EQ(GetNodeInfo::kType.id, 1);
  EXPECT_EQ(GetNodeInfo::kType.signature, 0xEE468A8121C46A9Eull);  // pydronecan's
  EXPECT_EQ(GetNodeInfo::kType.max_request_bytes, 0u);
  // pydronecan's get_max_bitlen_response() is 3015 bits, which counts the name's 7-bit length
  // prefix; the tail array drops it: 3008 bits.
  EXPECT_EQ(GetNodeInfo::kType.max_response_bytes, 3008u / 8);
  // A wrong definition hashes to another value (the header's static_assert would fire).
  EXPECT_NE(dsdlSignature(GetNodeInfo::kNormalizedDefinition),
            dsdlSignature("uavcan.protocol.GetNodeInfo\n---\nsaturated uint8[<=80] name"));
}

TEST(GetNodeInfoMsg, RequestIsEmpty) {
  GetNodeInfoRequest req;
  std::array<std::uint8_t, 1> buf{};
  EXPECT_EQ(req.encode(buf), 0u);
  EXPECT_EQ(req.encode({}), 0u);
  EXPECT_TRUE(GetNodeInfoRequest::decode({}, req));
  EXPECT_FALSE(GetNodeInfoRequest::decode(Bytes{0x00}, req));
}

GetNodeInfoResponse referenceResponse() {
  GetNodeInfoResponse r;
  r.status.uptime_sec = 0x12345678;
  r.status.health = msg::NodeHealth::kError;
  r.status.mode = msg::NodeMode::kInitialization;
  r.status.sub_mode = 5;
  r.status.vendor_specific_status_code = 0xBEEF;
  r.software_version.major = 1;
  r.software_version.minor = 2;
  r.software_version.optional_field_flags = msg::SoftwareVersion::kOptionalFieldFlagVcsCommit |
                                            msg::SoftwareVersion::kOptionalFieldFlagImageCrc;
  r.software_version.vcs_commit = 0xDEADBEEF;
  r.software_version.image_crc = 0x0123456789ABCDEFull;
  r.hardware_version.major = 3;
  r.hardware_version.minor = 4;
  for (std::size_t i = 0; i < 16; ++i) {
    r.hardware_version.unique_id[i] = static_cast<std::uint8_t>(0x10 + i);
  }
  r.hardware_version.certificate_of_authenticity[0] = 0xC0;
  r.hardware_version.certificate_of_authenticity[1] = 0xFF;
  r.hardware_version.certificate_of_authenticity[2] = 0xEE;
  r.hardware_version.certificate_length = 3;
  EXPECT_TRUE(r.setName("org.ssl.auv"));
  return r;
}

// pydronecan: the response above (status, versions, unique_id 0x10..0x1F, certificate
// C0 FF EE, name "org.ssl.auv").
const Bytes reference_response = fromHex(
    "785634128DEFBE010203EFBEADDEEFCDAB896745230103041011121314151617"
    "18191A1B1C1D1E1F03C0FFEE6F72672E73736C2E617576");

TEST(GetNodeInfoMsg, ResponseMatchesPydronecan) {
  EXPECT_EQ(encoded(referenceResponse()), reference_response);

  GetNodeInfoResponse d;
  ASSERT_TRUE(GetNodeInfoResponse::decode(reference_response, d));
  EXPECT_EQ(d.status.uptime_sec, 0x12345678u);
  EXPECT_EQ(d.status.health, msg::NodeHealth::kError);
  EXPECT_EQ(d.status.mode, msg::NodeMode::kInitialization);
  EXPECT_EQ(d.status.sub_mode, 5);
  EXPECT_EQ(d.status.vendor_specific_status_code, 0xBEEF);
  EXPECT_EQ(d.software_version.major, 1);
  EXPECT_EQ(d.software_version.minor, 2);
  EXPECT_EQ(d.software_version.optional_field_flags, 3);
  EXPECT_EQ(d.software_version.vcs_commit, 0xDEADBEEFu);
  EXPECT_EQ(d.software_version.image_crc, 0x0123456789ABCDEFull);
  EXPECT_EQ(d.hardware_version.major, 3);
  EXPECT_EQ(d.hardware_version.minor, 4);
  EXPECT_EQ(d.hardware_version.unique_id[0], 0x10);
  EXPECT_EQ(d.hardware_version.unique_id[15], 0x1F);
  ASSERT_EQ(d.hardware_version.certificate_length, 3u);
  EXPECT_EQ(d.hardware_version.certificate_of_authenticity[2], 0xEE);
  EXPECT_EQ(d.nameView(), "org.ssl.auv");
}

// pydronecan: every field at its maximum: uptime 0xFFFFFFFF, health 3, mode 7, sub_mode 7,
// vendor code 0xFFFF; software 255.254 flags 3, vcs 0xFFFFFFFF, crc all ones; hardware 255.0,
// unique_id all 0xFF, a 255-byte certificate (byte i = 3i mod 256); an 80-character name
// ("abc...z" repeated). 376 bytes: the longest response.
const Bytes full_response_bytes = fromHex(
    "FFFFFFFFFFFFFFFFFE03FFFFFFFFFFFFFFFFFFFFFFFFFF00FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF000306"
    "090C0F1215181B1E2124272A2D303336393C3F4245484B4E5154575A5D606366696C6F7275787B7E8184878A"
    "8D909396999C9FA2A5A8ABAEB1B4B7BABDC0C3C6C9CCCFD2D5D8DBDEE1E4E7EAEDF0F3F6F9FCFF0205080B0E"
    "1114171A1D202326292C2F3235383B3E4144474A4D505356595C5F6265686B6E7174777A7D808386898C8F92"
    "95989B9EA1A4A7AAADB0B3B6B9BCBFC2C5C8CBCED1D4D7DADDE0E3E6E9ECEFF2F5F8FBFE0104070A0D101316"
    "191C1F2225282B2E3134373A3D404346494C4F5255585B5E6164676A6D707376797C7F8285888B8E9194979A"
    "9DA0A3A6A9ACAFB2B5B8BBBEC1C4C7CACDD0D3D6D9DCDFE2E5E8EBEEF1F4F7FA6162636465666768696A6B6C"
    "6D6E6F707172737475767778797A6162636465666768696A6B6C6D6E6F707172737475767778797A61626364"
    "65666768696A6B6C6D6E6F707172737475767778797A6162");

GetNodeInfoResponse fullResponse() {
  GetNodeInfoResponse r;
  r.status.uptime_sec = 0xFFFFFFFF;
  r.status.health = msg::NodeHealth::kCritical;
  r.status.mode = msg::NodeMode::kOffline;
  r.status.sub_mode = 7;
  r.status.vendor_specific_status_code = 0xFFFF;
  r.software_version = {255, 254, 3, 0xFFFFFFFF, ~0ull};
  r.hardware_version.major = 255;
  r.hardware_version.unique_id.fill(0xFF);
  for (std::size_t i = 0; i < 255; ++i) {
    r.hardware_version.certificate_of_authenticity[i] = static_cast<std::uint8_t>(i * 3);
  }
  r.hardware_version.certificate_length = 255;
  std::string name;
  for (int i = 0; i < 80; ++i) name.push_back(static_cast<char>('a' + i % 26));
  EXPECT_TRUE(r.setName(name));
  return r;
}

TEST(GetNodeInfoMsg, LongestResponseMatchesPydronecan) {
  ASSERT_EQ(full_response_bytes.size(), GetNodeInfo::kType.max_response_bytes);
  EXPECT_EQ(encoded(fullResponse()), full_response_bytes);
  GetNodeInfoResponse d;
  ASSERT_TRUE(GetNodeInfoResponse::decode(full_response_bytes, d));
  EXPECT_EQ(d.hardware_version.certificate_length, 255u);
  EXPECT_EQ(d.hardware_version.certificate_of_authenticity[254],
            static_cast<std::uint8_t>(254 * 3));
  EXPECT_EQ(d.name_length, 80u);
  EXPECT_EQ(d.status.mode, msg::NodeMode::kOffline);
  EXPECT_EQ(encoded(d), full_response_bytes);
  // One buffer byte short: refused, not cut.
  EXPECT_EQ(test::encodeInto(d, full_response_bytes.size() - 1), kEncodeError);
}

TEST(GetNodeInfoMsg, ShortestResponseRoundTrips) {
  // Empty certificate and name: 7 + 15 + 2 + 16 + 1 (the certificate's length) = 41 bytes.
  GetNodeInfoResponse r;
  const Bytes b = encoded(r);
  ASSERT_EQ(b.size(), 41u);
  EXPECT_EQ(b[40], 0x00);  // the certificate's length prefix (nested: kept)
  GetNodeInfoResponse d = fullResponse();
  ASSERT_TRUE(GetNodeInfoResponse::decode(b, d));
  EXPECT_EQ(d.hardware_version.certificate_length, 0u);
  EXPECT_EQ(d.name_length, 0u);
  EXPECT_EQ(d.status.uptime_sec, 0u);
}

TEST(GetNodeInfoMsg, ResponseRejectsMalformedPayloads) {
  GetNodeInfoResponse d;
  // Cut anywhere before the name: too short (the certificate says 3 bytes, then the name).
  for (std::size_t n = 0; n < reference_response.size() - 11; ++n) {
    EXPECT_FALSE(GetNodeInfoResponse::decode(prefix(reference_response, n), d)) << n;
  }
  // Cut inside the name: a shorter name, still valid (the tail array is the rest).
  ASSERT_TRUE(GetNodeInfoResponse::decode(prefix(reference_response, 50), d));
  EXPECT_EQ(d.nameView(), "org.ss");
  // One byte more than the longest: an 81-character name.
  Bytes longer = full_response_bytes;
  longer.push_back('x');
  EXPECT_FALSE(GetNodeInfoResponse::decode(longer, d));
  EXPECT_LE(d.name_length, GetNodeInfoResponse::kMaxName);  // never out of range
}

TEST(GetNodeInfoMsg, ResponseEncodeRefusesLengthsBeyondCapacity) {
  GetNodeInfoResponse r = referenceResponse();
  std::array<std::uint8_t, 512> buf{};
  r.name_length = 81;
  EXPECT_EQ(r.encode(buf), kEncodeError);
  r = referenceResponse();
  r.hardware_version.certificate_length = 256;
  EXPECT_EQ(r.encode(buf), kEncodeError);

  GetNodeInfoResponse n;
  EXPECT_TRUE(n.setName(std::string(80, 'n')));
  EXPECT_FALSE(n.setName(std::string(81, 'm')));
  EXPECT_EQ(n.nameView(), std::string(80, 'n'));  // unchanged
}

// --- RestartNode ----------------------------------------------------------------------

TEST(RestartNodeMsg, TypeFigures) {
  EXPECT_EQ(RestartNode::kType.id, 5);
  EXPECT_EQ(RestartNode::kType.signature, 0x569E05394A3017F0ull);  // pydronecan's
  EXPECT_EQ(RestartNode::kType.max_request_bytes, 5u);             // 40 bits
  EXPECT_EQ(RestartNode::kType.max_response_bytes, 1u);            // 1 bit
  EXPECT_EQ(RestartNode::kMagicNumber, 0xACCE551B1Eull);
}

TEST(RestartNodeMsg, MatchesPydronecan) {
  // pydronecan: Request(magic_number=0xACCE551B1E), Response(ok=True), and a magic number of
  // 2^64-1, which pydronecan saturates to 2^40-1.
  EXPECT_EQ(encoded(RestartNodeRequest{RestartNode::kMagicNumber}),
            (Bytes{0x1E, 0x1B, 0x55, 0xCE, 0xAC}));
  EXPECT_EQ(encoded(RestartNodeResponse{true}), Bytes{0x80});
  EXPECT_EQ(encoded(RestartNodeRequest{~0ull}), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(encoded(RestartNodeResponse{false}), Bytes{0x00});

  RestartNodeRequest req;
  ASSERT_TRUE(RestartNodeRequest::decode(Bytes{0x1E, 0x1B, 0x55, 0xCE, 0xAC}, req));
  EXPECT_EQ(req.magic_number, RestartNode::kMagicNumber);
  RestartNodeResponse resp;
  ASSERT_TRUE(RestartNodeResponse::decode(Bytes{0x80}, resp));
  EXPECT_TRUE(resp.ok);
  ASSERT_TRUE(RestartNodeResponse::decode(Bytes{0x7F}, resp));  // padding bits are ignored
  EXPECT_FALSE(resp.ok);
}

TEST(RestartNodeMsg, RejectsOtherLengths) {
  RestartNodeRequest req;
  EXPECT_FALSE(RestartNodeRequest::decode(Bytes(4, 0xAC), req));
  EXPECT_FALSE(RestartNodeRequest::decode(Bytes(6, 0xAC), req));
  EXPECT_FALSE(RestartNodeRequest::decode(Bytes{}, req));
  RestartNodeResponse resp;
  EXPECT_FALSE(RestartNodeResponse::decode(Bytes{}, resp));
  EXPECT_FALSE(RestartNodeResponse::decode(Bytes{0x80, 0x00}, resp));
  EXPECT_EQ(test::encodeInto(RestartNodeRequest{1}, 4), kEncodeError);
  EXPECT_EQ(test::encodeInto(RestartNodeResponse{true}, 0), kEncodeError);
}

}  // namespace
}  // namespace ssl::hal::dronecan
