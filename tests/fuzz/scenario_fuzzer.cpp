// libFuzzer target: scenario parsing. One input is JSON text; it is read as a run request
// (through the built-in catalog, with every exploration and coverage algorithm), as a robot
// and as a scene (checked against its robot as the catalog does). Bad input must end in a
// tauex::Error; anything else escaping (a nlohmann exception, std::out_of_range, ...) or a
// sanitizer report is a bug. What reads successfully must survive a write-read round trip:
// run requests unchanged; robots and scenes unchanged but for the rounding of the values the
// readers compute (see sameUpToRounding).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "tauex/core/error.hpp"
#include "tauex/core/types.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/run_request_io.hpp"
#include "tauex/io/scene_io.hpp"

namespace {

using nlohmann::json;
using tauex::Error;

struct Fixture {
  tauex::io::Catalog catalog = tauex::io::Catalog::load(TAUEX_SOURCE_DIR "/scenes");
  std::vector<tauex::AlgorithmInfo> algorithms;
  std::string mesh_dir = TAUEX_SOURCE_DIR "/api/examples/valid";

  Fixture() {
    algorithms = tauex::exploration::explorationAlgorithms();
    const auto& cov = tauex::coverage::coverageAlgorithms();
    algorithms.insert(algorithms.end(), cov.begin(), cov.end());
  }
};

[[noreturn]] void fail(const std::string& what, const json& input) {
  std::cerr << "fuzz_scenario: " << what << "\ninput: " << input.dump(-1, ' ', true) << "\n";
  std::abort();
}

bool isVec3(const json& j) {
  return j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number();
}

tauex::Vec3 vec3(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// Where two written documents differ ("" when they do not). A written robot or scene is not a
// bit-exact fixed point of reading and writing, for two reasons that are rounding, not lost
// information, so these values are compared within rounding and everything else exactly:
// - a joint axis is normalised on reading, and x/|x| has norm 1 only to within an ulp, so
//   normalising it again can move a component by an ulp (fuzz_scenario found axis [1, 0, 3]):
//   axes must agree to 4 eps per component;
// - a pose's rpy passes through a rotation matrix (rpy [0.3, 0.2, 0.1] reads back as
//   0.3000000000000001; near pitch ±pi/2 roll and yaw are not even determined one by one):
//   rpy are compared as the rotations they denote, entry by entry to 1e-12.
std::string differs(const json& a, const json& b, const std::string& path, const std::string& key) {
  if (key == "axis" && isVec3(a) && isVec3(b)) {
    const double d = (vec3(a) - vec3(b)).cwiseAbs().maxCoeff();
    return d <= 4 * std::numeric_limits<double>::epsilon() ? "" : path;
  }
  if (key == "rpy" && isVec3(a) && isVec3(b)) {
    const double d =
        (tauex::rotationFromRpy(vec3(a)) - tauex::rotationFromRpy(vec3(b))).cwiseAbs().maxCoeff();
    return d <= 1e-12 ? "" : path;
  }
  if (a.is_object() && b.is_object()) {
    if (a.size() != b.size()) return path;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return path + "/" + it.key();
      const std::string d = differs(*it, b[it.key()], path + "/" + it.key(), it.key());
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = differs(a[i], b[i], path + "/" + std::to_string(i), key);
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path;
}

void runRequest(const Fixture& f, const json& j) {
  tauex::RunRequest request;
  try {
    request = tauex::io::runRequestFromJson(j, f.catalog, f.algorithms);
  } catch (const Error&) {
    return;
  }
  const json written = tauex::io::runRequestToJson(request);
  try {
    const auto again = tauex::io::runRequestFromJson(written, f.catalog, f.algorithms);
    if (tauex::io::runRequestToJson(again) != written) fail("run request round trip differs", j);
  } catch (const Error& e) {
    fail(std::string("written run request does not read back: ") + e.what(), j);
  }
}

void robot(const json& j) {
  json written;
  try {
    written = tauex::io::robotToJson(tauex::io::robotFromJson(j));
  } catch (const Error&) {
    return;
  }
  try {
    const std::string d =
        differs(written, tauex::io::robotToJson(tauex::io::robotFromJson(written)), "", "");
    if (!d.empty()) fail("robot round trip differs at " + d, j);
  } catch (const Error& e) {
    fail(std::string("written robot does not read back: ") + e.what(), j);
  }
}

void scene(const Fixture& f, const json& j) {
  tauex::geometry::Scene s;
  try {
    // As the catalog takes it in: checked against its robot, defaults (start, safe region)
    // filled in.
    tauex::geometry::Scene parsed = tauex::io::sceneFromJson(j, f.mesh_dir);
    const std::string id = parsed.id;
    tauex::io::Catalog catalog = f.catalog;
    catalog.addScene(std::move(parsed));
    s = *catalog.scene(id).scene;
  } catch (const Error&) {
    return;
  }
  const json written = tauex::io::sceneToJson(s, false);
  try {
    const std::string d = differs(
        written, tauex::io::sceneToJson(tauex::io::sceneFromJson(written, f.mesh_dir), false), "",
        "");
    if (!d.empty()) fail("scene round trip differs at " + d, j);
  } catch (const Error& e) {
    fail(std::string("written scene does not read back: ") + e.what(), j);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Fixture fixture;
  const std::string text(reinterpret_cast<const char*>(data), size);
  json j;
  try {
    j = tauex::io::parseJson(text, "input");
  } catch (const Error&) {
    return 0;
  }
  runRequest(fixture, j);
  robot(j);
  scene(fixture, j);
  return 0;
}
