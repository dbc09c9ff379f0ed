#include "api/api.hpp"

#include <cstdlib>
#include <iostream>

#include <boost/version.hpp>
#include <sqlite3.h>

#include "api/plan_request.hpp"
#include "api/responses.hpp"
#include "http/problem.hpp"
#include "http/static_files.hpp"
#include "jobs/experiment_manager.hpp"
#include "plan/motion_plan.hpp"
#include "storage/durable_file.hpp"
#include "tauex/core/version.hpp"
#include "tauex/io/install_paths.hpp"

namespace tauex::server {

namespace {

constexpr const char* kApiPrefix = "/api/";
constexpr const char* kPlansPath = "/api/v1/plans";
constexpr std::size_t kMaxRenderedRuns = 4096;  ///< rendered run bodies kept; emptied beyond

/// Constant-time comparison of two secrets.
bool secretsEqual(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

}  // namespace

std::string defaultWebDir() {
  const std::string share = io::installedShareDir();
  return share.empty() ? std::string(TAUEX_SOURCE_ROOT) + "/web/dist" : share + "/web";
}
std::string defaultDataDir() {
  if (io::installedShareDir().empty()) return std::string(TAUEX_SOURCE_ROOT) + "/build/tauex-data";
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && *xdg == '/') return std::string(xdg) + "/tauex";
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') return std::string(home) + "/.local/share/tauex";
  return "tauex-data";
}
std::string defaultOpenapiFile() {
  const std::string share = io::installedShareDir();
  return share.empty() ? std::string(TAUEX_SOURCE_ROOT) + "/api/openapi.yaml"
                       : share + "/api/openapi.yaml";
}
std::string buildType() {
  return TAUEX_BUILD_TYPE;
}

Api::Api(ApiConfig config, SceneLibrary& library, RunManager& runs, ExperimentManager* experiments)
    : config_(std::move(config)),
      library_(library),
      runs_(runs),
      experiments_(experiments),
      started_(std::chrono::steady_clock::now()),
      plans_(config_.plan_cpus, config_.max_plans) {
  addRoutes();
  addLibraryRoutes();
  addRunRoutes();
  if (experiments_ != nullptr) addExperimentRoutes();
}

Api::~Api() {
  stopPlans();
}

bool Api::authorized(const HttpRequest& request) const {
  if (config_.token.empty()) return true;
  const std::string value(request[http::field::authorization]);
  const std::string prefix = "Bearer ";
  if (value.size() <= prefix.size() || value.compare(0, prefix.size(), prefix) != 0) return false;
  return secretsEqual(value.substr(prefix.size()), config_.token);
}

bool Api::authorizedSubprotocol(const std::string& protocols, std::string& echo) const {
  echo.clear();
  const std::vector<std::string> items = commaList(protocols);
  for (std::size_t i = 0; i + 1 < items.size(); ++i) {
    if (items[i] == "bearer" && secretsEqual(items[i + 1], config_.token)) {
      echo = "bearer";
      return true;
    }
  }
  return false;
}

HttpResponse Api::problemResponse(const Problem& problem, const HttpRequest& request) {
  HttpResponse res{static_cast<http::status>(problem.status), request.version()};
  res.set(http::field::content_type, "application/problem+json");
  for (const auto& [name, value] : problem.headers) res.set(name, value);
  // A detail may quote the request's path, which percent-decoding can make invalid UTF-8:
  // replace such bytes (U+FFFD) instead of throwing from the error path.
  res.body() =
      problemToJson(problem).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  res.keep_alive(request.keep_alive());
  res.prepare_payload();
  return res;
}

HttpResponse Api::handle(const HttpRequest& request) {
  return respond(request, [&] {
    return route(request);
  });
}

HttpResponse Api::respond(const HttpRequest& request,
                          const std::function<HttpResponse()>& produce) {
  const auto log = [&](const std::string& what) {
    std::cerr << "tauex serve: " << request.method_string() << " " << request.target() << ": "
              << what << "\n";
  };
  HttpResponse res;
  try {
    res = produce();
  } catch (const HttpError& e) {
    return problemResponse(e.problem(), request);
  } catch (const StorageError& e) {
    log(e.what());
    if (!e.full()) return problemResponse(internalProblem(), request);
    return problemResponse(
        HttpError(507, "storage_full",
                  "the server's data directory is full; nothing was stored (retry when an "
                  "operator has freed space)")
            .problem(),
        request);
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kIoError) log(e.what());
    return problemResponse(problemFromError(e), request);
  } catch (const std::exception& e) {
    log(std::string("internal error: ") + e.what());
    return problemResponse(internalProblem(), request);
  }
  res.version(request.version());
  res.set(http::field::server, std::string("tauex/") + kVersion);
  res.keep_alive(request.keep_alive());
  const std::size_t body_size = res.body().size();
  res.prepare_payload();
  if (request.method() == http::verb::head) {
    res.body().clear();
    res.content_length(body_size);
  }
  return res;
}

std::optional<HttpResponse> Api::handleFast(const HttpRequest& request) {
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    return std::nullopt;
  }
  // Only the plain target "/api/v1/runs/ID": anything with a query, an escape or more
  // segments takes the general route.
  static const std::string kPrefix = "/api/v1/runs/";
  const std::string_view target = toStd(request.target());
  if (target.size() <= kPrefix.size() || target.compare(0, kPrefix.size(), kPrefix) != 0 ||
      target.find_first_of("/?%#", kPrefix.size()) != std::string_view::npos) {
    return std::nullopt;
  }
  std::shared_ptr<const RunRecord> run =
      runs_.store().runs().cached(std::string(target.substr(kPrefix.size())));
  if (!run) return std::nullopt;
  return respond(request, [&] {
    requireToken(request);
    return runResponse(run);
  });
}

HttpResponse Api::runResponse(const std::shared_ptr<const RunRecord>& run) {
  std::shared_ptr<const std::string> body;
  {
    std::lock_guard<std::mutex> lock(rendered_mutex_);
    const auto it = rendered_runs_.find(run->id);
    if (it != rendered_runs_.end() && it->second.record == run) body = it->second.body;
  }
  if (!body) {
    body = std::make_shared<const std::string>(runJson(*run).dump());
    std::lock_guard<std::mutex> lock(rendered_mutex_);
    if (rendered_runs_.size() >= kMaxRenderedRuns) rendered_runs_.clear();
    rendered_runs_[run->id] = RenderedRun{run, body};
  }
  return textResponse(http::status::ok, *body, "application/json");
}

void Api::handleAsync(HttpRequest request, std::function<void(HttpResponse)> done) {
  // Only POST /api/v1/plans (in any spelling of the path) goes to the plan worker.
  if (request.method() != http::verb::post || routePath(toStd(request.target())) != kPlansPath) {
    return done(handle(request));
  }
  auto shared = std::make_shared<const HttpRequest>(std::move(request));
  bool queued = false;
  HttpResponse refused = respond(*shared, [&] {
    requireToken(*shared);
    const RequestContext ctx{*shared, kPlansPath, {}, {}};
    auto query = std::make_shared<const MotionPlanQuery>(
        planQueryFromJson(jsonBody(ctx), library_, config_.max_plan_iterations));
    plans_.submit(
        [this, shared, query](const CancelToken& cancel) {
          return respond(*shared, [&] {
            const MotionPlan plan = planMotion(*query, &cancel);
            if (cancel.canceled()) {
              throw HttpError(503, "shutting_down", "the server is shutting down");
            }
            return jsonResponse(http::status::ok, motionPlanJson(*query, plan));
          });
        },
        done);  // copied: a queued plan answers through it
    queued = true;
    return HttpResponse{};
  });
  if (!queued) done(std::move(refused));
}

void Api::stopPlans() {
  plans_.stop();
}

void Api::requireToken(const HttpRequest& request) const {
  if (request.method() == http::verb::get || request.method() == http::verb::head) return;
  if (tokenRequired()) {
    if (!authorized(request)) {
      throw HttpError(401, "unauthorized", "this call needs 'Authorization: Bearer <token>'")
          .withHeader("WWW-Authenticate", "Bearer");
    }
    return;
  }
  // Without a token, a page of another site could send a "simple" cross-origin POST (a form
  // or text/plain body, no custom header) that the browser does not ask about first. Every
  // POST must therefore be one a browser preflights: a JSON body, or an X-Requested-With
  // header. (DELETE is never simple.)
  if (request.method() == http::verb::post) {
    const std::string type(request[http::field::content_type]);
    const bool json = lowerCase(type).rfind("application/json", 0) == 0;
    if (!json && request.find("X-Requested-With") == request.end()) {
      throw HttpError(415, "unsupported_media_type",
                      "a POST needs 'Content-Type: application/json' (an empty body is fine) or "
                      "an 'X-Requested-With' header, so that browsers ask before other sites "
                      "send one (got Content-Type '" +
                          type + "')");
    }
  }
}

HttpResponse Api::route(const HttpRequest& request) {
  std::string path;
  std::map<std::string, std::string> query;
  parseTarget(toStd(request.target()), path, query);
  const http::verb method = request.method();
  if (path.rfind(kApiPrefix, 0) == 0 || path == "/api") {
    std::map<std::string, std::string> params;
    const Handler& handler = router_.match(method, path, params);
    requireToken(request);
    const RequestContext ctx{request, path, std::move(query), std::move(params)};
    return handler(ctx);
  }
  if (method != http::verb::get && method != http::verb::head) {
    throw HttpError(405, "method_not_allowed", "static files are read with GET")
        .withHeader("Allow", "GET, HEAD");
  }
  std::optional<StaticFile> file = resolveStatic(config_.web_dir, toStd(request.target()));
  if (!file) throw HttpError(404, "not_found", "no file at " + path);
  HttpResponse res = textResponse(http::status::ok, std::move(file->body), file->content_type);
  res.set(http::field::cache_control, "no-cache");
  return res;
}

void Api::addRoutes() {
  using V = http::verb;
  const std::string base = "/api/v1";

  router_.add(V::get, base + "/health", [this](const RequestContext&) {
    const double uptime =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    // Experiments queued or running, and how many may be; 0 and 0 without the resource.
    const std::size_t experiments_active = experiments_ ? experiments_->activeExperiments() : 0;
    const std::size_t experiments_max = experiments_ ? experiments_->limits().max_active : 0;
    return jsonResponse(
        http::status::ok,
        {{"status", "ok"},
         {"version", kVersion},
         {"git_revision", kGitRevision},
         {"build",
          {{"type", config_.build_type},
           {"compiler", std::string("g++ ") + __VERSION__},
           {"boost", BOOST_LIB_VERSION},
           {"sqlite", sqlite3_libversion()}}},
         {"uptime_s", uptime},
         {"runs", {{"active", runs_.activeRuns()}, {"max", runs_.maxRuns()}}},
         {"experiments", {{"active", experiments_active}, {"max", experiments_max}}},
         {"auth", tokenRequired() ? "token" : "none"}});
  });

  router_.add(V::get, base + "/openapi.yaml", [this](const RequestContext&) {
    std::string text;
    if (!readFile(config_.openapi_file, text))
      throw Error(ErrorCode::kIoError, config_.openapi_file, "cannot read the contract");
    return textResponse(http::status::ok, std::move(text), "application/yaml");
  });

  // POST /plans is answered by handleAsync on the plan worker; this synchronous form serves
  // handle() (the same query, computed on the calling thread).
  router_.add(V::post, base + "/plans", [this](const RequestContext& ctx) {
    const MotionPlanQuery query =
        planQueryFromJson(jsonBody(ctx), library_, config_.max_plan_iterations);
    return jsonResponse(http::status::ok, motionPlanJson(query, planMotion(query)));
  });
}

}  // namespace tauex::server
