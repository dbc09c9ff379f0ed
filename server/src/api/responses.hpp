#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "http/router.hpp"

// Building blocks of the API's responses, shared by the route files.

namespace tauex::server {

/// A response with `body` serialised as JSON.
HttpResponse jsonResponse(http::status status, const nlohmann::json& body,
                          const char* type = "application/json");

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

}  // namespace tauex::server
