#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <boost/beast/http.hpp>

namespace tauex::server {

namespace http = boost::beast::http;

using HttpRequest = http::request<http::string_body>;
using HttpResponse = http::response<http::string_body>;

/// What a handler sees of a request: the parsed target and the path parameters of its route.
struct RequestContext {
  const HttpRequest& request;
  std::string path;                           ///< decoded path without the query
  std::map<std::string, std::string> query;   ///< decoded query parameters (last one wins)
  std::map<std::string, std::string> params;  ///< values of {name} segments of the route

  /// A path parameter (asserts the route declares it).
  const std::string& param(const std::string& name) const;
  /// A query parameter, or `fallback` when absent.
  std::string queryOr(const std::string& name, const std::string& fallback) const;
  /// A request header, "" when absent.
  std::string header(http::field name) const;
};

using Handler = std::function<HttpResponse(const RequestContext&)>;

/// A Beast string view as a std::string_view.
inline std::string_view toStd(boost::beast::string_view s) {
  return {s.data(), s.size()};
}

/// Splits a request target into its percent-decoded, normalised path (normalizePath) and
/// query parameters. Every route, limit and check of the server looks at this path, so every
/// spelling of a resource ("/api/v1/plans/", "//api/v1/%70lans", "/api/v1/./plans") is the
/// same resource.
/// \throws HttpError 400 invalid_request on a malformed percent escape.
void parseTarget(std::string_view target, std::string& path,
                 std::map<std::string, std::string>& query);

/// The items of a comma-separated list ("a, b,c"), spaces and tabs removed, empty items dropped.
std::vector<std::string> commaList(std::string_view text);

/// `text` with its ASCII letters in lower case (header values, host names, file extensions).
std::string lowerCase(std::string_view text);

/// The path of a request target as parseTarget gives it, or "" when it is malformed.
std::string routePath(std::string_view target);

/// A decoded path in its one canonical spelling (RFC 3986 dot-segment removal): empty and "."
/// segments dropped, ".." resolved (at the root it stays at the root), no trailing slash ("/"
/// for the root).
std::string normalizePath(const std::string& decoded);

/// Percent-decodes `s` ('+' is kept as is); false on a malformed escape.
bool percentDecode(std::string_view s, std::string& out);

/// Routes (method, path pattern) → handler. Patterns are literal segments and `{name}`
/// segments that match one non-empty segment, e.g. "/api/v1/runs/{id}/trace".
class Router {
 public:
  void add(http::verb method, const std::string& pattern, Handler handler);

  /// The handler of the first route whose pattern matches `path` with `method`; fills `params`.
  /// \throws HttpError 404 not_found when no pattern matches the path, 405 method_not_allowed
  ///         (with an Allow header) when patterns match but not with this method.
  const Handler& match(http::verb method, const std::string& path,
                       std::map<std::string, std::string>& params) const;

 private:
  struct Route {
    http::verb method;
    std::vector<std::string> segments;
    Handler handler;
  };

  std::vector<Route> routes_;
};

}  // namespace tauex::server
