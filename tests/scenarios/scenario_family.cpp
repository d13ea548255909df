// scenario-family: Monte-Carlo families of closed-loop runs (issue 16). Each seed draws a
// world (start range, bearing, heading and depth offsets, current and gusts, turbidity)
// that no scenario file holds, runs the service lock-step on it (scenario_runner, the
// Starbug and its tuning), and judges it with the scenarios' criteria; the causes of the
// failures are classified. A tool for the figures of docs/measurements.md, not a test.
//
// usage: scenario-family FAMILY [--seeds N] [--first S] [--dir DIR] [--mismatch[=KIND]]
//                        [--config FILE]
//   FAMILY: standoff (2 m, current 0-0.35 m/s), dock (current 0-0.2 m/s), dock_current
//   (0.2-0.35 m/s). Prints one line per seed and a summary; writes the drawn worlds to DIR
//   (default: the build's scenarios/family/).
//   --mismatch: each seed also draws how the simulated vehicle differs from the service's
//   configuration (the world file's vehicle_errors, issue 16): focal length +-3%, principal
//   point +-5 px, a lens distortion the configuration lacks, the camera mounted 2 deg off,
//   thruster gains +-20% with one thruster at 50%, a gyro bias. --mismatch=KIND draws one
//   of them only (focal, principal, distortion, mount, thrust, gyro). The mismatch is drawn
//   from its own stream: a seed's world (start, current, water) is the same with and without.
//   --config: the service's configuration (default config/auv-homing.yaml, the Starbug's
//   nominal values; e.g. config/auv-homing-vehicle.yaml, the vehicle's).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include "scenario_runner.hpp"

namespace {

using ssl::control::HomingState;
using ssl::scenarios::RunResult;
using ssl::scenarios::Sample;

constexpr double kDeg = std::numbers::pi / 180.0;

struct Family {
  double standoff_m = 2.0;
  double duration_s = 120.0;
  double current_min_m_s = 0.0;
  double current_max_m_s = 0.35;
};

const std::map<std::string, Family>& families() {
  static const std::map<std::string, Family> f{
      {"standoff", {2.0, 120.0, 0.0, 0.35}},
      {"dock", {0.0, 60.0, 0.0, 0.2}},
      {"dock_current", {0.0, 60.0, 0.2, 0.35}},
  };
  return f;
}

// The drawn world, as the families give it.
struct Draw {
  double range_m, bearing_deg, heading_off_deg, depth_off_m;
  double current_m_s, current_dir_deg, attenuation_per_m;
};

Draw draw(const Family& f, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  const auto u = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  Draw d{};
  d.range_m = u(2.0, 10.0);
  d.bearing_deg = u(-60.0, 60.0);  // where the vehicle is, seen from the target's normal
  d.heading_off_deg = u(-45.0, 45.0);
  d.depth_off_m = u(-1.5, 1.5);
  d.current_m_s = u(f.current_min_m_s, f.current_max_m_s);
  d.current_dir_deg = u(-180.0, 180.0);
  d.attenuation_per_m = u(0.05, 0.5);
  return d;
}

// The model mismatch of a seed (sim::VehicleErrors as the world file writes it).
struct Mismatch {
  bool focal = false, principal = false, distortion = false, mount = false, thrust = false,
       gyro = false;
  double focal_scale = 1.0;
  double cx_px = 0.0, cy_px = 0.0;
  double k1 = 0.0;
  double mount_deg[3] = {0.0, 0.0, 0.0};  // heading, pitch, roll
  double gain[5] = {1.0, 1.0, 1.0, 1.0, 1.0};
  int weak = -1;  // the thruster at 50%
  double gyro_deg_s[3] = {0.0, 0.0, 0.0};
  [[nodiscard]] bool any() const {
    return focal || principal || distortion || mount || thrust || gyro;
  }
};

const char* const kMismatchKinds[] = {"focal", "principal", "distortion",
                                      "mount", "thrust",    "gyro"};

// Draws the kinds `kinds` names ("all" or one of kMismatchKinds), from a stream of its own.
Mismatch drawMismatch(const std::string& kinds, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ULL + 91);
  const auto u = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  // A unit vector, uniform on the sphere.
  const auto direction = [&](double out[3], double length) {
    const double z = u(-1.0, 1.0), a = u(-std::numbers::pi, std::numbers::pi);
    const double r = std::sqrt(1.0 - z * z);
    out[0] = length * r * std::cos(a);
    out[1] = length * r * std::sin(a);
    out[2] = length * z;
  };
  Mismatch m;
  const auto on = [&kinds](const char* k) { return kinds == "all" || kinds == k; };
  // Every value is drawn whether or not it is used, so a kind's value is the same alone and
  // with the others.
  m.focal_scale = u(0.97, 1.03);
  m.cx_px = u(-5.0, 5.0);
  m.cy_px = u(-5.0, 5.0);
  // Barrel or pincushion (a flat port's refraction gives the latter), 5-15% at r = 1: the
  // image corners (r = 0.8) move 8-25 px.
  m.k1 = (u(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * u(0.05, 0.15);
  direction(m.mount_deg, 2.0);
  for (double& g : m.gain) g = u(0.8, 1.2);
  const int weak = std::min(4, static_cast<int>(u(0.0, 5.0)));
  double gyro[3];
  direction(gyro, 0.5);
  m.focal = on("focal");
  m.principal = on("principal");
  m.distortion = on("distortion");
  m.mount = on("mount");
  m.thrust = on("thrust");
  m.gyro = on("gyro");
  if (!m.focal) m.focal_scale = 1.0;
  if (!m.principal) m.cx_px = m.cy_px = 0.0;
  if (!m.distortion) m.k1 = 0.0;
  if (!m.mount) m.mount_deg[0] = m.mount_deg[1] = m.mount_deg[2] = 0.0;
  if (m.thrust) {
    m.weak = weak;
    m.gain[weak] = 0.5;
  } else {
    for (double& g : m.gain) g = 1.0;
  }
  for (int i = 0; i < 3; ++i) m.gyro_deg_s[i] = m.gyro ? gyro[i] : 0.0;
  return m;
}

std::string mismatchYaml(const Mismatch& m) {
  if (!m.any()) return "";
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "vehicle_errors:   # the simulated Starbug against its file (scenario-family --mismatch)\n"
      "  focal_scale: %.4f\n"
      "  principal_point_px: [%.2f, %.2f]\n"
      "  distortion: [%.4f, 0.0, 0.0, 0.0, 0.0]\n"
      "  mount_deg: [%.3f, %.3f, %.3f]\n"
      "  thrust_gain: [%.3f, %.3f, %.3f, %.3f, %.3f]\n"
      "  gyro_bias_deg_s: [%.3f, %.3f, %.3f]\n",
      m.focal_scale, m.cx_px, m.cy_px, m.k1, m.mount_deg[0], m.mount_deg[1], m.mount_deg[2],
      m.gain[0], m.gain[1], m.gain[2], m.gain[3], m.gain[4], m.gyro_deg_s[0], m.gyro_deg_s[1],
      m.gyro_deg_s[2]);
  return buf;
}

// What the seed's line says of it.
std::string describe(const Mismatch& m) {
  std::string out;
  char buf[160];
  const auto add = [&out](const char* text) {
    out += (out.empty() ? "" : ", ") + std::string(text);
  };
  if (m.focal) {
    std::snprintf(buf, sizeof buf, "focal x%.3f", m.focal_scale);
    add(buf);
  }
  if (m.principal) {
    std::snprintf(buf, sizeof buf, "pp %+.1f,%+.1f px", m.cx_px, m.cy_px);
    add(buf);
  }
  if (m.distortion) {
    std::snprintf(buf, sizeof buf, "k1 %+.3f", m.k1);
    add(buf);
  }
  if (m.mount) {
    std::snprintf(buf, sizeof buf, "mount %+.1f,%+.1f,%+.1f deg", m.mount_deg[0], m.mount_deg[1],
                  m.mount_deg[2]);
    add(buf);
  }
  if (m.thrust) {
    std::snprintf(buf, sizeof buf, "thrust %.2f %.2f %.2f %.2f %.2f", m.gain[0], m.gain[1],
                  m.gain[2], m.gain[3], m.gain[4]);
    add(buf);
  }
  if (m.gyro) {
    std::snprintf(buf, sizeof buf, "gyro %+.2f,%+.2f,%+.2f deg/s", m.gyro_deg_s[0], m.gyro_deg_s[1],
                  m.gyro_deg_s[2]);
    add(buf);
  }
  return out;
}

// The target's depth, which is also the search's (the mission gives the depth band: a
// search at another depth is a test of the camera's vertical field of view, not of homing).
constexpr double kTargetDepthM = 2.0;

// The world file (app/sim_io's format): the target at (20, 0), kTargetDepthM deep, its face
// looking south (heading 0); the vehicle in front of it.
std::string worldYaml(const Draw& d, const Mismatch& m) {
  const double tx = 20.0, ty = 0.0, tz = kTargetDepthM;
  const double b = d.bearing_deg * kDeg;
  const double vx = tx - d.range_m * std::cos(b);
  const double vy = ty + d.range_m * std::sin(b);
  const double vz = std::max(0.5, tz + d.depth_off_m);
  const double to_target_deg = std::atan2(ty - vy, tx - vx) / kDeg;
  const double c = d.current_dir_deg * kDeg;
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "# drawn by scenario-family\n"
                "step_ms: 2\n"
                "environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, "
                "surface_pressure_pa: 101325}\n"
                "optics: {attenuation_per_m: %.3f, backscatter_dn: %.0f}\n"
                "current: {mean_m_s: [%.4f, %.4f, 0.0], gust_sigma_m_s: %.4f, gust_period_s: 8.0}\n"
                "start: {position_m: [%.3f, %.3f, %.3f], heading_deg: %.2f}\n"
                "target:\n"
                "  geometry: a3-default\n"
                "  position_m: [%.1f, %.1f, %.1f]\n"
                "  heading_deg: 0\n"
                "  sway: {translation_m: 0.02, rotation_deg: 3.0, period_s: 5.0}\n"
                "schedule: []\n",
                d.attenuation_per_m, 60.0 + 60.0 * d.attenuation_per_m / 0.5,
                d.current_m_s * std::cos(c), d.current_m_s * std::sin(c), 0.2 * d.current_m_s, vx,
                vy, vz, to_target_deg + d.heading_off_deg, tx, ty, tz);
  return buf + mismatchYaml(m);
}

std::optional<double> firstIn(const RunResult& run, HomingState s) {
  for (const Sample& x : run.samples) {
    if (x.state == s) return x.t_s;
  }
  return std::nullopt;
}

// The verdict and its cause.
struct Verdict {
  bool pass = false;
  std::string what;
  bool held = false;  // dock: DOCKED and in contact for the 10 s after the dock
};

Verdict judgeStandoff(const RunResult& run, double standoff_m) {
  if (!firstIn(run, HomingState::kAlign)) return {false, "detection: never seen"};
  if (!firstIn(run, HomingState::kHome)) return {false, "control: seen, never HOME"};
  // Held: the last 10 s all in HOME within 0.2 m of the stand-off.
  const double end_s = run.samples.back().t_s;
  int n = 0, ok = 0;
  double worst = 0.0;
  for (const Sample& s : run.samples) {
    if (s.t_s < end_s - 10.0) continue;
    ++n;
    const double e = std::abs(s.true_range_m - standoff_m);
    worst = std::max(worst, e);
    ok += s.state == HomingState::kHome && e <= 0.2 ? 1 : 0;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "last 10 s: %d/%d in HOME within 0.2 m (worst %.2f m)", ok, n,
                worst);
  return {ok == n, ok == n ? buf : std::string("tracking/control: ") + buf};
}

Verdict judgeDock(const RunResult& run) {
  if (!firstIn(run, HomingState::kAlign)) return {false, "detection: never seen"};
  if (!firstIn(run, HomingState::kHome)) return {false, "control: seen, never HOME"};
  const std::optional<ssl::scenarios::DockHold> h = ssl::scenarios::dockHold(run, 10.0, 300, 0.1);
  if (!h) {
    double closest = 1e9;
    for (const Sample& s : run.samples) closest = std::min(closest, s.nose_to_target_m);
    char buf[160];
    std::snprintf(buf, sizeof buf, "control: no contact (nose came within %.2f m)", closest);
    return {false, buf};
  }
  // The contact speed and the 10 s hold, reported beside the verdict (the docking criterion).
  const Sample& docked = run.samples[h->first];
  char buf[200];
  std::snprintf(
      buf, sizeof buf, "DOCKED %.1f s, nose %.3f m, contact %.2f m/s, held %d/%d of the next 10 s",
      docked.t_s, docked.nose_to_target_m, h->contact_speed_m_s, h->docked_in_contact, h->samples);
  const bool pass = docked.nose_to_target_m <= 0.1;
  return {pass, pass ? buf : std::string("control: off-centre: ") + buf,
          h->samples > 0 && h->docked_in_contact == h->samples};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || families().count(argv[1]) == 0) {
    std::fprintf(stderr,
                 "usage: scenario-family standoff|dock|dock_current [--seeds N] [--first S] "
                 "[--dir DIR] [--mismatch[=focal|principal|distortion|mount|thrust|gyro]] "
                 "[--config FILE]\n");
    return 2;
  }
  const std::string name = argv[1];
  const Family& family = families().at(name);
  int seeds = 32;
  std::uint64_t first = 1;
  std::string dir = std::string(SSL_BINARY_DIR) + "/scenarios/family";
  std::string mismatch;  // empty: none; "all" or one kind
  std::string config;    // empty: the runner's default (config/auv-homing.yaml)
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--first" && i + 1 < argc) {
      first = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--mismatch") {
      mismatch = "all";
    } else if (a.rfind("--mismatch=", 0) == 0 &&
               std::count(std::begin(kMismatchKinds), std::end(kMismatchKinds), a.substr(11)) ==
                   1) {
      mismatch = a.substr(11);
    } else if (a == "--config" && i + 1 < argc) {
      config = std::filesystem::absolute(argv[++i]).string();
    } else {
      std::fprintf(stderr, "scenario-family: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  std::printf("%s: service configuration %s; model mismatch: %s\n", name.c_str(),
              (config.empty() ? ssl::scenarios::defaultServiceConfig() : config).c_str(),
              mismatch.empty() ? "none" : mismatch.c_str());
  int passed = 0;
  int contact_held = 0;
  std::map<std::string, int> causes;
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
    const Draw d = draw(family, seed);
    const Mismatch m = mismatch.empty() ? Mismatch{} : drawMismatch(mismatch, seed);
    ssl::scenarios::ScenarioSpec spec;
    spec.name = name + "-" + std::to_string(seed);
    spec.world_path = dir + "/" + spec.name + ".yaml";
    spec.vehicle_path = std::string(SSL_SOURCE_DIR) + "/sim/config/starbug.yaml";
    spec.standoff_m = family.standoff_m;
    spec.duration_s = family.duration_s;
    spec.config_path = config;
    std::ofstream(spec.world_path) << worldYaml(d, m);
    const ssl::Result<RunResult> run = ssl::scenarios::runScenario(
        spec, seed, {},
        [](ssl::auv_homing::ServiceParams& p) { p.controller.search.depths_m = {kTargetDepthM}; });
    if (!run) {
      std::printf("%s seed %llu: error: %s\n", name.c_str(), static_cast<unsigned long long>(seed),
                  run.error().message.c_str());
      ++causes["error"];
      continue;
    }
    const Verdict v =
        family.standoff_m > 0.0 ? judgeStandoff(*run, family.standoff_m) : judgeDock(*run);
    passed += v.pass ? 1 : 0;
    if (!v.pass) ++causes[v.what.substr(0, v.what.find(':'))];
    contact_held += v.held ? 1 : 0;
    std::printf(
        "%s seed %llu: %s | range %.1f m, bearing %+.0f deg, heading %+.0f deg, depth %+.1f m, "
        "current %.2f m/s from %+.0f deg, attenuation %.2f /m%s%s | %s\n",
        name.c_str(), static_cast<unsigned long long>(seed), v.pass ? "pass" : "FAIL", d.range_m,
        d.bearing_deg, d.heading_off_deg, d.depth_off_m, d.current_m_s, d.current_dir_deg,
        d.attenuation_per_m, m.any() ? " | mismatch: " : "", describe(m).c_str(), v.what.c_str());
    std::fflush(stdout);
  }
  std::printf("summary: %s: %d/%d pass", name.c_str(), passed, seeds);
  for (const auto& [cause, n] : causes) std::printf("; %s %d", cause.c_str(), n);
  if (family.standoff_m == 0.0) std::printf("; contact held 10 s: %d", contact_held);
  std::printf("\n");
  return 0;
}
