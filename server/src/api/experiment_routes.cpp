#include <filesystem>

#include "api/api.hpp"
#include "api/responses.hpp"
#include "http/problem.hpp"
#include "jobs/experiment_manager.hpp"
#include "jobs/experiment_study.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::server {

namespace {

namespace fs = std::filesystem;

std::string readFile(const std::string& path, const std::string& missing) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw HttpError(404, "experiment_file_not_found", missing);
  return io::readTextFile(path);
}

}  // namespace

void Api::addExperimentRoutes() {
  using V = http::verb;
  const std::string base = "/api/v1/experiments";

  router_.add(V::post, base, [this](const RequestContext& ctx) {
    const ExperimentRecord e = experiments_->create(jsonBody(ctx));
    HttpResponse res = jsonResponse(http::status::accepted, experimentJson(e));
    res.set(http::field::location, "/api/v1/experiments/" + e.id);
    res.set(http::field::retry_after, "1");
    return res;
  });

  router_.add(V::get, base, [this](const RequestContext& ctx) {
    const PageQuery q = pageQuery(ctx);
    const std::vector<ExperimentRecord> page =
        experiments_->store().experiments().list(q.limit + 1, q.before, q.status);
    return jsonResponse(http::status::ok, pageJson("experiments", page, q.limit, experimentJson));
  });

  router_.add(V::get, base + "/{id}", [this](const RequestContext& ctx) {
    return jsonResponse(http::status::ok, experimentJson(experiments_->get(ctx.param("id"))));
  });

  router_.add(V::delete_, base + "/{id}", [this](const RequestContext& ctx) {
    experiments_->remove(ctx.param("id"));
    return HttpResponse{http::status::no_content, 11};
  });

  router_.add(V::post, base + "/{id}/cancel", [this](const RequestContext& ctx) {
    return jsonResponse(http::status::accepted,
                        experimentJson(experiments_->cancel(ctx.param("id"))));
  });

  router_.add(V::get, base + "/{id}/results", [this](const RequestContext& ctx) {
    const std::string dir = experiments_->resultsDir(ctx.param("id"));
    const std::string format = ctx.queryOr("format", "");
    if (format != "" && format != "json" && format != "csv") {
      throw HttpError(400, "invalid_request", "format must be json or csv",
                      {{"format", "unknown format '" + format + "'"}});
    }
    const bool csv = format.empty() ? wantsCsv(ctx) : format == "csv";
    const std::string file = csv ? "curves.csv" : "results.json";
    return textResponse(http::status::ok,
                        readFile(dir + "/" + file, "the experiment's " + file + " is missing"),
                        csv ? "text/csv; charset=utf-8" : "application/json");
  });

  router_.add(V::get, base + "/{id}/results/figures/{file}", [this](const RequestContext& ctx) {
    const std::string id = ctx.param("id");
    const std::string file = ctx.param("file");
    const ExperimentRecord e = experiments_->get(id);
    // Only the figures the study has: a name, never a path.
    const auto d = studyDefinitionFromJson(e.definition, "definition");
    bool known = false;
    for (const auto& f : experiments::studyFigures(d)) known |= file == f.name + ".svg";
    if (!known) {
      throw HttpError(
          404, "experiment_file_not_found",
          "experiment '" + id + "' has no figure '" + file + "' (results.json lists its figures)");
    }
    const std::string dir = experiments_->resultsDir(id);
    return textResponse(http::status::ok,
                        readFile(dir + "/" + file, "the figure's file is missing"),
                        "image/svg+xml");
  });
}

}  // namespace tauex::server
