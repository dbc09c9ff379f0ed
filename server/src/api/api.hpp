#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "http/problem.hpp"
#include "http/router.hpp"
#include "jobs/plan_manager.hpp"
#include "jobs/run_manager.hpp"
#include "library/scene_library.hpp"

namespace tauex::server {

class ExperimentManager;

/// Settings of the request layer.
struct ApiConfig {
  std::string token;         ///< required for mutating calls and streams when non-empty
  std::string web_dir;       ///< static files served at /
  std::string openapi_file;  ///< the contract served at /api/v1/openapi.yaml
  std::string build_type;    ///< CMake build type, for /health
  long long max_plan_iterations = 20000;  ///< cap on POST /plans "iterations"
  std::size_t max_plans = 4;              ///< plans queued or computing at once (then 429)
  std::vector<int> plan_cpus;             ///< CPUs of the plan worker (empty: any)
};

/// The HTTP API and the static client: routes every request, and maps every error to an
/// RFC 9457 problem in one place (`handle`).
class Api {
 public:
  /// \param experiments serves /api/v1/experiments when given.
  Api(ApiConfig config, SceneLibrary& library, RunManager& runs,
      ExperimentManager* experiments = nullptr);
  ~Api();
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  /// Answers one request. Never throws: engine errors, HttpErrors and anything unexpected
  /// become problem+json responses (unexpected ones as a 500 that reveals nothing).
  HttpResponse handle(const HttpRequest& request);

  /// Answers one request and calls `done` exactly once with the response: a motion plan
  /// (POST /api/v1/plans) is checked here, then computed on the plan worker and answered from
  /// there; every other request is answered at once on the calling thread. Never throws.
  void handleAsync(HttpRequest request, std::function<void(HttpResponse)> done);

  /// Answers on the calling (I/O) thread the one request that needs nothing but memory and is
  /// polled the most: GET or HEAD /api/v1/runs/{id} of a run whose record the store has cached.
  /// The response is the one handle() would give. nullopt: not such a request, or not cached;
  /// pass it to handleAsync. Never throws.
  std::optional<HttpResponse> handleFast(const HttpRequest& request);

  /// Refuses further plans (503), cancels the ones in flight (answered 503) and joins the plan
  /// worker. Idempotent; the HTTP server calls it before it stops its I/O threads.
  void stopPlans();

  /// A problem as a complete response to `request`.
  static HttpResponse problemResponse(const Problem& problem, const HttpRequest& request);

  /// Whether the request carries the token (always true without --token).
  bool authorized(const HttpRequest& request) const;
  /// Whether a WebSocket subprotocol list carries the token ("bearer, TOKEN"); sets `echo` to
  /// the subprotocol the server must answer with.
  bool authorizedSubprotocol(const std::string& protocols, std::string& echo) const;
  bool tokenRequired() const { return !config_.token.empty(); }

  RunManager& runs() { return runs_; }

 private:
  HttpResponse route(const HttpRequest& request);
  /// Runs `produce` with the error mapping: every exception becomes a problem response.
  HttpResponse respond(const HttpRequest& request, const std::function<HttpResponse()>& produce);
  /// \throws HttpError 401 unauthorized for a mutating call without the token.
  void requireToken(const HttpRequest& request) const;
  /// Routes of the server itself (/health, /openapi.yaml) and of motion plans (/plans).
  void addRoutes();
  /// Routes of /robots, /scenes and /algorithms (library_routes.cpp).
  void addLibraryRoutes();
  /// Routes of /runs (run_routes.cpp).
  void addRunRoutes();
  /// Routes of /experiments (experiment_routes.cpp): POST /experiments (202 + Location), GET
  /// /experiments (newest first, paged like /runs), GET /experiments/{id}, DELETE
  /// /experiments/{id} (204; one that has ended, with its directory), POST
  /// /experiments/{id}/cancel, GET /experiments/{id}/results (results.json as JSON, or curves.csv
  /// with `Accept: text/csv` or ?format=csv) and GET /experiments/{id}/results/figures/{name}.svg.
  void addExperimentRoutes();
  /// GET /runs/{id}'s response for a record, its JSON body rendered once per record version.
  HttpResponse runResponse(const std::shared_ptr<const RunRecord>& run);

  ApiConfig config_;
  SceneLibrary& library_;
  RunManager& runs_;
  ExperimentManager* experiments_ = nullptr;
  Router router_;
  std::chrono::steady_clock::time_point started_;
  PlanManager plans_;
  /// Rendered GET /runs/{id} bodies by run id, with the record version each was rendered from.
  struct RenderedRun {
    std::shared_ptr<const RunRecord> record;
    std::shared_ptr<const std::string> body;
  };
  std::mutex rendered_mutex_;
  std::unordered_map<std::string, RenderedRun> rendered_runs_;
};

/// The default --web-dir: `<prefix>/share/tauex/web` for an installed tauex, else the source
/// tree's web/dist.
std::string defaultWebDir();
/// The default --data-dir: `$XDG_DATA_HOME/tauex` (or `~/.local/share/tauex`) for an
/// installed tauex, else build/tauex-data in the source tree.
std::string defaultDataDir();
/// The contract served at /api/v1/openapi.yaml: `<prefix>/share/tauex/api/openapi.yaml` for
/// an installed tauex, else the source tree's api/openapi.yaml.
std::string defaultOpenapiFile();
/// The CMake build type tauex was built with.
std::string buildType();

}  // namespace tauex::server
