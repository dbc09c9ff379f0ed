#include "api/responses.hpp"

#include <stdexcept>

#include "http/problem.hpp"
#include "tauex/core/events.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::server {

namespace {

/// The whole of `text` as an integer in [min, max], or false.
bool integerIn(const std::string& text, long long min, long long max, long long& v) {
  std::size_t used = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::logic_error&) {
    return false;
  }
  return used == text.size() && v >= min && v <= max;
}

}  // namespace

HttpResponse jsonResponse(http::status status, const nlohmann::json& body) {
  return textResponse(status, body.dump(), "application/json");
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

PageQuery pageQuery(const RequestContext& ctx) {
  PageQuery q;
  long long v = 0;
  if (!integerIn(ctx.queryOr("limit", "20"), 1, 100, v)) {
    throw HttpError(400, "invalid_request", "limit must be an integer from 1 to 100",
                    {{"limit", "must be an integer from 1 to 100"}});
  }
  q.limit = static_cast<std::size_t>(v);
  const std::string cursor = ctx.queryOr("cursor", "");
  if (!cursor.empty()) {
    if (!integerIn(cursor, 1, INT64_MAX, v)) {
      throw HttpError(400, "invalid_request", "cursor is not one this server gave out",
                      {{"cursor", "use next_cursor of the previous page"}});
    }
    q.before = v;
  }
  q.status = ctx.queryOr("status", "");
  if (!q.status.empty() && !parseRunStatus(q.status)) {
    throw HttpError(400, "invalid_request",
                    "status must be one of queued, running, succeeded, failed, canceled, "
                    "interrupted",
                    {{"status", "unknown status '" + q.status + "'"}});
  }
  return q;
}

}  // namespace tauex::server
