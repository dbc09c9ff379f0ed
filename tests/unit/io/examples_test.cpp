// Every example under api/examples/valid loads; every one under api/examples/invalid is
// rejected with the code and field listed in api/examples/invalid/expected.json.

#include <filesystem>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

namespace fs = std::filesystem;

const std::string kExamples = std::string(TAUEX_SOURCE_DIR) + "/api/examples";

// Loads a robot or scene file the way `tauex scenes validate` does.
void loadExample(const fs::path& file, Catalog& catalog) {
  const nlohmann::json j = readJsonFile(file.string());
  withFileContext(file.string(), [&] {
    if (j.is_object() && j.contains("joints")) {
      catalog.addRobot(robotFromJson(j));
    } else {
      catalog.addScene(sceneFromJson(j, file.parent_path().string()), file.string());
    }
    return 0;
  });
}

std::vector<fs::path> examples(const std::string& kind, const std::string& prefix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kExamples + "/" + kind)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && name.rfind(prefix, 0) == 0) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ExamplesTest, ValidRobotsAndScenesLoad) {
  Catalog catalog = Catalog::load(testing::scenesDir());
  int count = 0;
  for (const char* prefix : {"robot_", "scene_"}) {
    for (const auto& f : examples("valid", prefix)) {
      SCOPED_TRACE(f.string());
      EXPECT_NO_THROW(loadExample(f, catalog));
      ++count;
    }
  }
  EXPECT_GE(count, 2);
}

TEST(ExamplesTest, InvalidRobotsAndScenesAreRejectedWithTheirCode) {
  const nlohmann::json expected = readJsonFile(kExamples + "/invalid/expected.json");
  int count = 0;
  for (const char* prefix : {"robot_", "scene_"}) {
    for (const auto& f : examples("invalid", prefix)) {
      const std::string name = f.filename().string();
      SCOPED_TRACE(name);
      ASSERT_TRUE(expected.contains(name)) << "add " << name << " to expected.json";
      Catalog catalog = Catalog::load(testing::scenesDir());
      try {
        loadExample(f, catalog);
        ADD_FAILURE() << "accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.codeName(), expected[name]["code"].get<std::string>()) << e.what();
        EXPECT_NE(e.where().find(expected[name]["where"].get<std::string>()), std::string::npos)
            << e.what();
        EXPECT_NE(e.where().find(name), std::string::npos) << "error must name the file";
      }
      ++count;
    }
  }
  EXPECT_GE(count, 10);
}

}  // namespace
}  // namespace tauex::io
