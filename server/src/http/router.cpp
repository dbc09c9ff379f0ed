#include "http/router.hpp"

#include <cassert>
#include <cctype>
#include <charconv>
#include <set>
#include <sstream>

#include "http/problem.hpp"

namespace tauex::server {

const std::string& RequestContext::param(const std::string& name) const {
  const auto it = params.find(name);
  assert(it != params.end());
  return it->second;
}

std::string RequestContext::queryOr(const std::string& name, const std::string& fallback) const {
  const auto it = query.find(name);
  return it == query.end() ? fallback : it->second;
}

std::string RequestContext::header(http::field name) const {
  return std::string(request[name]);
}

namespace {

// The non-empty segments of a path, in order.
std::vector<std::string> pathSegments(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(path);
  for (std::string segment; std::getline(in, segment, '/');) {
    if (!segment.empty()) out.push_back(segment);
  }
  return out;
}

// Whether `segments` match a route's `pattern`; then `params` holds its {name} segments.
bool matchSegments(const std::vector<std::string>& pattern,
                   const std::vector<std::string>& segments,
                   std::map<std::string, std::string>& params) {
  if (pattern.size() != segments.size()) return false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& p = pattern[i];
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      params[p.substr(1, p.size() - 2)] = segments[i];
    } else if (p != segments[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool percentDecode(std::string_view s, std::string& out) {
  out.clear();
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out.push_back(s[i]);
      continue;
    }
    // Exactly two hex digits (from_chars takes no sign or space).
    unsigned byte = 0;
    const char* hex = s.data() + i + 1;
    if (i + 2 >= s.size() || std::from_chars(hex, hex + 2, byte, 16).ptr != hex + 2) return false;
    out.push_back(static_cast<char>(byte));
    i += 2;
  }
  return true;
}

std::string normalizePath(const std::string& decoded) {
  std::vector<std::string> segments;
  for (std::string& segment : pathSegments(decoded)) {
    if (segment == "..") {
      if (!segments.empty()) segments.pop_back();
    } else if (segment != ".") {
      segments.push_back(std::move(segment));
    }
  }
  std::string out;
  for (const auto& segment : segments) out += "/" + segment;
  return out.empty() ? "/" : out;
}

void parseTarget(std::string_view target, std::string& path,
                 std::map<std::string, std::string>& query) {
  const std::size_t hash = target.find('#');
  if (hash != std::string_view::npos) target = target.substr(0, hash);
  const std::size_t q = target.find('?');
  const std::string_view raw_path = target.substr(0, q);
  std::string decoded;
  if (!percentDecode(raw_path, decoded)) {
    throw HttpError(400, "invalid_request", "malformed percent escape in the request path");
  }
  path = normalizePath(decoded);
  query.clear();
  if (q == std::string_view::npos) return;
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const std::size_t amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
    if (pair.empty()) continue;
    const std::size_t eq = pair.find('=');
    std::string key, value;
    std::string raw_value(eq == std::string_view::npos ? "" : pair.substr(eq + 1));
    for (char& c : raw_value) c = c == '+' ? ' ' : c;
    if (!percentDecode(pair.substr(0, eq), key) || !percentDecode(raw_value, value)) {
      throw HttpError(400, "invalid_request", "malformed percent escape in the query string");
    }
    query[key] = value;
  }
}

std::string routePath(std::string_view target) {
  std::string path;
  std::map<std::string, std::string> query;
  try {
    parseTarget(target, path, query);
  } catch (const HttpError&) {
    return {};
  }
  return path;
}

void Router::add(http::verb method, const std::string& pattern, Handler handler) {
  routes_.push_back({method, pathSegments(pattern), std::move(handler)});
}

std::vector<std::string> commaList(std::string_view text) {
  std::vector<std::string> items;
  std::string item;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ',';
    if (c == ',') {
      if (!item.empty()) items.push_back(item);
      item.clear();
    } else if (c != ' ' && c != '\t') {
      item.push_back(c);
    }
  }
  return items;
}

std::string lowerCase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

const Handler& Router::match(http::verb method, const std::string& path,
                             std::map<std::string, std::string>& params) const {
  const std::vector<std::string> segments = pathSegments(path);
  std::set<std::string> allowed;
  for (const auto& r : routes_) {
    std::map<std::string, std::string> found;
    if (!matchSegments(r.segments, segments, found)) continue;
    if (r.method == method || (method == http::verb::head && r.method == http::verb::get)) {
      params = std::move(found);
      return r.handler;
    }
    allowed.insert(std::string(http::to_string(r.method)));
  }
  if (allowed.empty()) throw HttpError(404, "not_found", "no resource at " + path);
  std::string allow;
  for (const auto& a : allowed) allow += (allow.empty() ? "" : ", ") + a;
  throw HttpError(405, "method_not_allowed",
                  std::string(http::to_string(method)) + " is not allowed on " + path +
                      " (allowed: " + allow + ")")
      .withHeader("Allow", allow);
}

}  // namespace tauex::server
