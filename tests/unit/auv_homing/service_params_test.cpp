// ServiceParams from a configuration: what the file does not hold directly, but decides.
#include "service_params.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

// vision.arithmetic is the detector's, for the response (the service's detector) and the
// paper-mode M alike.
TEST(ServiceParams, TheVisionArithmeticIsTheDetectors) {
  for (const detect::Arithmetic a :
       {detect::Arithmetic::kAuto, detect::Arithmetic::kFloat, detect::Arithmetic::kInt16}) {
    config::ServiceConfig c;
    c.vision.arithmetic = a;
    const ServiceParams p = serviceParamsOf(c);
    EXPECT_EQ(p.detector.response.arithmetic, a);
    EXPECT_EQ(p.detector.paper.arithmetic, a);
    EXPECT_EQ(p.vision.arithmetic, a);
  }
}

// The shipped files' choices (docs/measurements.md says why), as the service builds them.
TEST(ServiceParams, TheShippedFilesChooseTheirArithmetic) {
  const std::string dir = std::string(SSL_SOURCE_DIR) + "/config/";
  const auto desk = config::loadServiceConfig(dir + "auv-homing.yaml");
  ASSERT_TRUE(desk.ok()) << desk.error().message;
  EXPECT_EQ(serviceParamsOf(*desk).detector.response.arithmetic, detect::Arithmetic::kFloat);
  const auto vehicle = config::loadServiceConfig(dir + "auv-homing-vehicle.yaml");
  ASSERT_TRUE(vehicle.ok()) << vehicle.error().message;
  EXPECT_EQ(serviceParamsOf(*vehicle).detector.response.arithmetic, detect::Arithmetic::kFloat);
}

// ---- The service's configuration against the simulated vehicle (sim_params.hpp) ----------

Result<config::ServiceConfig> shippedSim() {
  return config::loadServiceConfig(std::string(SSL_SOURCE_DIR) + "/config/auv-homing.yaml");
}

// config/auv-homing.yaml holds the Starbug's nominal values: nothing differs from
// sim/config/starbug.yaml and the tank (a change to either file shows here).
TEST(SimParams, TheShippedSimulatorConfigurationIsTheStarbugsNominal) {
  const auto c = shippedSim();
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_TRUE(c->sim.config.has_value());
  const ServiceParams p = serviceParamsOf(*c);
  for (const std::string& d : simDifferences(p, *c->sim.config)) ADD_FAILURE() << d;
  EXPECT_TRUE(checkSimWiring(p, *c->sim.config, sim::SimNodesConfig{}).ok());
}

// A world whose vehicle differs: each difference is listed by the configuration's field, with
// both values; applySimVehicle (the tests' exact knowledge) leaves none.
TEST(SimParams, AWorldsVehicleErrorsAreListedByField) {
  const auto c = shippedSim();
  ASSERT_TRUE(c.ok()) << c.error().message;
  sim::SimConfig world = *c->sim.config;
  sim::VehicleErrors& e = world.world.vehicle_errors;
  e.focal_scale = 1.03;
  e.distortion = std::array<double, 5>{-0.1, 0.0, 0.0, 0.0, 0.0};
  e.mount_rad = Eigen::Vector3d(2.0, 0.0, 0.0) * std::numbers::pi / 180.0;
  e.thrust_gain = {1.0, 1.0, 1.0, 1.0, 0.5};
  world.world.environment.water_density_kg_m3 = 1025.0;
  ServiceParams p = serviceParamsOf(*c);
  const std::vector<std::string> d = simDifferences(p, world);
  const auto has = [&d](const std::string& text) {
    for (const std::string& line : d) {
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("camera.calibration: fx 500.00 px, the simulated camera's 515.00 px"));
  EXPECT_TRUE(
      has("camera.calibration: distortion coefficient 0 0.0000, the simulated lens's -0.1000"));
  EXPECT_TRUE(has("camera.extrinsics: mount 2.00 deg off the simulated camera's"));
  EXPECT_TRUE(
      has("controller.allocation: thruster 4 10.0 N at full forward, the simulated one's 5.0 N"));
  EXPECT_TRUE(has("can.depth.water_density_kg_m3: 1000.0, the simulated water's 1025.0"));
  EXPECT_FALSE(has("thruster 0")) << "only the changed thruster";
  EXPECT_EQ(d.size(), 6U);  // fx, fy, k1, mount, thruster 4, density
  ASSERT_TRUE(applySimVehicle(world, sim::SimNodesConfig{}, p).ok());
  for (const std::string& line : simDifferences(p, world)) ADD_FAILURE() << line;
}

// The wiring is not a model the service may be wrong about: another node id is refused.
TEST(SimParams, AnotherSensorNodeIdIsRefusedByField) {
  const auto c = shippedSim();
  ASSERT_TRUE(c.ok()) << c.error().message;
  ServiceParams p = serviceParamsOf(*c);
  p.can.imu.node_id = 15;
  const Status s = checkSimWiring(p, *c->sim.config, sim::SimNodesConfig{});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message,
            "can.imu.node_id: 15, but the simulated node is 10 (the service would hear nothing "
            "from it)");
  p.can.imu.node_id = 0;  // any node
  EXPECT_TRUE(checkSimWiring(p, *c->sim.config, sim::SimNodesConfig{}).ok());
}

}  // namespace
}  // namespace ssl::auv_homing
