#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace tauex::server {

/// The path below the web directory that a request target names, or nullopt when the target
/// must be refused: the query and fragment are dropped, the path is percent-decoded once, and a
/// target with an encoded separator (%2F, %5C), a backslash, a NUL, a control character, a
/// malformed escape or a ".." segment is refused. "." and empty segments are dropped; the
/// result has no leading slash ("" for the root).
std::optional<std::string> staticRelativePath(std::string_view target);

/// The Content-Type for a file name by its extension ("application/octet-stream" if unknown).
std::string contentTypeFor(std::string_view file_name);

/// Reads the file at `path` into `out`. \return false when it cannot be opened.
bool readFile(const std::string& path, std::string& out);

/// A file to send for a static request.
struct StaticFile {
  std::string content_type;
  std::string body;
};

/// Resolves a static request against `web_dir`: a directory serves its index.html; a missing
/// path without an extension falls back to the root index.html (client-side routes); files
/// whose real path (symlinks resolved) leaves `web_dir` are not served. When `web_dir` has no
/// index.html at all, "/" gets a short page that says how to build the web client.
/// \return nullopt when there is nothing to send (404).
std::optional<StaticFile> resolveStatic(const std::string& web_dir, std::string_view target);

}  // namespace tauex::server
