#include <sstream>

#include "api/api.hpp"
#include "api/responses.hpp"
#include "http/static_files.hpp"
#include "storage/run_csv.hpp"

// The run resources: /runs and everything under /runs/{id}.

namespace tauex::server {

void Api::addRunRoutes() {
  using V = http::verb;
  const std::string base = "/api/v1";

  router_.add(V::post, base + "/runs", [this](const RequestContext& ctx) {
    const RunRecord run = runs_.create(jsonBody(ctx));
    HttpResponse res = jsonResponse(http::status::accepted, runJson(run));
    res.set(http::field::location, "/api/v1/runs/" + run.id);
    res.set(http::field::retry_after, "1");
    return res;
  });

  router_.add(V::get, base + "/runs", [this](const RequestContext& ctx) {
    const PageQuery q = pageQuery(ctx);
    const std::vector<RunRecord> page = runs_.store().runs().list(
        q.limit + 1, q.before, q.status, ctx.queryOr("scene", ""), ctx.queryOr("algorithm", ""));
    return jsonResponse(http::status::ok, pageJson("runs", page, q.limit, runJson));
  });

  router_.add(V::get, base + "/runs/{id}", [this](const RequestContext& ctx) {
    const std::string& id = ctx.param("id");
    std::shared_ptr<const RunRecord> run = runs_.store().runs().cached(id);
    if (!run) run = std::make_shared<const RunRecord>(runs_.get(id));
    return runResponse(run);
  });

  router_.add(V::post, base + "/runs/{id}/cancel", [this](const RequestContext& ctx) {
    return jsonResponse(http::status::accepted, runJson(runs_.cancel(ctx.param("id"))));
  });

  router_.add(V::delete_, base + "/runs/{id}", [this](const RequestContext& ctx) {
    runs_.remove(ctx.param("id"));
    return HttpResponse{http::status::no_content, 11};
  });

  router_.add(V::get, base + "/runs/{id}/trace", [this](const RequestContext& ctx) {
    const RunRecord run = runs_.get(ctx.param("id"));
    if (wantsCsv(ctx)) {
      std::string csv;
      if (!readFile(runs_.store().runs().dir(run.id) + "/" + kTraceCsvFile, csv)) {
        // A run recorded before trace.csv was written: its stored scan rows, same columns.
        std::ostringstream out;
        out.precision(10);
        out << kTraceCsvHeader << '\n';
        for (const auto& r : runs_.store().runs().trace(run.id)) {
          out << "scan," << r.step << ',' << r.t << ',' << r.energy << ',' << r.explored << ','
              << r.unknown << ",,,,,\n";
        }
        csv = out.str();
      }
      return attachment(textResponse(http::status::ok, std::move(csv), "text/csv; charset=utf-8"),
                        run.id + "-trace.csv");
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& r : runs_.store().runs().trace(run.id)) {
      list.push_back({{"step", r.step},
                      {"t", r.t},
                      {"energy", r.energy},
                      {"explored_m3", r.explored},
                      {"unknown_m3", r.unknown},
                      {"torque_ratio", r.torque_ratio}});
    }
    return jsonResponse(http::status::ok, {{"run_id", run.id}, {"samples", list}});
  });

  router_.add(V::get, base + "/runs/{id}/trajectory", [this](const RequestContext& ctx) {
    const RunRecord run = runs_.get(ctx.param("id"));
    const auto samples = runs_.store().runs().trajectory(run.id);
    if (wantsCsv(ctx)) {
      const auto robot = library_.robot(run.request.value("robot", ""));
      std::vector<std::string> names;
      for (int i = 0; i < robot->dof(); ++i) {
        names.push_back(robot->joints()[static_cast<std::size_t>(robot->planningJoint(i))].name);
      }
      return attachment(
          textResponse(http::status::ok, trajectoryCsv(names, samples), "text/csv; charset=utf-8"),
          run.id + "-trajectory.csv");
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [t, q] : samples) list.push_back({{"t", t}, {"q", q}});
    return jsonResponse(http::status::ok, {{"run_id", run.id}, {"samples", list}});
  });

  router_.add(V::get, base + "/runs/{id}/summary", [this](const RequestContext& ctx) {
    const RunRecord run = runs_.get(ctx.param("id"));
    return attachment(jsonResponse(http::status::ok, runJson(run)), run.id + "-summary.json");
  });

  router_.add(V::get, base + "/runs/{id}/map", [this](const RequestContext& ctx) {
    const RunRecord run = runs_.get(ctx.param("id"));
    const std::string format = ctx.queryOr("format", "bt");
    if (format == "voxels") {
      const auto hub = runs_.hub(run.id);
      nlohmann::json voxels = nlohmann::json::array();
      for (const auto& v : hub->voxels()) {
        voxels.push_back({v.key[0], v.key[1], v.key[2], static_cast<int>(v.state)});
      }
      const StreamInfo& info = hub->info();
      return jsonResponse(http::status::ok,
                          {{"run_id", run.id},
                           {"resolution_m", info.map_resolution},
                           {"min", {info.map_min[0], info.map_min[1], info.map_min[2]}},
                           {"max", {info.map_max[0], info.map_max[1], info.map_max[2]}},
                           {"voxels", voxels}});
    }
    if (format != "bt" && format != "ot") {
      throw HttpError(400, "invalid_request", "format must be bt, ot or voxels",
                      {{"format", "unknown format '" + format + "'"}});
    }
    std::string bytes;
    if (!readFile(runs_.store().runs().dir(run.id) + "/map." + format, bytes)) {
      throw HttpError(404, "map_not_available",
                      "run '" + run.id + "' has no ." + format + " map (yet)");
    }
    return attachment(textResponse(http::status::ok, std::move(bytes), "application/octet-stream"),
                      run.id + "." + format);
  });

  router_.add(V::get, base + "/runs/{id}/stream",
              [this](const RequestContext& ctx) -> HttpResponse {
                runs_.get(ctx.param("id"));
                throw HttpError(426, "upgrade_required",
                                "the stream is a WebSocket; send an Upgrade request")
                    .withHeader("Upgrade", "websocket");
              });
}

}  // namespace tauex::server
