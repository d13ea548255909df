// Writes the binary seed corpora: DroneCAN payloads and traces of each message, V4L2 buffers.
#include <turbojpeg.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "hal/can_frame.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/node_id_allocation.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/restart_node.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace {

namespace dc = ssl::hal::dronecan;
using ssl::hal::CanFrame;

void writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// One 14-byte record of dronecan_transfer_fuzzer's trace format (see that file).
void appendRecord(std::vector<std::uint8_t>& trace, const CanFrame& f, std::int8_t dt_10ms) {
  for (int i = 0; i < 4; ++i) trace.push_back(static_cast<std::uint8_t>(f.id >> (8 * i)));
  trace.push_back(f.dlc);
  for (std::size_t i = 0; i < CanFrame::kMaxDlc; ++i) trace.push_back(f.data[i]);
  trace.push_back(static_cast<std::uint8_t>(dt_10ms));
}

// The payload alone (decode corpus) and two transfers of it from one node (transfer corpus:
// ids 0 and 1, 10 ms apart, so the second is not a duplicate).
template <typename Msg>
void seeds(const std::string& dir, const std::string& name, const Msg& m, std::uint8_t node) {
  std::array<std::uint8_t, 256> buf{};
  const std::size_t n = m.encode(buf);
  if (n == dc::kEncodeError) {
    std::fprintf(stderr, "%s: encode failed\n", name.c_str());
    return;
  }
  const std::vector<std::uint8_t> payload(buf.begin(), buf.begin() + static_cast<long>(n));
  writeFile(dir + "/dronecan_decode/" + name, payload);
  std::vector<std::uint8_t> trace;
  for (std::uint8_t tid = 0; tid < 2; ++tid) {
    std::array<CanFrame, 32> frames{};
    const dc::MessageHeader h{16, Msg::kType.id, Msg::kType.signature, node, tid};
    const std::size_t count = dc::encodeTransfer(h, payload, frames);
    for (std::size_t i = 0; i < count; ++i) appendRecord(trace, frames[i], i == 0 ? 1 : 0);
  }
  writeFile(dir + "/dronecan_transfer/" + name, trace);
}

// A service request or response: the decode corpus only (the transfer fuzzer takes messages).
template <typename Body>
void decodeSeed(const std::string& dir, const std::string& name, const Body& b) {
  std::array<std::uint8_t, 512> buf{};
  const std::size_t n = b.encode(buf);
  if (n == dc::kEncodeError) {
    std::fprintf(stderr, "%s: encode failed\n", name.c_str());
    return;
  }
  writeFile(dir + "/dronecan_decode/" + name,
            std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n)));
}

// The node-service and protocol types, with the field values of the pydronecan vectors of
// tests/unit/hal/dronecan_*_msg_test.cpp (so these seeds are those bytes).
void protocolSeeds(const std::string& dir) {
  namespace msg = dc::msg;
  msg::GetNodeInfoResponse info;
  info.status.uptime_sec = 0x12345678;
  info.status.health = msg::NodeHealth::kError;
  info.status.mode = msg::NodeMode::kInitialization;
  info.status.sub_mode = 5;
  info.status.vendor_specific_status_code = 0xBEEF;
  info.software_version = {1, 2, 3, 0xDEADBEEF, 0x0123456789ABCDEFull};
  info.hardware_version.major = 3;
  info.hardware_version.minor = 4;
  for (std::size_t i = 0; i < 16; ++i) {
    info.hardware_version.unique_id[i] = static_cast<std::uint8_t>(0x10 + i);
  }
  info.hardware_version.certificate_of_authenticity[0] = 0xC0;
  info.hardware_version.certificate_of_authenticity[1] = 0xFF;
  info.hardware_version.certificate_of_authenticity[2] = 0xEE;
  info.hardware_version.certificate_length = 3;
  (void)info.setName("org.ssl.auv");
  decodeSeed(dir, "get_node_info_response", info);

  decodeSeed(dir, "restart_node_request", msg::RestartNodeRequest{msg::RestartNode::kMagicNumber});
  decodeSeed(dir, "restart_node_response", msg::RestartNodeResponse{true});

  msg::ParamGetSetRequest get_string;
  get_string.index = 0x1ABC;
  (void)get_string.value.setString("on");
  (void)get_string.setName("LED_MODE");
  decodeSeed(dir, "param_get_set_request_string", get_string);
  msg::ParamGetSetRequest get_integer;
  get_integer.index = 7;
  get_integer.value = msg::ParamValue::ofInteger(-2);
  (void)get_integer.setName("N");
  decodeSeed(dir, "param_get_set_request_integer", get_integer);
  msg::ParamGetSetRequest get_empty;
  (void)get_empty.setName("EMPTY");
  decodeSeed(dir, "param_get_set_request_empty", get_empty);
  msg::ParamGetSetResponse set_real;
  set_real.value = msg::ParamValue::ofReal(1.5f);
  set_real.default_value = msg::ParamValue::ofReal(-0.25f);
  set_real.max_value = msg::ParamNumericValue::ofReal(100.0f);
  set_real.min_value = msg::ParamNumericValue::ofInteger(-5);
  (void)set_real.setName("GAIN");
  decodeSeed(dir, "param_get_set_response_real", set_real);
  msg::ParamGetSetResponse set_bool;
  set_bool.value = msg::ParamValue::ofBoolean(true);
  (void)set_bool.setName("ARM");
  decodeSeed(dir, "param_get_set_response_bool", set_bool);

  decodeSeed(dir, "param_execute_opcode_request",
             msg::ParamExecuteOpcodeRequest{msg::ParamExecuteOpcode::kOpcodeErase, -123456789012});
  decodeSeed(dir, "param_execute_opcode_response",
             msg::ParamExecuteOpcodeResponse{0x7FFFFFFFFFFF, true});

  msg::LogMessage log;
  log.level = msg::LogMessage::Level::kWarning;
  (void)log.setSource("homing");
  (void)log.setText("depth lost");
  seeds(dir, "log_message", log, 10);

  msg::NodeIdAllocation alloc;
  alloc.node_id = 125;
  alloc.first_part_of_unique_id = true;
  for (std::size_t i = 0; i < 6; ++i) alloc.unique_id[i] = static_cast<std::uint8_t>(0xA0 + i);
  alloc.unique_id_length = 6;
  seeds(dir, "node_id_allocation", alloc, 10);
  msg::NodeIdAllocation alloc_full;
  for (std::size_t i = 0; i < 16; ++i) alloc_full.unique_id[i] = static_cast<std::uint8_t>(i + 1);
  alloc_full.unique_id_length = 16;
  seeds(dir, "node_id_allocation_full", alloc_full, 10);
}

// One input of v4l2_frame_fuzzer (see that file for the header): format index, size, the
// driver's figures, then the mapped buffer.
void frameSeed(const std::string& path, std::uint8_t format, int w, int h, std::uint32_t bpl,
               std::uint32_t sizeimage, std::uint32_t bytesused, bool error_flag,
               const std::vector<std::uint8_t>& buffer) {
  std::vector<std::uint8_t> in;
  in.push_back(format);
  for (const int v : {w - 1, h - 1}) {
    in.push_back(static_cast<std::uint8_t>(v & 0xFF));
    in.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  for (const std::uint32_t v : {bpl, sizeimage, bytesused}) {
    for (int i = 0; i < 4; ++i) in.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  in.push_back(error_flag ? 1 : 0);
  in.insert(in.end(), buffer.begin(), buffer.end());
  writeFile(path, in);
}

std::vector<std::uint8_t> ramp(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7);
  return v;
}

// A JPEG as webcams send it (libjpeg-turbo, quality 90), `subsamp` TJSAMP_422 or TJSAMP_GRAY.
std::vector<std::uint8_t> jpeg(int w, int h, int subsamp) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 5);
  tjhandle t = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  std::vector<std::uint8_t> bytes;
  if (tjCompress2(t, rgb.data(), w, 0, h, TJPF_RGB, &out, &size, subsamp, 90, 0) == 0) {
    bytes.assign(out, out + size);
  }
  tjFree(out);
  tjDestroy(t);
  return bytes;
}

void v4l2Seeds(const std::string& dir) {
  const std::string d = dir + "/v4l2_frame/";
  // Indices into v4l2_frame_fuzzer's kFormats: 0 GREY, 1 NV12, 2 YU12, 3 YUYV, 4 UYVY, 5 MJPG.
  frameSeed(d + "grey_8x4", 0, 8, 4, 8, 32, 32, false, ramp(32));
  frameSeed(d + "grey_8x4_error_flag", 0, 8, 4, 8, 32, 32, true, ramp(32));
  frameSeed(d + "nv12_8x4_stride16", 1, 8, 4, 16, 96, 96, false, ramp(96));
  frameSeed(d + "yu12_6x4", 2, 6, 4, 6, 36, 36, false, ramp(36));
  frameSeed(d + "yuyv_8x4", 3, 8, 4, 16, 64, 64, false, ramp(64));
  frameSeed(d + "uyvy_6x3_stride16_short", 4, 6, 3, 16, 48, 40, false, ramp(48));
  for (const auto& [name, w, h, subsamp] : {std::tuple{"mjpeg_16x8_422", 16, 8, TJSAMP_422},
                                            std::tuple{"mjpeg_8x8_grey", 8, 8, TJSAMP_GRAY}}) {
    std::vector<std::uint8_t> buffer = jpeg(w, h, subsamp);
    const auto used = static_cast<std::uint32_t>(buffer.size());
    buffer.resize(buffer.size() + 64, 0);  // the mapped buffer is larger than the frame
    frameSeed(d + name, 5, w, h, 0, 4096, used, false, buffer);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr,
                 "usage: %s CORPUS_DIR (dronecan_decode/, dronecan_transfer/, v4l2_frame/)\n",
                 argv[0]);
    return 2;
  }
  const std::string dir = argv[1];

  dc::msg::AhrsSolution ahrs;
  ahrs.timestamp_usec = 123456789;
  ahrs.orientation_xyzw = {0.01f, -0.02f, 0.7f, 0.71f};
  ahrs.orientation_covariance.count = 1;
  ahrs.orientation_covariance.value[0] = 0.001f;
  ahrs.angular_velocity_rad_s = {0.01f, 0.0f, -0.2f};
  ahrs.linear_acceleration_m_s2 = {0.1f, 0.0f, 9.81f};
  seeds(dir, "ahrs_solution", ahrs, 10);

  dc::msg::RawImu imu;
  imu.timestamp_usec = 987654321;
  imu.integration_interval_s = 0.01f;
  imu.rate_gyro_latest_rad_s = {0.01f, -0.01f, 0.2f};
  imu.accelerometer_latest_m_s2 = {0.0f, 0.1f, 9.8f};
  imu.covariance_count = 3;
  imu.covariance[0] = imu.covariance[1] = imu.covariance[2] = 0.01f;
  seeds(dir, "raw_imu", imu, 10);

  dc::msg::EscStatus esc;
  esc.error_count = 2;
  esc.voltage_v = 16.2f;
  esc.current_a = 3.5f;
  esc.temperature_k = 300.0f;
  esc.rpm = -1500;
  esc.power_rating_pct = 40;
  esc.esc_index = 3;
  seeds(dir, "esc_status", esc, 23);

  dc::msg::RawCommand cmd;
  cmd.count = 6;
  cmd.cmd = {-8192, -100, 0, 100, 4000, 8191};
  seeds(dir, "raw_command", cmd, 1);

  dc::msg::NodeStatus status;
  status.uptime_sec = 3600;
  status.health = dc::msg::NodeHealth::kWarning;
  status.sub_mode = 2;
  status.vendor_specific_status_code = 0xBEEF;
  seeds(dir, "node_status", status, 11);

  dc::msg::KeyValue kv;
  kv.value = 312.0f;
  (void)kv.setKey("collision_adc");
  seeds(dir, "key_value", kv, 12);

  dc::msg::StaticPressure pressure;
  pressure.static_pressure_pa = 111325.0f;
  pressure.static_pressure_variance_pa2 = 4.0f;
  seeds(dir, "static_pressure", pressure, 11);

  dc::msg::StaticTemperature temperature;
  temperature.static_temperature_k = 288.15f;
  temperature.static_temperature_variance_k2 = 0.25f;
  seeds(dir, "static_temperature", temperature, 11);

  protocolSeeds(dir);
  v4l2Seeds(dir);
  return 0;
}
