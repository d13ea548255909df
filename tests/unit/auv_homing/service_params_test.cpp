// ServiceParams from a configuration: what the file does not hold directly, but decides.
#include "service_params.hpp"

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace ssl::auv_homing
