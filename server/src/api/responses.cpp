#include "api/responses.hpp"

#include "http/problem.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::server {

HttpResponse jsonResponse(http::status status, const nlohmann::json& body, const char* type) {
  return textResponse(status, body.dump(), type);
}

HttpResponse textResponse(http::status status, std::string body, const std::string& type) {
  HttpResponse res{status, 11};
  res.set(http::field::content_type, type);
  res.body() = std::move(body);
  return res;
}

HttpResponse attachment(HttpResponse res, const std::string& filename) {
  res.set(http::field::content_disposition, "attachment; filename=\"" + filename + "\"");
  return res;
}

nlohmann::json jsonBody(const RequestContext& ctx) {
  const std::string type = ctx.header(http::field::content_type);
  if (type.rfind("application/json", 0) != 0) {
    throw HttpError(415, "unsupported_media_type",
                    "send the body as application/json (got '" + type + "')");
  }
  return io::parseJson(ctx.request.body(), "body");
}

bool wantsCsv(const RequestContext& ctx) {
  const std::string accept = ctx.header(http::field::accept);
  return accept.find("text/csv") != std::string::npos || ctx.queryOr("format", "") == "csv";
}

}  // namespace tauex::server
