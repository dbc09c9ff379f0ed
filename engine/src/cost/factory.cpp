#include "tauex/cost/factory.hpp"

#include <string>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/ista.hpp"

namespace tauex::cost {
namespace {

std::string knownList() {
  std::string list;
  for (const std::string& n : costNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// Re-checks a value against its declared spec, for ParamSets built from other specs.
double checkedNumber(const ParamSet& params, const std::string& cost, const std::string& name) {
  ParamSet own(costParams(cost));
  const double value = params.has(name) ? params.getDouble(name) : own.find(name)->default_number;
  own.setNumber(name, value, "params");
  return value;
}

}  // namespace

std::vector<std::string> costNames() {
  return {"ed", "ista"};
}

std::vector<ParamSpec> costParams(const std::string& name) {
  if (name == "ed") return {};
  if (name == "ista") {
    return {ParamSpec::integer("m", 5, 2, 1000,
                               "Samples of the quintic per edge; the edge lasts (m−1)·dt"),
            ParamSpec::real("dt", 0.1, 1e-3, 10.0, "Time step between torque samples", "s"),
            ParamSpec::real("epsilon", 0.0, 0.0, 1e6, "Cost of the empty path, ĉ₀ (eq. 5.14)",
                            "N²·m²·s")};
  }
  if (name == "energy") {
    return {ParamSpec::real("speed", 0.8, 0.01, 10.0,
                            "Average joint speed of the executed cubic-spline motion", "rad/s"),
            ParamSpec::real("control_rate", 1000.0, 10.0, 100000.0,
                            "Sample rate of the computed-torque/PID controller", "Hz")};
  }
  throw Error(ErrorCode::kUnknownAlgorithm, "cost",
              "unknown cost '" + name + "'; known: " + knownList());
}

std::unique_ptr<EdgeCost> makeCost(const std::string& name,
                                   std::shared_ptr<const robot::RobotModel> model,
                                   const ParamSet& params) {
  costParams(name);  // unknown names throw here
  TAUEX_CHECK(model != nullptr, ErrorCode::kInvalidArgument, "robot", "no robot model");
  if (name == "ed") return std::make_unique<EuclideanCost>();
  if (name == "energy") {
    ExecutionOptions options;
    options.speed = checkedNumber(params, name, "speed");
    options.control_rate = checkedNumber(params, name, "control_rate");
    return std::make_unique<EnergyCost>(std::move(model), options);
  }
  IstaOptions options;
  options.samples = static_cast<int>(checkedNumber(params, name, "m"));
  options.dt = checkedNumber(params, name, "dt");
  options.epsilon = checkedNumber(params, name, "epsilon");
  return std::make_unique<IstaCost>(std::move(model), options);
}

double pathCost(const EdgeCost& cost, const std::vector<VecX>& path) {
  double total = cost.initialCost();
  for (std::size_t k = 1; k < path.size(); ++k) {
    TAUEX_CHECK(path[k].size() == path[0].size(), ErrorCode::kInvalidPath,
                "path[" + std::to_string(k) + "]",
                "expected " + std::to_string(path[0].size()) + " joint values, got " +
                    std::to_string(path[k].size()));
    total += cost.edgeCost(path[k - 1], path[k]);
  }
  return total;
}

}  // namespace tauex::cost
