#include "tauex/io/robot_io.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tauex/io/json_reader.hpp"
#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

using nlohmann::json;

const std::string kExamples = std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid";

json writtenAgain(const json& written) {
  return robotToJson(robotFromJson(written));
}

TEST(RobotIoTest, BuiltInAndExampleRobotsAreFixedPointsOfWritingAndReading) {
  for (const std::string& path :
       {testing::scenesDir() + "/robots/arm6.json", kExamples + "/robot_pendulum.json",
        kExamples + "/robot_planar2.json"}) {
    const json written = robotToJson(loadRobot(path));
    EXPECT_EQ(writtenAgain(written), written) << path;
  }
}

// fuzz_scenario found this document (arm6 with a renamed first joint and the fixed finger's
// axis [1, 0, 0] turned into [1, 0, 3]): the axis is normalised on reading, and normalising
// the written unit vector again moved two components by an ulp, so the written robot did not
// read back bit for bit. Nothing is lost: the axis agrees to rounding, the rest exactly.
TEST(RobotIoTest, ANonUnitAxisReadsBackToWithinRounding) {
  json j = readJsonFile(testing::scenesDir() + "/robots/arm6.json");
  j["joints"][0]["name"] = "should_abduction";
  j["joints"][6]["axis"] = {1, 0, 3};
  const robot::RobotModel model = robotFromJson(j);
  const Vec3 expected = Vec3(1, 0, 3) / std::sqrt(10.0);
  EXPECT_TRUE(testing::matricesNear(model.data().joints[6].axis, expected, 1e-15));

  const json written = robotToJson(model);
  EXPECT_EQ(written["joints"][0]["name"], "should_abduction");
  json again = writtenAgain(written);
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(again["joints"][6]["axis"][i].get<double>(),
                written["joints"][6]["axis"][i].get<double>(), 4 * kEps);
  }
  again["joints"][6]["axis"] = written["joints"][6]["axis"];
  EXPECT_EQ(again, written);
}

TEST(RobotIoTest, APoseReadsBackAsTheSameRotation) {
  json j = readJsonFile(testing::scenesDir() + "/robots/arm6.json");
  j["joints"][1]["origin"]["rpy"] = {0.3, 0.2, 0.1};
  const json written = robotToJson(robotFromJson(j));
  const json again = writtenAgain(written);
  const auto rpy = [](const json& doc) {
    const json& a = doc["joints"][1]["origin"]["rpy"];
    return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  };
  EXPECT_TRUE(testing::matricesNear(rotationFromRpy(rpy(again)),
                                    rotationFromRpy(Vec3(0.3, 0.2, 0.1)), 1e-15));
  EXPECT_TRUE(testing::matricesNear(rpy(again), rpy(written), 1e-15));
}

}  // namespace
}  // namespace tauex::io
