#include "http/multipart.hpp"

#include <array>

#include "http/problem.hpp"
#include "http/router.hpp"
#include "tauex/core/error.hpp"

namespace tauex::server {

namespace {

constexpr const char* kAlphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

HttpError badForm(const std::string& detail) {
  return HttpError(400, "invalid_request", "multipart/form-data body: " + detail);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// The value of parameter `key` in a header value like `form-data; name="a"; filename="b"`
/// ("" if absent); quoted values may escape `"` and `\` with a backslash.
std::string headerParam(std::string_view value, const std::string& key) {
  std::size_t i = 0;
  while ((i = value.find(';', i)) != std::string_view::npos) {
    ++i;
    const std::size_t eq = value.find('=', i);
    if (eq == std::string_view::npos) return "";
    if (lowerCase(trim(value.substr(i, eq - i))) != key) continue;
    std::size_t k = eq + 1;
    std::string out;
    if (k < value.size() && value[k] == '"') {
      for (++k; k < value.size() && value[k] != '"'; ++k) {
        if (value[k] == '\\' && k + 1 < value.size()) ++k;
        out.push_back(value[k]);
      }
      return out;
    }
    const std::size_t end = value.find(';', k);
    return std::string(trim(value.substr(k, end == std::string_view::npos ? end : end - k)));
  }
  return "";
}

}  // namespace

std::vector<FormPart> parseMultipart(std::string_view content_type, std::string_view body,
                                     std::size_t max_parts) {
  const std::string boundary = headerParam(content_type, "boundary");
  if (boundary.empty() || boundary.size() > 200) {
    throw badForm("the Content-Type has no boundary parameter");
  }
  const std::string delimiter = "--" + boundary;
  std::size_t pos = body.find(delimiter);
  if (pos == std::string_view::npos) throw badForm("no part starts with the boundary");
  std::vector<FormPart> parts;
  while (true) {
    pos += delimiter.size();
    if (body.substr(pos, 2) == "--") break;  // the closing delimiter
    if (body.substr(pos, 2) != "\r\n") throw badForm("a boundary is not followed by CRLF");
    pos += 2;
    const std::size_t headers_end = body.find("\r\n\r\n", pos);
    if (headers_end == std::string_view::npos) throw badForm("a part's headers do not end");
    FormPart part;
    std::string_view headers = body.substr(pos, headers_end - pos);
    while (!headers.empty()) {
      const std::size_t eol = headers.find("\r\n");
      const std::string_view line = headers.substr(0, eol);
      headers = eol == std::string_view::npos ? std::string_view() : headers.substr(eol + 2);
      const std::size_t colon = line.find(':');
      if (colon == std::string_view::npos) throw badForm("a part header has no ':'");
      const std::string field = lowerCase(trim(line.substr(0, colon)));
      const std::string_view value = trim(line.substr(colon + 1));
      if (field == "content-disposition") {
        if (lowerCase(value.substr(0, value.find(';'))) != "form-data") {
          throw badForm("a part's Content-Disposition is not form-data");
        }
        part.name = headerParam(value, "name");
        part.filename = headerParam(value, "filename");
      } else if (field == "content-type") {
        part.content_type = std::string(value);
      }
    }
    if (part.name.empty()) throw badForm("a part has no name (Content-Disposition name=...)");
    const std::size_t start = headers_end + 4;
    const std::size_t end = body.find("\r\n" + delimiter, start);
    if (end == std::string_view::npos) throw badForm("the last part is not closed by the boundary");
    part.body = std::string(body.substr(start, end - start));
    if (parts.size() == max_parts) {
      throw HttpError(413, "payload_too_large",
                      "at most " + std::to_string(max_parts) + " parts in one upload");
    }
    parts.push_back(std::move(part));
    pos = end + 2;
  }
  return parts;
}

std::string base64Encode(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out.push_back(k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 0x3f] : '=');
    }
  }
  return out;
}

std::string base64Decode(std::string_view text, const std::string& where) {
  std::array<int, 256> value{};
  value.fill(-1);
  for (int i = 0; i < 64; ++i) value[static_cast<unsigned char>(kAlphabet[i])] = i;
  TAUEX_CHECK(text.size() % 4 == 0, ErrorCode::kInvalidScene, where,
              "is not base64 (its length is not a multiple of 4)");
  std::size_t pad = 0;
  if (!text.empty() && text.back() == '=') pad = text[text.size() - 2] == '=' ? 2 : 1;
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned v = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    int d = 0;
    if (i < text.size() - pad) {
      d = value[static_cast<unsigned char>(text[i])];
      TAUEX_CHECK(d >= 0, ErrorCode::kInvalidScene, where,
                  "is not base64 (character " + std::to_string(i) + ")");
    }
    v = (v << 6) | static_cast<unsigned>(d);
    if (i % 4 == 3) {
      out.push_back(static_cast<char>((v >> 16) & 0xff));
      out.push_back(static_cast<char>((v >> 8) & 0xff));
      out.push_back(static_cast<char>(v & 0xff));
      v = 0;
    }
  }
  out.resize(out.size() - pad);
  return out;
}

}  // namespace tauex::server
