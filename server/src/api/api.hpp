#pragma once

#include <chrono>
#include <string>

#include "api/scene_library.hpp"
#include "http/problem.hpp"
#include "http/router.hpp"
#include "jobs/run_manager.hpp"

namespace tauex::server {

/// Settings of the request layer.
struct ApiConfig {
  std::string token;         ///< required for mutating calls and streams when non-empty
  std::string web_dir;       ///< static files served at /
  std::string openapi_file;  ///< the contract served at /api/v1/openapi.yaml
  std::string build_type;    ///< CMake build type, for /health
};

/// The HTTP API and the static client: routes every request, and maps every error to an
/// RFC 9457 problem in one place (`handle`).
class Api {
 public:
  Api(ApiConfig config, SceneLibrary& library, RunManager& runs);

  /// Answers one request. Never throws: engine errors, HttpErrors and anything unexpected
  /// become problem+json responses (unexpected ones as a 500 that reveals nothing).
  HttpResponse handle(const HttpRequest& request);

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
  void addRoutes();

  ApiConfig config_;
  SceneLibrary& library_;
  RunManager& runs_;
  Router router_;
  std::chrono::steady_clock::time_point started_;
};

/// The source tree's web/dist (the default --web-dir).
std::string defaultWebDir();
/// The default --data-dir: build/tauex-data in the source tree.
std::string defaultDataDir();
/// The source tree's api/openapi.yaml.
std::string defaultOpenapiFile();
/// The CMake build type tauex was built with.
std::string buildType();

/// Constant-time comparison of two secrets.
bool secretsEqual(const std::string& a, const std::string& b);

}  // namespace tauex::server
