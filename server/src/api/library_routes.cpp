#include <optional>

#include "api/api.hpp"
#include "api/responses.hpp"
#include "http/multipart.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/run_request_io.hpp"
#include "tauex/io/scene_io.hpp"

// The library's resources: /robots, /scenes and /algorithms.

namespace tauex::server {

namespace {

/// Mesh files one multipart scene upload may carry (besides its `scene` part).
constexpr std::size_t kMaxUploadMeshes = 32;

/// A multipart/form-data POST /scenes as the JSON upload SceneLibrary stores: the `scene` part
/// (the scene document) and one part per mesh file, named by the obstacle's `file`, its bytes
/// under files_base64.
nlohmann::json sceneUploadFromForm(const std::string& type, const std::string& body) {
  nlohmann::json upload = {{"files_base64", nlohmann::json::object()}};
  for (FormPart& part : parseMultipart(type, body, kMaxUploadMeshes + 1)) {
    if (part.name == "scene") {
      if (upload.contains("scene")) {
        throw HttpError(400, "invalid_request", "the form has two 'scene' parts",
                        {{"scene", "given twice"}});
      }
      upload["scene"] = io::parseJson(part.body, "scene");
      continue;
    }
    if (upload["files_base64"].contains(part.name)) {
      throw HttpError(400, "invalid_request", "the form has two parts named '" + part.name + "'",
                      {{part.name, "given twice"}});
    }
    upload["files_base64"][part.name] = base64Encode(part.body);
  }
  if (!upload.contains("scene")) {
    throw HttpError(400, "invalid_request",
                    "a multipart scene upload needs a 'scene' part (the scene JSON)",
                    {{"scene", "is required"}});
  }
  return upload;
}

nlohmann::json robotSummary(const robot::RobotModel& m) {
  return {{"id", m.id()},
          {"name", m.name()},
          {"description", m.description()},
          {"dof", m.dof()},
          {"joints", m.numJoints()},
          {"links", {{"self", "/api/v1/robots/" + m.id()}}}};
}

nlohmann::json sceneSummary(const io::SceneEntry& e) {
  const auto& s = *e.scene;
  return {{"id", s.id},
          {"name", s.name},
          {"description", s.description},
          {"robot", s.robot},
          {"obstacles", s.obstacles.size()},
          {"builtin", e.builtin},
          {"links", {{"self", "/api/v1/scenes/" + s.id}}}};
}

}  // namespace

void Api::addLibraryRoutes() {
  using V = http::verb;
  const std::string base = "/api/v1";

  router_.add(V::get, base + "/robots", [this](const RequestContext&) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& m : library_.robots()) list.push_back(robotSummary(*m));
    return jsonResponse(http::status::ok, {{"robots", list}});
  });

  router_.add(V::get, base + "/robots/{id}", [this](const RequestContext& ctx) {
    return jsonResponse(http::status::ok, io::robotToJson(*library_.robot(ctx.param("id"))));
  });

  router_.add(V::post, base + "/robots", [this](const RequestContext& ctx) {
    const std::string id = library_.addRobotUpload(jsonBody(ctx));
    HttpResponse res = jsonResponse(http::status::created, io::robotToJson(*library_.robot(id)));
    res.set(http::field::location, "/api/v1/robots/" + id);
    return res;
  });

  router_.add(V::get, base + "/scenes", [this](const RequestContext&) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& e : library_.scenes()) list.push_back(sceneSummary(e));
    return jsonResponse(http::status::ok, {{"scenes", list}});
  });

  router_.add(V::get, base + "/scenes/{id}", [this](const RequestContext& ctx) {
    const io::SceneEntry e = library_.scene(ctx.param("id"));
    nlohmann::json j = io::sceneToJson(*e.scene, true);
    j["builtin"] = e.builtin;
    // An upload's volumes come from the library's worker; until then: null.
    const std::optional<geometry::SceneVolumes> volumes = library_.volumes(e.scene->id);
    j["volumes"] = volumes ? io::toJson(*volumes) : nlohmann::json(nullptr);
    return jsonResponse(http::status::ok, j);
  });

  router_.add(V::post, base + "/scenes", [this](const RequestContext& ctx) {
    const std::string type = ctx.header(http::field::content_type);
    const std::string id = library_.addUpload(type.rfind("multipart/form-data", 0) == 0
                                                  ? sceneUploadFromForm(type, ctx.request.body())
                                                  : jsonBody(ctx));
    const io::SceneEntry e = library_.scene(id);
    nlohmann::json j = io::sceneToJson(*e.scene, true);
    j["builtin"] = false;
    HttpResponse res = jsonResponse(http::status::created, j);
    res.set(http::field::location, "/api/v1/scenes/" + id);
    return res;
  });

  router_.add(V::get, base + "/algorithms", [this](const RequestContext&) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& a : runs_.algorithms()) {
      nlohmann::json params = nlohmann::json::array();
      for (const auto& p : a.params) params.push_back(io::toJson(p));
      list.push_back(
          {{"name", a.name}, {"kind", a.kind}, {"summary", a.summary}, {"params", params}});
    }
    return jsonResponse(http::status::ok, {{"algorithms", list}});
  });
}

}  // namespace tauex::server
