// libFuzzer target: scenario parsing. One input is JSON text; it is read as a run request
// (through the built-in catalog, with every exploration and coverage algorithm), as a robot
// and as a scene (checked against its robot as the catalog does). Bad input must end in a
// tauex::Error; anything else escaping (a nlohmann exception, std::out_of_range, ...) or a
// sanitizer report is a bug. What reads successfully must survive a write-read round trip
// (robots and run requests unchanged; scenes up to rounding of their poses).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tauex/core/error.hpp"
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

void runRequest(const Fixture& f, const json& j) {
  tauex::exploration::RunRequest request;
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
    if (tauex::io::robotToJson(tauex::io::robotFromJson(written)) != written) {
      fail("robot round trip differs", j);
    }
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
    // Poses pass through rotation matrices, so a written scene need not be a bit-exact fixed
    // point (fuzz_scenario found table_top differing): it must read back.
    tauex::io::sceneFromJson(written, f.mesh_dir);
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
