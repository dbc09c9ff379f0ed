#include "tauex/io/path_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "tauex/core/error.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::io {
namespace {

std::string at(const std::string& where, std::size_t line, std::size_t column) {
  return where + ":" + std::to_string(line) + ":" + std::to_string(column);
}

// Parses a whole field as a finite number (surrounding blanks allowed).
bool parseNumber(const std::string& field, double& value) {
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE || !std::isfinite(value)) return false;
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  return *end == '\0';
}

}  // namespace

std::vector<VecX> pathFromJson(const nlohmann::json& j, const std::string& where) {
  const nlohmann::json* rows = &j;
  std::string base = where;
  if (j.is_object()) {
    TAUEX_CHECK(j.size() == 1 && j.contains("path"), ErrorCode::kInvalidPath, where,
                "expected {\"path\": [[...], ...]} or an array of configurations");
    rows = &j.at("path");
    base = where + ".path";
  }
  TAUEX_CHECK(rows->is_array(), ErrorCode::kInvalidPath, base,
              "expected an array of configurations");
  std::vector<VecX> path;
  for (std::size_t k = 0; k < rows->size(); ++k) {
    const nlohmann::json& row = (*rows)[k];
    const std::string rw = base + "[" + std::to_string(k) + "]";
    TAUEX_CHECK(row.is_array() && !row.empty(), ErrorCode::kInvalidPath, rw,
                "expected a non-empty array of joint angles [rad]");
    VecX q(static_cast<Eigen::Index>(row.size()));
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::string w = rw + "[" + std::to_string(i) + "]";
      TAUEX_CHECK(row[i].is_number(), ErrorCode::kInvalidPath, w, "must be a number");
      q[static_cast<Eigen::Index>(i)] = row[i].get<double>();
      TAUEX_CHECK(std::isfinite(q[static_cast<Eigen::Index>(i)]), ErrorCode::kInvalidPath, w,
                  "must be finite");
    }
    if (!path.empty()) {
      TAUEX_CHECK(q.size() == path.front().size(), ErrorCode::kInvalidPath, rw,
                  "expected " + std::to_string(path.front().size()) + " joint values, got " +
                      std::to_string(q.size()));
    }
    path.push_back(std::move(q));
  }
  return path;
}

std::vector<VecX> pathFromCsv(const std::string& text, const std::string& where) {
  std::vector<VecX> path;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<double> values;
    std::size_t bad_column = 0;  // 1-based column of the first field that is not a number
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      const std::string field =
          line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      double v = 0.0;
      if (!parseNumber(field, v)) {
        bad_column = start + 1;
        break;
      }
      values.push_back(v);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const bool header = bad_column != 0 && first_content;
    first_content = false;
    if (header) continue;
    TAUEX_CHECK(bad_column == 0, ErrorCode::kParseError, at(where, line_no, bad_column),
                "expected a finite number");
    if (!path.empty()) {
      TAUEX_CHECK(values.size() == static_cast<std::size_t>(path.front().size()),
                  ErrorCode::kParseError, at(where, line_no, 1),
                  "expected " + std::to_string(path.front().size()) + " values, got " +
                      std::to_string(values.size()));
    }
    path.push_back(Eigen::Map<const VecX>(values.data(), static_cast<Eigen::Index>(values.size())));
  }
  return path;
}

std::vector<VecX> loadPath(const std::string& file) {
  const std::string text = readTextFile(file);
  const bool csv = file.size() >= 4 && file.compare(file.size() - 4, 4, ".csv") == 0;
  if (csv) return pathFromCsv(text, file);
  return pathFromJson(parseJson(text, file), file);
}

}  // namespace tauex::io
