#include "jobs/experiment_request.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include "http/problem.hpp"
#include "tauex/core/error.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::server {

namespace {

constexpr auto kBad = ErrorCode::kInvalidArgument;
constexpr std::size_t kMaxNames = 1000;
constexpr std::size_t kMaxBudgets = 10000;
// Defaults of an experiment body, those of `tauex experiment exploration`.
constexpr const char* kDefaultExperimentSeeds = "1-50";
constexpr const char* kDefaultExperimentBudgets = "0:30:0.5";

std::vector<std::string> names(io::JsonReader& r, const std::string& key,
                               const std::vector<std::string>& fallback) {
  if (!r.given(key)) return fallback;
  const nlohmann::json& v = r.raw(key);
  TAUEX_CHECK(v.is_array(), kBad, key,
              std::string("must be an array of names, got ") + v.type_name());
  TAUEX_CHECK(!v.empty(), kBad, key, "needs at least one name");
  TAUEX_CHECK(v.size() <= kMaxNames, kBad, key,
              "has more than " + std::to_string(kMaxNames) + " names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    TAUEX_CHECK(v[i].is_string(), kBad, where,
                std::string("must be a name (string), got ") + v[i].type_name());
    out.push_back(v[i].get<std::string>());
    TAUEX_CHECK(!out.back().empty(), kBad, where, "is empty");
  }
  return out;
}

/// The seeds of the request; `too_many(count)` throws when they are more than `max_seeds`,
/// checked on their count before a list is expanded.
std::vector<std::uint64_t> seeds(io::JsonReader& r, std::uint64_t max_seeds,
                                 const std::function<void(std::uint64_t)>& too_many) {
  const auto list = [&](const std::string& text) {
    const std::uint64_t count = experiments::countSeedList(text, "seeds");
    if (count > max_seeds) too_many(count);
    return experiments::parseSeedList(text, "seeds");
  };
  if (!r.given("seeds")) return list(kDefaultExperimentSeeds);
  const nlohmann::json& v = r.raw("seeds");
  if (v.is_string()) return list(v.get<std::string>());
  TAUEX_CHECK(
      v.is_array(), kBad, "seeds",
      std::string("must be an array of integers or a list such as \"1-10\", got ") + v.type_name());
  if (v.size() > max_seeds) too_many(v.size());
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool ok =
        v[i].is_number_unsigned() || (v[i].is_number_integer() && v[i].get<long long>() >= 0);
    TAUEX_CHECK(ok, kBad, "seeds[" + std::to_string(i) + "]", "must be an integer >= 0");
    out.push_back(v[i].get<std::uint64_t>());
  }
  return out;
}

std::vector<double> budgets(io::JsonReader& r) {
  if (!r.given("budgets"))
    return experiments::parseBudgetList(kDefaultExperimentBudgets, "budgets");
  const nlohmann::json& v = r.raw("budgets");
  if (v.is_string()) return experiments::parseBudgetList(v.get<std::string>(), "budgets");
  TAUEX_CHECK(v.is_array(), kBad, "budgets",
              std::string("must be an array of numbers or a grid such as \"0:30:0.5\", got ") +
                  v.type_name());
  TAUEX_CHECK(v.size() <= kMaxBudgets, kBad, "budgets",
              "has more than " + std::to_string(kMaxBudgets) + " points");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = "budgets[" + std::to_string(i) + "]";
    TAUEX_CHECK(v[i].is_number(), kBad, where, "must be a number of energy units");
    out.push_back(v[i].get<double>());
    TAUEX_CHECK(std::isfinite(out.back()) && out.back() >= 0, kBad, where,
                "must be finite and >= 0");
    TAUEX_CHECK(i == 0 || out[i] > out[i - 1], kBad, where, "budgets must be strictly increasing");
  }
  return out;
}

std::vector<std::pair<std::string, double>> params(io::JsonReader& r) {
  std::vector<std::pair<std::string, double>> out;
  if (!r.given("params")) return out;
  const nlohmann::json& v = r.raw("params");
  TAUEX_CHECK(v.is_object(), ErrorCode::kInvalidParameter, "params",
              std::string("must be an object of numeric overrides, got ") + v.type_name());
  for (const auto& [name, value] : v.items()) {
    TAUEX_CHECK(value.is_number(), ErrorCode::kInvalidParameter, "params." + name,
                std::string("must be a number, got ") + value.type_name());
    out.emplace_back(name, value.get<double>());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

ExperimentRequest experimentRequestFromJson(const nlohmann::json& body,
                                            const std::vector<AlgorithmInfo>& available,
                                            const std::vector<std::string>& scenes,
                                            std::size_t max_runs,
                                            const EnergyUnitOfScenes& default_energy_unit) {
  TAUEX_CHECK(body.is_object(), kBad, "body",
              std::string("must be a JSON object, got ") + body.type_name());
  io::JsonReader r(body, "", kBad);
  r.string("$schema", "");
  ExperimentRequest req;
  auto& d = req.definition;
  std::vector<std::string> every_algorithm;
  for (const auto& info : available) {
    if (info.kind == "exploration") every_algorithm.push_back(info.name);
  }
  d.algorithms = names(r, "algorithms", experiments::studyAlgorithms(available));
  d.scenes = names(r, "scenes", {"E1", "E2", "E3"});
  // The run count is algorithms x scenes x seeds: the seeds are counted, and refused when too
  // many, before a list such as "1-99999,100000-199999,..." is expanded.
  const std::uint64_t per_seed =
      static_cast<std::uint64_t>(d.algorithms.size()) * static_cast<std::uint64_t>(d.scenes.size());
  const auto too_many = [&](std::uint64_t seed_count) {
    throw HttpError(422, "too_many_experiment_runs",
                    std::to_string(d.algorithms.size()) + " algorithms x " +
                        std::to_string(d.scenes.size()) + " scenes x " +
                        std::to_string(seed_count) + " seeds = " +
                        std::to_string(per_seed * seed_count) + " runs; this server runs at most " +
                        std::to_string(max_runs) + " per experiment (--max-experiment-runs)",
                    {{"seeds", "fewer seeds, scenes or algorithms"}});
  };
  d.seeds = seeds(r, per_seed == 0 ? UINT64_MAX : max_runs / per_seed, too_many);
  d.budgets = budgets(r);
  const bool unit_given = r.has("energy_unit");
  d.energy_unit = r.number("energy_unit", 0.0);
  TAUEX_CHECK(!unit_given || d.energy_unit > 0, kBad, "energy_unit",
              "must be a positive number of N²·m²·s");
  d.params = params(r);
  d.robot = r.string("robot", "");
  d.explorable_samples = experiments::explorableSamples(
      r.number("explorable_samples", static_cast<double>(experiments::kDefaultExplorableSamples)),
      "explorable_samples");
  req.label = r.string("label", "");
  TAUEX_CHECK(req.label.size() <= 200, kBad, "label", "must be at most 200 characters");
  r.finish();

  std::string known;
  for (const auto& name : every_algorithm) known += (known.empty() ? "" : ", ") + name;
  for (std::size_t i = 0; i < d.algorithms.size(); ++i) {
    TAUEX_CHECK(std::find(every_algorithm.begin(), every_algorithm.end(), d.algorithms[i]) !=
                    every_algorithm.end(),
                ErrorCode::kUnknownAlgorithm, "algorithms[" + std::to_string(i) + "]",
                "no exploration algorithm '" + d.algorithms[i] +
                    "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  for (std::size_t i = 0; i < d.scenes.size(); ++i) {
    TAUEX_CHECK(std::find(scenes.begin(), scenes.end(), d.scenes[i]) != scenes.end(),
                ErrorCode::kUnknownScene, "scenes[" + std::to_string(i) + "]",
                "no scene '" + d.scenes[i] + "' (GET /api/v1/scenes lists them)");
  }
  if (!unit_given && !d.scenes.empty()) d.energy_unit = default_energy_unit(d);
  experiments::validateStudy(d, available);
  return req;
}

}  // namespace tauex::server
