#include "tauex/io/run_request_io.hpp"

#include <cmath>

#include "tauex/io/json_reader.hpp"
#include "tauex/io/scene_placement.hpp"

namespace tauex::io {

using nlohmann::json;

namespace {
constexpr auto kBad = ErrorCode::kInvalidScenario;

double budgetValue(JsonReader& r, const std::string& key) {
  if (!r.given(key)) return INFINITY;
  const double v = r.number(key);
  TAUEX_CHECK(v > 0, kBad, r.pathOf(key), "must be positive (omit it for no limit)");
  return v;
}
}  // namespace

void paramsFromJson(const json& j, ParamSet& params, const std::string& where) {
  TAUEX_CHECK(j.is_object(), ErrorCode::kInvalidParameter, where,
              std::string("must be an object, got ") + j.type_name());
  for (const auto& [name, value] : j.items()) {
    if (value.is_string()) {
      params.setString(name, value.get<std::string>(), where);
    } else if (value.is_boolean()) {
      const ParamSpec* spec = params.find(name);
      TAUEX_CHECK(spec == nullptr || spec->type == ParamType::kBool, ErrorCode::kInvalidParameter,
                  where + "." + name,
                  std::string("expected ") + (spec ? paramTypeName(spec->type) : "a value"));
      params.setNumber(name, value.get<bool>() ? 1.0 : 0.0, where);
    } else if (value.is_number()) {
      const ParamSpec* spec = params.find(name);
      TAUEX_CHECK(spec == nullptr || spec->type != ParamType::kBool, ErrorCode::kInvalidParameter,
                  where + "." + name, "expected true or false");
      params.setNumber(name, value.get<double>(), where);
    } else {
      throw Error(ErrorCode::kInvalidParameter, where + "." + name,
                  std::string("must be a number, boolean or string, got ") + value.type_name());
    }
  }
}

RunRequest runRequestFromJson(const json& j, const Catalog& catalog,
                              const std::vector<AlgorithmInfo>& algorithms) {
  // The document's shape first (types, unknown keys, ranges of plain values), then the names it
  // refers to: a misspelt key is reported as such even next to an unknown algorithm.
  JsonReader r(j, "", kBad);
  r.string("$schema", "");
  RunRequest req;
  req.kind = r.string("kind", "exploration");
  TAUEX_CHECK(req.kind == "exploration" || req.kind == "coverage", kBad, "kind",
              "must be \"exploration\" or \"coverage\"");
  req.scene = r.string("scene");
  const std::string robot = r.string("robot", "");
  req.algorithm = r.string("algorithm", req.kind == "exploration" ? "exp_tau_rrt_star" : "");
  const json* params = r.given("params") ? &r.raw("params") : nullptr;
  if (r.given("budget")) {
    JsonReader b = r.object("budget");
    req.budget.energy_max = budgetValue(b, "energy_max");
    req.budget.time_max = budgetValue(b, "time_max");
    b.finish();
  }
  const long long seed = r.integer("seed", 1);
  TAUEX_CHECK(seed >= 0, kBad, "seed", "must be a non-negative integer");
  req.seed = static_cast<std::uint64_t>(seed);
  req.label = r.string("label", "");
  TAUEX_CHECK(req.label.size() <= 200, kBad, "label", "must be at most 200 characters");
  r.finish();

  const SceneEntry& scene = catalog.scene(req.scene);
  req.robot = robot.empty() ? scene.scene->robot : robot;
  // A robot other than the scene's is placed at the scene's base (io/scene_placement.hpp).
  placeRobot(scene.scene, *catalog.robot(req.robot), kBad, "robot", kPlacementMargin,
             catalog.robot(scene.scene->robot).get());
  const AlgorithmInfo& algo = findAlgorithm(algorithms, req.algorithm, req.kind);
  req.params = ParamSet(algo.params);
  if (params != nullptr) paramsFromJson(*params, req.params, "params");
  return req;
}

json paramsToJson(const ParamSet& params) {
  json out = json::object();
  for (const auto& s : params.specs()) {
    switch (s.type) {
      case ParamType::kInt: out[s.name] = params.getInt(s.name); break;
      case ParamType::kDouble: out[s.name] = params.getDouble(s.name); break;
      case ParamType::kBool: out[s.name] = params.getBool(s.name); break;
      case ParamType::kString: out[s.name] = params.getString(s.name); break;
    }
  }
  return out;
}

json runRequestToJson(const RunRequest& req) {
  json budget = json::object();
  if (std::isfinite(req.budget.energy_max)) budget["energy_max"] = req.budget.energy_max;
  if (std::isfinite(req.budget.time_max)) budget["time_max"] = req.budget.time_max;
  return {{"kind", req.kind},
          {"robot", req.robot},
          {"scene", req.scene},
          {"algorithm", req.algorithm},
          {"params", paramsToJson(req.params)},
          {"budget", budget},
          {"seed", req.seed},
          {"label", req.label}};
}

json toJson(const ParamSpec& s) {
  json j = {{"name", s.name}, {"type", paramTypeName(s.type)}, {"doc", s.doc}, {"unit", s.unit}};
  switch (s.type) {
    case ParamType::kInt:
      j["default"] = static_cast<long long>(s.default_number);
      j["min"] = static_cast<long long>(s.min);
      j["max"] = static_cast<long long>(s.max);
      break;
    case ParamType::kDouble:
      j["default"] = s.default_number;
      j["min"] = s.min;
      j["max"] = s.max;
      break;
    case ParamType::kBool: j["default"] = s.default_number != 0.0; break;
    case ParamType::kString:
      j["default"] = s.default_string;
      j["choices"] = s.choices;
      break;
  }
  return j;
}

}  // namespace tauex::io
