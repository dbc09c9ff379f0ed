#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "http/router.hpp"

// Building blocks of the API's requests and responses, shared by the route files.

namespace tauex::server {

/// A response with `body` serialised as JSON (application/json).
HttpResponse jsonResponse(http::status status, const nlohmann::json& body);

/// A response with `body` as it is, of content type `type`.
HttpResponse textResponse(http::status status, std::string body, const std::string& type);

/// Marks a response as a download saved under `filename`.
HttpResponse attachment(HttpResponse res, const std::string& filename);

/// Parses a JSON request body.
/// \throws HttpError 415 unsupported_media_type unless Content-Type is application/json,
///         400 for malformed JSON.
nlohmann::json jsonBody(const RequestContext& ctx);

/// Whether the client asks for CSV (Accept: text/csv, or ?format=csv).
bool wantsCsv(const RequestContext& ctx);

/// The paging query of a list (GET /runs, GET /experiments): `limit` (1–100, default 20),
/// `cursor` (a next_cursor the server gave out; 0: the first page) and `status` (one of the
/// record statuses, "" for any).
struct PageQuery {
  std::size_t limit = 20;
  std::int64_t before = 0;
  std::string status;
};

/// \throws HttpError 400 invalid_request naming `limit`, `cursor` or `status`.
PageQuery pageQuery(const RequestContext& ctx);

/// The body of a list page {KEY: [...], next_cursor}: the first `limit` of `records` (read with
/// limit + 1, so that one more tells that a next page exists) rendered by `to_json`.
template <typename Record, typename ToJson>
nlohmann::json pageJson(const char* key, const std::vector<Record>& records, std::size_t limit,
                        ToJson to_json) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < records.size() && i < limit; ++i) list.push_back(to_json(records[i]));
  nlohmann::json next = nullptr;
  if (records.size() > limit) next = std::to_string(records[limit - 1].ordinal);
  return {{key, list}, {"next_cursor", next}};
}

}  // namespace tauex::server
