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
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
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

  v4l2Seeds(dir);
  return 0;
}
