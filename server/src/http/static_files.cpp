#include "http/static_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "http/router.hpp"

namespace tauex::server {

namespace fs = std::filesystem;

std::optional<std::string> staticRelativePath(std::string_view target) {
  const std::string_view raw = target.substr(0, target.find_first_of("?#"));
  for (std::size_t i = 0; i + 2 < raw.size(); ++i) {
    if (raw[i] != '%') continue;
    const char a = raw[i + 1];
    const char b = static_cast<char>(raw[i + 2] | 0x20);
    if ((a == '2' && b == 'f') || (a == '5' && b == 'c') || (a == '0' && b == '0')) {
      return std::nullopt;
    }
  }
  std::string decoded;
  if (!percentDecode(raw, decoded)) return std::nullopt;
  if (decoded.empty() || decoded.front() != '/') return std::nullopt;
  for (const char c : decoded) {
    if (c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return std::nullopt;
  }
  std::string out;
  std::istringstream segments(decoded);
  for (std::string segment; std::getline(segments, segment, '/');) {
    if (segment == "..") return std::nullopt;
    if (!segment.empty() && segment != ".") out += (out.empty() ? "" : "/") + segment;
  }
  return out;
}

std::string contentTypeFor(std::string_view file_name) {
  const std::size_t dot = file_name.rfind('.');
  const std::string ext =
      lowerCase(dot == std::string_view::npos ? std::string_view() : file_name.substr(dot + 1));
  static const std::vector<std::pair<std::string, std::string>> kTypes = {
      {"html", "text/html; charset=utf-8"},
      {"htm", "text/html; charset=utf-8"},
      {"js", "text/javascript; charset=utf-8"},
      {"mjs", "text/javascript; charset=utf-8"},
      {"css", "text/css; charset=utf-8"},
      {"json", "application/json"},
      {"map", "application/json"},
      {"yaml", "application/yaml"},
      {"yml", "application/yaml"},
      {"txt", "text/plain; charset=utf-8"},
      {"csv", "text/csv; charset=utf-8"},
      {"svg", "image/svg+xml"},
      {"png", "image/png"},
      {"jpg", "image/jpeg"},
      {"jpeg", "image/jpeg"},
      {"gif", "image/gif"},
      {"ico", "image/vnd.microsoft.icon"},
      {"webp", "image/webp"},
      {"wasm", "application/wasm"},
      {"woff", "font/woff"},
      {"woff2", "font/woff2"},
      {"ttf", "font/ttf"},
      {"off", "text/plain; charset=utf-8"},
      {"stl", "model/stl"},
  };
  for (const auto& [e, type] : kTypes) {
    if (e == ext) return type;
  }
  return "application/octet-stream";
}

bool readFile(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

namespace {

constexpr const char* kNoClientPage = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>tauex</title></head>
<body style="font-family: sans-serif; max-width: 40em; margin: 3em auto">
<h1>tauex server</h1>
<p>The server is running, but the web client has not been built yet
(there is no <code>web/dist/index.html</code>).</p>
<p>Build it with <code>bash setup.sh</code> (or <code>cd web &amp;&amp; npm ci &amp;&amp;
npm run build</code>) and reload this page.</p>
<p>The API is available now: <a href="/api/v1/health">/api/v1/health</a>,
<a href="/api/v1/openapi.yaml">/api/v1/openapi.yaml</a>,
<a href="/api/v1/scenes">/api/v1/scenes</a>, <a href="/api/v1/robots">/api/v1/robots</a>.</p>
</body></html>
)";

bool isInside(const fs::path& root, const fs::path& p) {
  std::error_code ec;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return false;
  const fs::path real = fs::canonical(p, ec);
  if (ec) return false;
  // Every component of the root begins the file's path.
  return std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end()).first ==
         real_root.end();
}

}  // namespace

std::optional<StaticFile> resolveStatic(const std::string& web_dir, std::string_view target) {
  const std::optional<std::string> rel = staticRelativePath(target);
  if (!rel) return std::nullopt;
  const fs::path root(web_dir);
  const fs::path index = root / "index.html";
  std::error_code ec;
  if (!fs::is_regular_file(index, ec)) {
    if (!rel->empty() && *rel != "index.html") return std::nullopt;
    return StaticFile{"text/html; charset=utf-8", kNoClientPage};
  }
  fs::path file = rel->empty() ? index : root / *rel;
  if (fs::is_directory(file, ec)) file /= "index.html";
  if (!fs::is_regular_file(file, ec)) {
    if (fs::path(*rel).has_extension()) return std::nullopt;
    file = index;
  }
  StaticFile out{contentTypeFor(file.filename().string()), ""};
  if (!isInside(root, file) || !readFile(file.string(), out.body)) return std::nullopt;
  return out;
}

}  // namespace tauex::server
